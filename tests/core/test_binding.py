"""The compiled core against the plain NumPy reference, in both builds, and its streaming form.

These check the seed paper's method as published ("kalman-paper"), at its own filter settings.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import rlgdemod

PAPER = {"method": "kalman-paper", "dither_hz": 343.0}
from rlgdemod.core import binding as _core
from rlgdemod.design.filters import design_filters
from rlgdemod.methods.reference import DEFAULT_KALMAN, zero_latency_reference
from conftest import dithered_record

FIELDS = ("zero_lag", "fir", "stripped", "gains")


@pytest.fixture(scope="module")
def design():
    return design_filters(4000.0)


@pytest.mark.parametrize("rate", [0.0, 3.7])
def test_core_matches_numpy_reference(design, rate):
    counts, _ = dithered_record(seconds=1.0, rate=rate, start=123456, seed=1)
    ref = zero_latency_reference(counts, design.fir_taps, design.bandpass_sos, DEFAULT_KALMAN)
    out = rlgdemod.demodulate(counts, fs=4000.0, **PAPER)
    for f in FIELDS:
        np.testing.assert_allclose(getattr(out, f), ref[f], rtol=0, atol=1e-9, err_msg=f)


def test_core_matches_reference_with_other_settings():
    counts, _ = dithered_record(seconds=0.6, fs=8000.0, dither_hz=510.0, rate=1.5, seed=2)
    settings = dict(dither_hz=510.0, fir_taps=101, fir_stop_hz=480.0, q1=3e-4, q2=2e-4, q3=0.2,
                    r=0.5, p3=100.0, p4=50.0, p_gain=0.5)
    d = design_filters(8000.0, **{k: settings[k] for k in ("dither_hz", "fir_taps", "fir_stop_hz")})
    kal = {k: settings[k] for k in DEFAULT_KALMAN}
    ref = zero_latency_reference(counts, d.fir_taps, d.bandpass_sos, kal)
    out = rlgdemod.demodulate(counts, fs=8000.0, method="kalman-paper", **settings)
    assert out.delay == 50
    for f in FIELDS:
        np.testing.assert_allclose(getattr(out, f), ref[f], rtol=0, atol=1e-9, err_msg=f)


def test_float_build_tracks_double(design):
    # The float core against the double one on a turning gyro with a counter near 2^40: the moving
    # origin keeps single precision at the sub-pulse level.
    counts, truth = dithered_record(seconds=2.0, rate=50.0, start=2**40, seed=3)
    dbl = rlgdemod.demodulate(counts, fs=4000.0, precision="double", **PAPER)
    flt = rlgdemod.demodulate(counts, fs=4000.0, precision="float", **PAPER)
    for f in ("zero_lag", "fir", "stripped"):
        err = np.abs(getattr(flt, f) - getattr(dbl, f))
        assert err.max() < 0.05, (f, err.max())
    assert np.abs(flt.gains - dbl.gains)[4000:].max() < 1e-3


def test_counter_at_2_pow_40_gives_the_same_answer(design):
    counts, _ = dithered_record(seconds=1.0, rate=2.0, seed=4)
    a = rlgdemod.demodulate(counts, fs=4000.0, **PAPER)
    b = rlgdemod.demodulate(counts + 2**40, fs=4000.0, **PAPER)
    for f in ("zero_lag", "fir", "stripped"):
        # exact but for the last bit of a double at 2^40 (2^-12 pulse)
        assert np.abs((getattr(b, f) - 2**40) - getattr(a, f)).max() <= 2.0**-12
    np.testing.assert_array_equal(a.gains, b.gains)


@settings(max_examples=25, deadline=None)
@given(cuts=st.lists(st.integers(min_value=0, max_value=3000), max_size=6))
def test_any_chunking_equals_one_pass(cuts):
    counts, _ = dithered_record(seconds=0.75, rate=1.3, seed=5)
    whole = rlgdemod.demodulate(counts, fs=4000.0, **PAPER)
    demod = rlgdemod.Demodulator(fs=4000.0, **PAPER)
    parts = [demod.process(c) for c in np.split(counts, sorted(cuts))]
    for f in FIELDS:
        np.testing.assert_array_equal(np.concatenate([getattr(p, f) for p in parts]),
                                      getattr(whole, f))


def test_two_axes_each_with_own_dither():
    a, _ = dithered_record(seconds=1.0, dither_hz=343.0, seed=6)
    b, _ = dithered_record(seconds=1.0, dither_hz=411.0, seed=7)
    both = rlgdemod.demodulate(np.stack([a, b], axis=1), fs=4000.0, method="kalman-paper", dither_hz=[343.0, 411.0],
                               fir_stop_hz=[310.0, 380.0])
    one_a = rlgdemod.demodulate(a, fs=4000.0, method="kalman-paper", dither_hz=343.0)
    one_b = rlgdemod.demodulate(b, fs=4000.0, method="kalman-paper", dither_hz=411.0, fir_stop_hz=380.0)
    assert both.zero_lag.shape == (4000, 2) and both.gains.shape == (4000, 2, 2)
    np.testing.assert_array_equal(both.zero_lag[:, 0], one_a.zero_lag)
    np.testing.assert_array_equal(both.zero_lag[:, 1], one_b.zero_lag)
    assert [s["dither_hz"] for s in both.settings] == [343.0, 411.0]


def test_state_is_a_few_kilobytes():
    p = _core.Pipeline(design_filters(4000.0).fir_taps, design_filters(4000.0).bandpass_sos,
                       DEFAULT_KALMAN)
    assert p.state_bytes() < 16 * 1024


def test_wrapped_16_bit_counter_is_unwrapped():
    counts, _ = dithered_record(seconds=1.0, rate=40.0, start=30000, seed=8)
    wrapped = ((counts + 2**15) % 2**16) - 2**15
    a = rlgdemod.demodulate(counts, fs=4000.0, **PAPER)
    b = rlgdemod.demodulate(wrapped, fs=4000.0, counter_bits=16, **PAPER)
    np.testing.assert_allclose(b.zero_lag - b.zero_lag[0], a.zero_lag - a.zero_lag[0], atol=1e-9)
    # streaming across wrap points
    d = rlgdemod.Demodulator(fs=4000.0, counter_bits=16, **PAPER)
    parts = np.concatenate([d.process(c).zero_lag for c in np.array_split(wrapped, 9)])
    np.testing.assert_array_equal(parts, b.zero_lag)


def test_python_and_c_share_the_kalman_defaults():
    assert _core.default_kalman_config("double") == DEFAULT_KALMAN
    assert _core.default_kalman_config("float") == DEFAULT_KALMAN


# --------------------------------------------------------------------------------------------------
# Demodulator: defects found in review

def test_reading_delay_or_settings_does_not_fix_the_number_of_axes():
    # d.delay (or d.settings) before the first chunk built one axis: a 3-axis chunk was then refused
    counts = np.stack([dithered_record(seconds=0.5, seed=40 + i)[0] for i in range(3)], axis=1)
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0)
    d = rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0)
    assert d.delay == 40 == whole.delay
    with pytest.raises(rlgdemod.InputError, match="number of gyros is not known before the first chunk"):
        d.settings
    out = d.process(counts)
    np.testing.assert_array_equal(out.zero_lag, whole.zero_lag)
    assert len(d.settings) == 3 and d.delay == 40
    # the same for kalman-iq without tuning, the reviewer's case
    d = rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    assert d.delay == 40
    assert d.process(counts).zero_lag.shape == (2000, 3)
    # known axis count: settings are there before any chunk; a chunk of another count is refused
    d = rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, tune=False, n_gyros=3)
    assert len(d.settings) == 3
    # the FIR's delay follows the settings, still without any chunk
    assert rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, fir_taps=101).delay == 50


def test_a_given_number_of_axes_holds_when_the_first_chunk_configures():
    # n_axes=2 without dither_hz: a 3-axis first chunk was silently taken as 3 axes
    counts = np.stack([dithered_record(seconds=0.5, seed=50 + i)[0] for i in range(3)], axis=1)
    # tune off: a 0.5 s first chunk cannot tune (an UntunedWarning), and that is not the point here
    d = rlgdemod.Demodulator(fs=4000.0, n_gyros=2, tune=False)
    with pytest.raises(rlgdemod.InputError, match="3 gyros .* given, the demodulator has 2"):
        d.process(counts)
    with pytest.raises(rlgdemod.InputError, match="3 gyros .* given, the demodulator has 2"):
        d.configure(counts)
    assert d.process(counts[:, :2]).zero_lag.shape == (2000, 2)
    for bad in (0, -1, 1.5, "2", True):
        with pytest.raises(rlgdemod.InputError, match="n_gyros must be a whole number"):
            rlgdemod.Demodulator(fs=4000.0, n_gyros=bad)


def test_after_a_divergence_every_chunk_names_the_same_sample_until_reset():
    # the second and third chunks said "not finite from sample 0": the count of samples seen
    # stopped at the failed chunk while the (NaN) state moved on. Since issue 16 the core
    # re-initialises a stripper that blows up; settings that keep it blowing up for more than
    # UNSTABLE_BURST_S (2 s) are this divergence: hence chunks of 3 s
    import re

    counts, _ = dithered_record(seconds=8.0, rate=1.0, seed=60)
    kw = dict(fs=4000.0, method="lms", dither_hz=343.0, lms_mu=1.0)
    d = rlgdemod.Demodulator(**kw)
    with pytest.raises(rlgdemod.InputError, match=r"diverged.* sample (\d+)\b") as first:
        d.process(counts[:12000])
    k = int(re.search(r" sample (\d+)\b", str(first.value)).group(1))
    assert 0 < k < 12000
    for part in (counts[12000:20000], counts[20000:]):
        with pytest.raises(rlgdemod.InputError,
                           match=rf"diverged.* sample {k}\b.*call reset\(\) to start a new record"):
            d.process(part)
    # the same sample however the record is split (here the first chunk ends before it)
    d2 = rlgdemod.Demodulator(**kw)
    d2.process(counts[:k - 10])
    with pytest.raises(rlgdemod.InputError, match=rf"diverged.* sample {k}\b"):
        d2.process(counts[k - 10:20000])
    # reset() starts a new record: counted from 0 again, and the state is fresh (the same sample)
    d.reset()
    with pytest.raises(rlgdemod.InputError, match=rf"diverged.* sample {k}\b"):
        d.process(counts[:12000])


@pytest.mark.parametrize("kwargs, needs", [
    ({}, True),                                           # the dither frequency is found
    (dict(dither_hz=343.0), True),                        # kalman-iq is tuned on the first chunk
    (dict(dither_hz=343.0, tune=False), False),
    (dict(dither_hz=343.0, iq_q_body=1e-3), False),       # a tuned parameter given: no tuning
    (dict(dither_hz=343.0, method="lms"), False),
    (dict(dither_hz=343.0, method="integer-period", period_samples="measure"), True),
    (dict(dither_hz=343.0, method="integer-period"), False),
])
def test_needs_data_says_whether_the_first_chunk_configures(kwargs, needs):
    # needs_data was False as soon as dither_hz was given, though kalman-iq still tuned on (and a
    # measured period came from) the first chunk: where the record was split then mattered
    counts, _ = dithered_record(seconds=6.0, rate=1.0, seed=61)
    d = rlgdemod.Demodulator(fs=4000.0, whole_record=True, **kwargs)
    assert d.needs_data is needs
    d.configure(counts)
    assert not d.needs_data
    # configured on the whole record, then any split gives one demodulate() call's output
    parts = [d.process(c).zero_lag for c in np.array_split(counts, 9)]
    np.testing.assert_array_equal(np.concatenate(parts),
                                  rlgdemod.demodulate(counts, fs=4000.0, **kwargs).zero_lag)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_counters_read_from_the_objects_bytes_are_the_c_functions(precision):
    """recoveries, the recovery burst, the guard's counts and threshold and kalman-iq's agility
    counts are read from each object's bytes at the layout table's offsets (no call per counter):
    the same numbers as the C accessors, after glitches, read errors and a shock, in both builds
    (the threshold is the build's real)."""
    import ctypes

    counts, _ = dithered_record(seconds=3.0, rate=3.7, start=123456, seed=1)
    counts[4000] += 2**20  # a counter glitch: the strippers recover
    counts[6000] += 50  # a read error: the guard holds it
    counts[8000:] += np.round(2000 * np.minimum(np.arange(counts.size - 8000), 40) / 40.0).astype(
        np.int64)  # a shock: kalman-iq goes agile
    # the guard off: the glitch reaches the strippers; on: it holds the read errors
    for method, guard in (("lms", False), ("kalman-paper", False), ("lms", True),
                          ("kalman-iq", True)):
        demod = rlgdemod.Demodulator(fs=4000.0, method=method, dither_hz=343.0, guard=guard,
                                     precision=precision,
                                     **({"tune": False} if method == "kalman-iq" else {}))
        demod.process(counts)
        obj = demod._channels[0].core._p
        lib, kind = obj._lib, {"Demod": "demod", "Pipeline": "pipeline",
                               "IQPipeline": "iqpipe"}[type(obj).__name__]
        assert obj.recoveries() == getattr(lib, f"rlgd_{kind}_recoveries")(obj._address)
        first, last = ctypes.c_int64(), ctypes.c_int64()
        getattr(lib, f"rlgd_{kind}_recovery_burst")(obj._address, ctypes.byref(first),
                                                    ctypes.byref(last))
        assert obj.recovery_burst() == (first.value, last.value)
        vals = [ctypes.c_int64() for _ in _core.GUARD_COUNTS]
        lib.rlgd_guard_stats(obj.guard.address, *[ctypes.byref(v) for v in vals])
        stats = obj.guard.stats()
        assert [stats[k] for k in _core.GUARD_COUNTS] == [v.value for v in vals]
        assert stats["threshold_pulses"] == lib.rlgd_guard_threshold(obj.guard.address)
        assert (stats["rejected"] >= 1) == guard, method
        if kind == "iqpipe":
            assert obj.agile_counts() == (lib.rlgd_iqpipe_agile_events(obj._address),
                                          lib.rlgd_iqpipe_agile_samples(obj._address),
                                          lib.rlgd_iqpipe_agile_aborts(obj._address))
            assert obj.agile_counts()[0] >= 1  # the shock
        elif method == "lms" and not guard:  # a burst of recoveries from the glitch on
            assert obj.recoveries() >= 1 and obj.recovery_burst()[0] >= 4000, method
