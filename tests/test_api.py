"""The public API: demodulate, Demodulator, DemodResult, METHODS and the errors."""

import copy
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import rlgdemod
from rlgdemod import METHODS, CoreError, Demodulator, demodulate
from rlgdemod.core import binding


def _record(n=24000, axes=1, seed=0):
    """A dithered counter with a slow acceleration and noise: every method has work to do."""
    rng = np.random.default_rng(seed)
    k = np.arange(n)[:, None]
    hz = np.array([343.0, 379.0, 411.0][:axes])
    angle = 400 * np.sin(2 * np.pi * hz * k / 4000) + 0.3 * k + 2e-6 * k ** 2
    counts = np.floor(angle + rng.normal(0, 0.3, angle.shape)).astype(np.int64)
    return counts[:, 0] if axes == 1 else counts


def _equal(a, b) -> bool:
    return all(np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True)
               for f in ("zero_lag", "fir", "stripped", "gains"))


# --------------------------------------------------------------------------------------------------
# copying and pickling a stream (issue 13's Dask workers need it)

@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("configured_from_data", [True, False])
def test_a_pickled_or_copied_demodulator_continues_bit_for_bit(method, configured_from_data):
    """Mid-stream, a pickled and a deep-copied Demodulator give exactly the original's next chunks:
    the C state, the unwrapper's, the tuning and the tracked frequency all travel."""
    counts = _record()
    given = {} if configured_from_data else {"dither_hz": 343.0}
    demod = Demodulator(fs=4000.0, method=method, counter_bits=16, **given)
    demod.process(counts[:17000])
    clones = [pickle.loads(pickle.dumps(demod)), copy.deepcopy(demod)]
    for chunk in (counts[17000:20001], counts[20001:]):
        want = demod.process(chunk)
        for clone in clones:
            got = clone.process(chunk)
            assert _equal(got, want)
            assert got.settings == want.settings


def test_a_copy_is_independent_of_the_original():
    counts = _record()
    demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    demod.process(counts[:8000])
    twin = copy.deepcopy(demod)
    first = demod.process(counts[8000:12000])
    demod.process(counts[12000:])  # the original moves on: the copy does not
    assert _equal(twin.process(counts[8000:12000]), first)


def test_pickling_keeps_several_gyros_float_build_and_pickoff():
    counts = _record(axes=3)
    pick = 400 * np.sin(2 * np.pi * np.array([343.0, 379.0, 411.0]) * np.arange(len(counts))[:, None]
                        / 4000)
    for kwargs in ({"precision": "float"}, {"method": "kalman-paper", "pickoff": True},
                   {"method": "lms", "pickoff": True, "precision": "float"}):
        demod = Demodulator(fs=4000.0, **kwargs)
        pk = (lambda a, b: pick[a:b]) if kwargs.get("pickoff") else (lambda a, b: None)
        demod.process(counts[:9000], pickoff=pk(0, 9000))
        clone = pickle.loads(pickle.dumps(demod))
        assert _equal(clone.process(counts[9000:], pickoff=pk(9000, None)),
                      demod.process(counts[9000:], pickoff=pk(9000, None)))


def test_a_demodulator_pickled_before_its_first_chunk_configures_from_it():
    counts = _record()
    fresh = Demodulator(fs=4000.0)
    clone = pickle.loads(pickle.dumps(fresh))
    assert clone.needs_data
    assert _equal(clone.process(counts), fresh.process(counts))


def test_a_pickle_continues_in_another_process():
    """What a Dask worker does: unpickle in a fresh interpreter (the library loaded anew)."""
    counts = _record()
    demod = Demodulator(fs=4000.0, counter_bits=32)
    demod.process(counts[:12000])
    blob = pickle.dumps((demod, counts[12000:]))
    want = demod.process(counts[12000:])
    script = ("import pickle, sys; d, c = pickle.loads(sys.stdin.buffer.read()); "
              "sys.stdout.buffer.write(pickle.dumps(d.process(c)))")
    done = subprocess.run([sys.executable, "-c", script], input=blob, capture_output=True,
                          env=os.environ, check=True)
    assert _equal(pickle.loads(done.stdout), want)


def test_a_state_from_another_build_is_refused():
    p = binding.Demod("fir", np.ones(3) / 3, None, {})
    state = p.__getstate__()
    state["_size"] += 8
    q = binding.Demod.__new__(binding.Demod)
    with pytest.raises(CoreError, match="different core build"):
        q.__setstate__(state)


def test_a_diverged_demodulator_pickles_as_diverged():
    counts = _record()
    demod = Demodulator(fs=4000.0, method="lms", dither_hz=343.0, lms_mu=0.5)
    with pytest.raises(rlgdemod.InputError, match="diverged"):
        demod.process(counts)
    clone = pickle.loads(pickle.dumps(demod))
    with pytest.raises(rlgdemod.InputError, match="reset"):
        clone.process(counts[:10])


# --------------------------------------------------------------------------------------------------
# demodulate and Demodulator: what the parameters mean

def test_fs_is_required():
    counts = _record(4000)
    with pytest.raises(TypeError, match="fs"):
        demodulate(counts)
    with pytest.raises(TypeError, match="fs"):
        Demodulator()
    for bad in (None, 0.0, -4000.0, float("nan"), "fast"):
        with pytest.raises(rlgdemod.InputError, match="fs"):
            demodulate(counts, fs=bad)
    with pytest.raises(rlgdemod.InputError, match="fs is required"):
        Demodulator(fs=None)


def test_fir_combination_means_inside_the_papers_fir_combination():
    counts = _record(8000)
    inside = demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0, fir_combination=True)
    alone = demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0, fir_combination=False)
    d = inside.delay
    # zl(k) = L(k) + s(k) - s(k - D): the FIR's late angle plus the stripped increment
    want = inside.fir[d:] + alone.stripped[d:] - alone.stripped[:-d]
    np.testing.assert_allclose(inside.zero_lag[d:], want, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(alone.zero_lag, alone.stripped)
    assert inside.settings[0]["fir_combination"] is True
    # kalman-paper is inside it by default; kalman-iq, zero-lag by itself, has nothing to put in it
    assert Demodulator(fs=4000.0, method="kalman-paper").fir_combination is True
    assert Demodulator(fs=4000.0, method="lms").fir_combination is False
    with pytest.raises(rlgdemod.InputError, match="kalman-iq' has none .it is zero-lag by itself"):
        demodulate(counts, fs=4000.0, method="kalman-iq", fir_combination=True)
    for method in ("fir", "integer-period"):
        with pytest.raises(rlgdemod.InputError, match="needs a stripper"):
            Demodulator(fs=4000.0, method=method, fir_combination=True)


def test_the_old_names_still_work_with_a_deprecation_warning():
    counts = _record(6000)
    new = demodulate(counts, fs=4000.0, method="rls", dither_hz=343.0, fir_combination=True)
    with pytest.warns(DeprecationWarning, match="zero_lag= is deprecated: use fir_combination="):
        old = demodulate(counts, fs=4000.0, method="rls", dither_hz=343.0, zero_lag=True)
    assert _equal(old, new)
    with pytest.warns(DeprecationWarning, match="n_axes= is deprecated: use n_gyros="):
        d = Demodulator(fs=4000.0, n_axes=2, dither_hz=343.0, tune=False)
    assert len(d.settings) == 2
    with pytest.warns(DeprecationWarning, match="n_gyros"):
        assert new.n_axes == 1
    with pytest.warns(DeprecationWarning, match="fir_combination"):
        assert Demodulator(fs=4000.0, method="kalman-paper").zero_lag is True
    with pytest.raises(rlgdemod.InputError, match="give fir_combination= only"):
        demodulate(counts, fs=4000.0, method="rls", zero_lag=True, fir_combination=True)


def test_an_unknown_keyword_names_itself_and_its_close_matches():
    counts = _record(4000)
    with pytest.raises(rlgdemod.InputError, match=r"unknown setting dither_Hz \(did you mean "
                                                   r"dither_hz\?\) for method 'kalman-iq'"):
        demodulate(counts, fs=4000.0, dither_Hz=343.0)
    with pytest.raises(rlgdemod.InputError, match=r"fir_combinaton \(did you mean fir_combination\?\)"):
        demodulate(counts, fs=4000.0, method="lms", fir_combinaton=True)
    with pytest.raises(rlgdemod.InputError, match=r"lms_mu \(a setting of lms, not of rls\)"):
        Demodulator(fs=4000.0, method="rls", lms_mu=1e-6)  # at once, before any chunk


def test_settings_objects_are_the_keywords():
    from rlgdemod.settings import FilterSettings, KalmanIQSettings, KalmanSettings

    counts = _record(12000)
    by_kw = demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0, q3=0.1, r=0.2)
    by_obj = demodulate(counts, fs=4000.0, method="kalman-paper",
                        settings=[FilterSettings(dither_hz=343.0), KalmanSettings(q3=0.1, r=0.2)])
    mixed = demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0,
                       settings=KalmanSettings(q3=0.1, r=0.2))
    assert _equal(by_obj, by_kw) and _equal(mixed, by_kw)
    # a field left at None is not given: tuned, or found in the data, as with no keyword
    assert _equal(demodulate(counts, fs=4000.0, settings=KalmanIQSettings()),
                  demodulate(counts, fs=4000.0))
    with pytest.raises(rlgdemod.InputError, match="q3 given both in settings= and as keywords"):
        demodulate(counts, fs=4000.0, method="kalman-paper", q3=0.1, settings=KalmanSettings())
    with pytest.raises(rlgdemod.InputError, match=r"iq_r \(a setting of kalman-iq, not of lms\)"):
        demodulate(counts, fs=4000.0, method="lms", settings=KalmanIQSettings(iq_r=0.1))


# --------------------------------------------------------------------------------------------------
# DemodResult and METHODS

GAIN_NAMES = {"kalman-iq": ("phasor_i", "phasor_q"), "kalman-paper": ("w1", "w2"),
              "kalman": ("w1", "w2"), "lms": ("w1", "w2"), "rls": ("w1", "w2"),
              "notch": ("c", "rho"), "fir": (), "integer-period": ()}


def test_methods_and_the_names_of_their_gains():
    assert set(METHODS) == set(GAIN_NAMES) and rlgdemod.api.DEFAULT_METHOD == "kalman-iq"
    counts = _record(8000, axes=2)
    for method, names in GAIN_NAMES.items():
        out = demodulate(counts, fs=4000.0, method=method, dither_hz=[343.0, 379.0])
        assert out.gain_names == names == Demodulator(fs=4000.0, method=method).gain_names
        assert out.settings[1]["gain_names"] == list(names)
        assert out.gains.shape == (8000, 2, 2) and out.n_gyros == 2 and len(out) == 8000
        assert np.isfinite(out.gains[100:]).all() == bool(names)
    # notch: the lattice's c = -cos(2 pi f / fs) at the dither; kalman-iq: the dither phasor
    notch = demodulate(counts[:, 0], fs=4000.0, method="notch", dither_hz=343.0, notch_mu=0.0)
    assert notch.gains[-1, 0] == pytest.approx(-np.cos(2 * np.pi * 343.0 / 4000.0))
    iq = demodulate(counts[:, 0], fs=4000.0, dither_hz=343.0, tune=False)
    assert np.hypot(iq.gains[-2000:, 0], iq.gains[-2000:, 1]).mean() == pytest.approx(400, rel=0.02)


def test_a_result_says_its_method():
    with pytest.raises(TypeError, match="method"):
        rlgdemod.DemodResult(zero_lag=np.zeros(3), fir=np.zeros(3), stripped=np.zeros(3),
                             gains=np.zeros((3, 2)), fs=4000.0, delay=40)
    r = rlgdemod.DemodResult(zero_lag=np.zeros(3), fir=np.zeros(3), stripped=np.zeros(3),
                             gains=np.zeros((3, 2)), fs=4000.0, delay=40, method="someone-else")
    assert r.gain_names == ("gain_1", "gain_2")


def test_errors_are_value_and_runtime_errors():
    assert issubclass(rlgdemod.InputError, ValueError)
    assert issubclass(rlgdemod.CoreError, RuntimeError)
    with pytest.raises(rlgdemod.InputError, match="unknown method 'kalmann'"):
        demodulate(_record(4000), fs=4000.0, method="kalmann")
    with pytest.raises(rlgdemod.InputError, match="counts: the record is empty"):
        demodulate(np.zeros(0), fs=4000.0)
    with pytest.raises(rlgdemod.InputError, match="2 gyros .columns. given, the demodulator has 3"):
        Demodulator(fs=4000.0, n_gyros=3, dither_hz=343.0).process(_record(4000, axes=2))


@pytest.mark.parametrize("ext", [".npz", ".csv"])
@pytest.mark.parametrize("method", ["kalman-iq", "notch", "fir"])
def test_the_output_files_name_the_gains_by_the_method(tmp_path, ext, method):
    from rlgdemod.cli import main as cli_main
    from rlgdemod.io.results import load_result, read_result_arrays

    counts = _record(8000)
    src = tmp_path / "rec.npz"
    np.savez(src, counts=counts, fs=4000.0)
    out = tmp_path / ("out" + ext)
    assert cli_main(["demod", str(src), "--fs", "4000", "-o", str(out), "--method", method, "--dither-hz", "343",
                     "-q", *(["--csv-columns", "zero_lag,fir,stripped,gains"] if ext == ".csv" else [])]) == 0
    want = demodulate(counts, fs=4000.0, method=method, dither_hz=343.0)
    if ext == ".csv":
        header = out.read_text().splitlines()[0].split(",")
        unit = "_pulses" if method == "kalman-iq" else ""  # the phasor is in pulses, w and c, rho none
        assert header == ["zero_lag_pulses", "fir_pulses", "stripped_pulses",
                          *(g + unit for g in GAIN_NAMES[method])]
        arrays, _, _ = read_result_arrays(out)
        if GAIN_NAMES[method]:  # to 0.001 pulse (the phasor), 7 digits (a coefficient)
            np.testing.assert_allclose(arrays["gains"], want.gains, rtol=1e-6, atol=5e-4)
        else:
            assert arrays["gains"] is None
    else:
        back = load_result(out)
        assert back.gain_names == GAIN_NAMES[method] and back.method == method
        np.testing.assert_array_equal(back.gains, want.gains)


def test_compare_takes_gyro_and_refuses_an_array_without_fs():
    from rlgdemod.metrics.comparison import compare

    counts = _record(12000, axes=2)
    t = compare(counts, fs=4000.0, methods=["fir"], gyro=1, time_cost=False)
    assert t.results["fir"].settings[0]["dither_hz"] == pytest.approx(379.0, abs=0.5)
    with pytest.warns(DeprecationWarning, match="gyro="):
        compare(counts, fs=4000.0, methods=["fir"], axis=1, time_cost=False)
    with pytest.raises(rlgdemod.InputError, match="fs is required"):
        compare(counts, methods=["fir"], time_cost=False)


# short chunks (issue 15)

@pytest.mark.parametrize("method", METHODS)
def test_short_and_long_chunks_give_one_pass_bit_for_bit(method):
    """Chunks of 1 to a few samples and long ones, mixed, are one demodulate() call's output."""
    long_chunk = 4096
    counts = _record(n=3 * long_chunk)
    kw = {"dither_hz": 343.0, "counter_bits": 16, **({"tune": False} if method == "kalman-iq" else {})}
    whole = demodulate(counts, fs=4000.0, method=method, **kw)
    demod = Demodulator(fs=4000.0, method=method, **kw)
    cuts = [0, 1, 2, 5, 9, 13, 17, 100, 100 + long_chunk + 1, 200 + long_chunk + 1, counts.size]
    parts = [demod.process(counts[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]
    for field in ("zero_lag", "fir", "stripped", "gains"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, field) for p in parts]),
                                      getattr(whole, field))


@pytest.mark.parametrize("method", METHODS)
def test_the_fast_path_gives_one_pass_bit_for_bit(method):
    """Without counter_bits, short int64 chunks take the fast path (one C call on kept buffers,
    Demodulator._fast); any mix of short and long chunks, with out= or not, is still one
    demodulate() call's output, the guard's counters and the tracked frequency included."""
    counts = _record(n=3 * 4096)
    counts[5000] += 40  # a read error, held by the guard inside a short chunk
    kw = {"dither_hz": 343.0, **({"tune": False} if method == "kalman-iq" else {})}
    whole = demodulate(counts, fs=4000.0, method=method, **kw)
    demod = Demodulator(fs=4000.0, method=method, **kw)
    cuts = [0, 1, 2, 5, 9, 13, 17, 100, 4998, 5002, 5006, 5010, 5010 + 4097, 5010 + 4137,
            counts.size]
    parts, out = [], None
    for a, b in zip(cuts[:-1], cuts[1:]):
        if b - a == 4 and out is not None:  # a result of a 4-sample chunk, reused
            got = demod.process(counts[a:b], out=out)
            assert got is out
            parts.append(copy.deepcopy(got))
        else:
            parts.append(demod.process(counts[a:b]))
            if b - a == 4:
                out = parts[-1]
                parts[-1] = copy.deepcopy(out)
        assert a == 0 or demod._fast is not None
    for field in ("zero_lag", "fir", "stripped", "gains", "rejected"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, field) for p in parts]),
                                      getattr(whole, field), err_msg=field)
    assert whole.rejected[5000] and np.concatenate([p.rejected for p in parts])[5000]
    for key in ("read_error_guard", "recoveries", "dither_hz_tracked"):
        assert demod.settings[0].get(key) == whole.settings[0].get(key), key


def test_the_fast_path_with_a_pickoff_and_a_copy():
    counts = _record(n=8000)
    pickoff = 400 * np.sin(2 * np.pi * 343.0 * np.arange(8000) / 4000)
    kw = {"method": "lms", "pickoff": True, "dither_hz": 343.0}
    whole = demodulate(counts, fs=4000.0, **{**kw, "pickoff": pickoff})
    demod = Demodulator(fs=4000.0, **kw)
    parts = [demod.process(counts[:4000], pickoff=pickoff[:4000])]
    for a in range(4000, 6000, 4):
        parts.append(demod.process(counts[a:a + 4], pickoff=pickoff[a:a + 4]))
    clone = copy.deepcopy(demod)  # its own buffers
    parts.append(demod.process(counts[6000:], pickoff=pickoff[6000:]))
    assert _equal(clone.process(counts[6000:], pickoff=pickoff[6000:]), parts[-1])
    assert np.array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag)
    with pytest.raises(rlgdemod.InputError, match="pickoff sample 8001 is not finite"):
        demod.process(counts[:4], pickoff=np.array([0.0, np.nan, 0.0, 0.0]))


def test_bad_chunks_on_the_fast_path_are_the_general_paths_errors():
    demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    counts = _record(n=4100)
    demod.process(counts[:4000])
    assert demod._fast is not None
    with pytest.raises(rlgdemod.InputError, match=r"counts: sample 4001 is nan"):
        demod.process(np.array([1.0, np.nan, 2.0, 3.0]))
    with pytest.raises(rlgdemod.InputError, match=r"counts: sample 4002 is beyond \+-2\^53"):
        demod.process(np.array([1, 2, 2**60, 3], dtype=np.int64))
    with pytest.raises(rlgdemod.InputError, match="2 gyros"):
        demod.process(counts[4000:4008].reshape(4, 2))
    with pytest.raises(rlgdemod.InputError, match="pickoff was given"):
        demod.process(counts[4000:4004], pickoff=np.zeros(4))
    ok = demod.process(counts[4000:4004])  # nothing above moved the stream
    want = demodulate(counts[:4004], fs=4000.0, dither_hz=343.0, tune=False)
    assert np.array_equal(ok.zero_lag, want.zero_lag[4000:])


def test_out_of_another_shape_is_refused_before_the_stream_moves():
    demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    counts = _record(n=4100)
    res = demod.process(counts[:4000])
    with pytest.raises(rlgdemod.InputError, match=r"out.zero_lag must be a writeable contiguous "
                                                  r"float64 array of shape \(100,\)"):
        demod.process(counts[4000:4100], out=res)
    small = demod.process(counts[4000:4004])
    small.fir = small.fir.astype(np.float32)
    with pytest.raises(rlgdemod.InputError, match="out.fir must be"):
        demod.process(counts[4004:4008], out=small)
    with pytest.raises(rlgdemod.InputError, match="out must be a DemodResult"):
        demod.process(counts[4004:4008], out=np.zeros(4))
    got = demod.process(counts[4004:4100])
    want = demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    assert np.array_equal(got.zero_lag, want.zero_lag[4004:4100])


def test_a_divergence_on_the_fast_path_names_its_sample():
    counts = _record(n=20000)
    kw = {"method": "lms", "dither_hz": 343.0, "lms_mu": 0.5}
    with pytest.raises(rlgdemod.InputError) as whole:
        demodulate(counts, fs=4000.0, **kw)
    demod = Demodulator(fs=4000.0, **kw)
    demod.process(counts[:8])
    with pytest.raises(rlgdemod.InputError) as streamed:
        for a in range(8, counts.size, 8):
            demod.process(counts[a:a + 8])
    assert "diverged" in str(streamed.value)
    assert str(whole.value).split("from sample")[1] == str(streamed.value).split("from sample")[1]


@pytest.mark.parametrize("precision", ["double", "float"])
def test_out_with_several_gyros_takes_the_general_path_and_the_same_numbers(precision):
    counts = _record(n=6000, axes=3)
    make = lambda: Demodulator(fs=4000.0, dither_hz=[343.0, 379.0, 411.0], tune=False,  # noqa: E731
                               precision=precision)
    plain, reusing = make(), make()
    plain.process(counts[:4000])
    res = reusing.process(counts[:4000])
    res = reusing.process(counts[4000:4100])
    plain.process(counts[4000:4100])
    arrays = [res.zero_lag, res.fir, res.stripped, res.gains, res.rejected]
    for start in range(4100, 6000, 100):
        want = plain.process(counts[start:start + 100])
        got = reusing.process(counts[start:start + 100], out=res)
        assert got is res and all(a is b for a, b in zip(arrays, [got.zero_lag, got.fir,
                                                                   got.stripped, got.gains,
                                                                   got.rejected]))
        assert _equal(got, want) and np.array_equal(got.rejected, want.rejected)


def test_the_fast_path_unwraps_a_wrapping_counter():
    counts = _record(n=8000)
    raw = ((counts + 512) % 1024) - 512  # a 10-bit counter: it wraps every few samples
    kw = {"dither_hz": 343.0, "tune": False, "counter_bits": 10}
    whole = demodulate(raw, fs=4000.0, **kw)
    assert np.array_equal(whole.zero_lag, demodulate(counts, fs=4000.0, dither_hz=343.0,
                                                     tune=False).zero_lag)
    demod = Demodulator(fs=4000.0, **kw)
    parts = [demod.process(raw[:4000])]
    parts += [demod.process(raw[a:a + 4]) for a in range(4000, 8000, 4)]
    assert demod._fast is not None and demod._fast.unwrap is not None
    assert np.array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag)
