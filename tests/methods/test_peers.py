"""The peer methods (issue 4): the C core against the NumPy references of their equations, LMS and
RLS against padasip, their latencies, streaming, both builds, large counters, input errors."""

import math

import numpy as np
import pytest

import rlgdemod
from rlgdemod.core import binding as _core
from rlgdemod.methods import registry as _methods
from rlgdemod.design.filters import design_filters
from rlgdemod.metrics.evaluation import evaluate
from rlgdemod.errors import InputError
from rlgdemod.methods.reference import DEFAULT_KALMAN
from rlgdemod.methods.reference_peers import highpass_increment, method_reference
from rlgdemod.sim.simulator import simulate
from conftest import dithered_record

FIELDS = ("zero_lag", "fir", "stripped", "gains")

#: Every method and variant: (method, zero_lag, pickoff).
VARIANTS = [("fir", None, False), ("integer-period", None, False),
            ("kalman", True, False), ("kalman", False, False), ("kalman", True, True),
            ("kalman", False, True),
            ("lms", False, False), ("lms", True, False), ("lms", False, True), ("lms", True, True),
            ("rls", False, False), ("rls", True, False), ("rls", False, True), ("rls", True, True),
            ("notch", False, False), ("notch", True, False)]


def _id(v):
    return f"{v[0]}{'' if v[1] is None else '+zl' if v[1] else '-zl'}{'/pickoff' if v[2] else ''}"


def pickoff_for(counts, truth, seed=0, taper=80):
    """A pickoff: the dither (counts - truth) delayed 0.3 sample (phase shift) plus noise, faded in
    over ``taper`` samples (see test_kalman_pickoff_start_is_ill_conditioned)."""
    dither = counts - truth
    rng = np.random.default_rng(seed)
    delayed = np.interp(np.arange(dither.size) - 0.3, np.arange(dither.size), dither)
    ramp = np.minimum(np.arange(dither.size) / taper, 1.0) if taper else 1.0
    return ramp * (delayed + rng.normal(0.0, 0.3, dither.size))


@pytest.fixture(scope="module")
def design():
    return design_filters(4000.0)


def _variant_record(variant, **record):
    """The variant's method, its FIR combination, a dithered record (``dithered_record(**record)``)
    with its truth and, for a /pickoff variant, the pickoff."""
    method, zero_lag, with_pickoff = variant
    counts, truth = dithered_record(**record)
    return method, zero_lag, counts, truth, pickoff_for(counts, truth) if with_pickoff else None


def _run(variant, counts, pk, **kw):
    """``demodulate`` of ``counts`` by the variant (fs 4000 Hz, dither 343 Hz)."""
    method, zero_lag, _ = variant
    return rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method=method,
                               fir_combination=zero_lag, pickoff=pk, **kw)


@pytest.mark.parametrize("variant", VARIANTS, ids=_id)
def test_core_matches_numpy_reference(design, variant):
    method, zero_lag, counts, truth, pk = _variant_record(
        variant, seconds=0.5, rate=2.3, start=98765, seed=11, amplitude_wander=0.2)
    out = _run(variant, counts, pk)
    ref = method_reference(method, counts, design, fir_combination=zero_lag, pickoff=pk)
    for f in FIELDS:
        np.testing.assert_allclose(getattr(out, f), ref[f], rtol=0, atol=1e-9, err_msg=f)


def test_kalman_pickoff_start_is_ill_conditioned(design):
    # A pickoff at full amplitude from the first sample meets P0 = diag(1, 1, 1e4, 1e4): the first
    # updates cancel (P - K H P) and the packed C form and the full-matrix reference round
    # differently, by ~1e-7 pulse over the first samples. Hence the fade-in above for the 1e-9
    # checks; here the abrupt start, to 1e-6.
    counts, truth = dithered_record(seconds=0.5, rate=2.3, start=98765, seed=11)
    pk = pickoff_for(counts, truth, taper=0)
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="kalman", pickoff=pk)
    ref = method_reference("kalman", counts, design, pickoff=pk)
    for f in FIELDS:
        np.testing.assert_allclose(getattr(out, f), ref[f], rtol=0, atol=1e-6, err_msg=f)


def test_reference_with_other_settings():
    counts, truth = dithered_record(seconds=0.4, fs=8000.0, dither_hz=510.0, rate=1.5, seed=2)
    d = design_filters(8000.0, dither_hz=510.0, fir_taps=101, fir_stop_hz=480.0)
    cases = [("lms", dict(lms_mu=1e-6, hp_hz=40.0)), ("rls", dict(rls_lambda=0.99, rls_p0=1.0)),
             ("notch", dict(notch_bandwidth_hz=8.0, notch_mu=3e-3, notch_track_hz=5.0)),
             ("integer-period", dict(period_samples=15.5))]
    for method, own in cases:
        out = rlgdemod.demodulate(counts, fs=8000.0, method=method, dither_hz=510.0, fir_taps=101,
                                  fir_stop_hz=480.0, **own)
        ref = method_reference(method, counts, d, **own)
        for f in FIELDS:
            np.testing.assert_allclose(getattr(out, f), ref[f], rtol=0, atol=1e-9,
                                       err_msg=f"{method} {f}")


# --------------------------------------------------------------------------------------------------
# padasip: the same update rules on the same inputs


def _padasip_inputs(counts, pole, a):
    z = counts - counts[0]
    h = highpass_increment(z.astype(float), pole)
    u = highpass_increment(a, pole)
    x = np.stack([u, np.concatenate([[0.0], u[:-1]])], axis=1)
    return h, x


def test_lms_matches_padasip(design):
    pa = pytest.importorskip("padasip")
    counts, truth = dithered_record(seconds=0.5, rate=1.0, seed=12, amplitude_wander=0.1)
    pk = pickoff_for(counts, truth)
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="lms", pickoff=pk)
    pole = math.exp(-2 * math.pi * _methods.DEFAULT_LMS["hp_hz"] / 4000.0)
    h, x = _padasip_inputs(counts, pole, pk)
    f = pa.filters.FilterLMS(2, mu=_methods.DEFAULT_LMS["lms_mu"], w="zeros")
    _, _, w_hist = f.run(h, x)  # w_hist[k]: the weights before the update at k
    np.testing.assert_allclose(out.gains[:-1], w_hist[1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(out.gains[-1], f.w, rtol=0, atol=1e-9)


def test_rls_matches_padasip(design):
    pa = pytest.importorskip("padasip")
    counts, truth = dithered_record(seconds=0.5, rate=1.0, seed=13, amplitude_wander=0.1)
    pk = pickoff_for(counts, truth)
    pk[0] = 50.0  # excite from the first sample: P never reaches rlgdemod's trace cap
    lam, p0 = 0.99, 1e-3
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="rls", pickoff=pk, rls_lambda=lam, rls_p0=p0)
    pole = math.exp(-2 * math.pi * _methods.DEFAULT_RLS["hp_hz"] / 4000.0)
    h, x = _padasip_inputs(counts, pole, pk)
    f = pa.filters.FilterRLS(2, mu=lam, eps=1.0 / p0, w="zeros")
    _, _, w_hist = f.run(h, x)
    np.testing.assert_allclose(out.gains[:-1], w_hist[1:], rtol=0, atol=1e-9)


# --------------------------------------------------------------------------------------------------
# latency, streaming, precision, large counters


def _moving_record(seconds=3.0, seed=21):
    # ramp + 3 Hz sine: a lag is well defined (not periodic within the search)
    fs = 4000.0
    k = np.arange(int(seconds * fs))
    truth = 0.7 * k + 400.0 * np.sin(2 * np.pi * 3.0 * k / fs)
    rng = np.random.default_rng(seed)
    dither = 500.0 * np.sin(2 * np.pi * 343.0 * k / fs + 0.4)
    counts = np.floor(truth + dither + rng.uniform()).astype(np.int64)
    return counts, truth


def test_fir_is_exactly_40_samples_late():
    counts, truth = _moving_record()
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="fir")
    np.testing.assert_array_equal(out.zero_lag, out.fir)
    lag = evaluate(out, truth)["axes"][0]["vs_truth"]["zero_lag_lag_samples"]
    assert abs(lag - 40.0) < 0.02, lag


def test_integer_period_is_half_a_period_late():
    counts, truth = _moving_record()
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="integer-period")
    lag = evaluate(out, truth)["axes"][0]["vs_truth"]["zero_lag_lag_samples"]
    assert abs(lag - 4000.0 / 343.0 / 2) < 0.1, lag


@pytest.mark.parametrize("method", ["kalman", "lms", "rls"])
def test_strippers_have_no_lag(method):
    counts, truth = _moving_record()
    for zero_lag in (False, True):
        out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method=method, fir_combination=zero_lag)
        lag = evaluate(out, truth)["axes"][0]["vs_truth"]["zero_lag_lag_samples"]
        assert abs(lag) < 0.1, (zero_lag, lag)


def test_notch_then_fir_is_late_and_its_combination_is_not():
    counts, truth = _moving_record()
    late = evaluate(rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="notch"), truth)
    zl = evaluate(rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="notch", fir_combination=True), truth)
    assert abs(late["axes"][0]["vs_truth"]["zero_lag_lag_samples"] - 40.0) < 0.2
    assert abs(zl["axes"][0]["vs_truth"]["zero_lag_lag_samples"]) < 0.2


@pytest.mark.parametrize("variant", VARIANTS, ids=_id)
def test_chunked_streaming_equals_one_pass(variant):
    method, zero_lag, counts, truth, pk = _variant_record(variant, seconds=0.5, rate=1.3, seed=5)
    whole = _run(variant, counts, pk)
    demod = rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, method=method,
                                 fir_combination=zero_lag, pickoff=pk is not None)
    cuts = [1, 2, 333, 1000, 1001, 1789]
    parts = [demod.process(c, pickoff=None if pk is None else p)
             for c, p in zip(np.split(counts, cuts), np.split(pk if pk is not None else counts, cuts))]
    for f in FIELDS:
        np.testing.assert_array_equal(np.concatenate([getattr(p, f) for p in parts]),
                                      getattr(whole, f), err_msg=f)


@pytest.mark.parametrize("variant", VARIANTS, ids=_id)
def test_float_build_and_a_counter_at_2_pow_40(variant):
    _, _, counts, truth, pk = _variant_record(variant, seconds=1.0, rate=50.0, seed=3)
    dbl = _run(variant, counts, pk)
    far = _run(variant, counts + 2**40, pk)
    flt = _run(variant, counts + 2**40, pk, precision="float")
    for f in ("zero_lag", "fir", "stripped"):
        # exact but for the last bit of a double at 2^40 (2^-12 pulse)
        assert np.abs((getattr(far, f) - 2**40) - getattr(dbl, f)).max() <= 2.0**-12, f
        err = np.abs((getattr(flt, f) - 2**40) - getattr(dbl, f))[2000:]
        assert err.max() < 0.1, (f, err.max())
    np.testing.assert_array_equal(far.gains, dbl.gains)


def test_generic_kalman_is_the_pipeline_bit_for_bit(design):
    counts, _ = dithered_record(seconds=1.0, rate=3.7, start=123456, seed=1)
    n = counts.size
    outs = []
    for core in (_core.Pipeline(design.fir_taps, design.bandpass_sos, DEFAULT_KALMAN),
                 _core.Demod("kalman", design.fir_taps, design.bandpass_sos,
                             {**DEFAULT_KALMAN, "zero_lag": True})):
        zl, fir, st, g = np.empty(n), np.empty(n), np.empty(n), np.empty((n, 2))
        if isinstance(core, _core.Pipeline):
            core.process(counts, zl, fir, st, g)
        else:
            core.process(counts, None, zl, fir, st, g)
        outs.append((zl, fir, st, g))
    for a, b in zip(*outs):
        np.testing.assert_array_equal(a, b)


def test_python_and_c_share_the_defaults():
    c = _core.default_demod_config()
    assert c["lms_mu"] == _methods.DEFAULT_LMS["lms_mu"]
    assert c["rls_lambda"] == _methods.DEFAULT_RLS["rls_lambda"]
    assert c["rls_p0"] == _methods.DEFAULT_RLS["rls_p0"]
    pole = math.exp(-2 * math.pi * _methods.DEFAULT_LMS["hp_hz"] / 4000.0)
    assert c["lms_hp_pole"] == pytest.approx(pole, abs=1e-15)
    assert c["rls_hp_pole"] == pytest.approx(pole, abs=1e-15)
    assert c["notch_bandwidth_hz"] == _methods.DEFAULT_NOTCH["notch_bandwidth_hz"]
    assert c["notch_mu"] == _methods.DEFAULT_NOTCH["notch_mu"]
    assert c["notch_track_hz"] == _methods.DEFAULT_NOTCH["notch_track_hz"]


def test_gains_of_methods_without_them_are_nan():
    counts, _ = dithered_record(seconds=0.3, seed=4)
    for method in ("fir", "integer-period"):
        assert np.isnan(rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method=method).gains).all()
    notch = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="notch", notch_mu=0.0)
    c = -math.cos(2 * math.pi * 343.0 / 4000.0)
    np.testing.assert_allclose(notch.gains[:, 0], c, atol=1e-12)


def test_period_measured_from_the_data():
    counts, _ = dithered_record(seconds=1.0, dither_hz=351.5, rate=0.4, seed=9)
    out = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="integer-period", period_samples="measure")
    assert out.settings[0]["period_samples_used"] == pytest.approx(4000.0 / 351.5, rel=1e-3)
    assert _methods.measure_dither_hz(counts, 4000.0) == pytest.approx(351.5, abs=0.05)


def test_strippers_on_simulated_scenarios():
    # A smoke test of the defaults on the simulator (the tuning is in docs/methods.md): every
    # zero-lag output within a pulse or two of the truth on a static gyro.
    rec = simulate("static", 1.5, seed=4)
    for method, zero_lag in (("kalman", True), ("lms", False), ("lms", True), ("rls", False),
                             ("rls", True), ("notch", True)):
        out = rlgdemod.demodulate(rec.counts, fs=4000.0, method=method, fir_combination=zero_lag,
                                  counter_bits=rec.counter_bits)
        e = (out.zero_lag - rec.truth)[2000:]
        assert np.std(e) < 1.0, (method, zero_lag, np.std(e))


# --------------------------------------------------------------------------------------------------
# input errors


@pytest.mark.parametrize("kwargs, match", [
    (dict(method="magic"), "unknown method 'magic'; valid: kalman, fir"),
    (dict(method="fir", fir_combination=True), "fir_combination=True needs a stripper"),
    (dict(method="notch", pickoff=np.zeros(800)), "takes no pickoff"),
    (dict(method="lms", pickoff=np.zeros(799)), r"pickoff has shape \(799,\), the counts \(800,\)"),
    (dict(method="lms", q1=1e-3),
     r"unknown setting q1 \(a setting of kalman-paper, not of lms\) for method 'lms'"),
    (dict(method="rls", rls_lambda=1.5), r"rls_lambda \(gyro 0\) must be in \(0, 1\]"),
    (dict(method="lms", lms_mu=-1.0), "lms_mu .* must be positive"),
    (dict(method="integer-period", period_samples=1.0), "period_samples .* 2 to 1024"),
    (dict(method="kalman", fir_combination="yes"), "fir_combination must be True, False or None"),
])
def test_input_errors_name_what_is_wrong(kwargs, match):
    counts, _ = dithered_record(seconds=0.2, seed=1)
    with pytest.raises(InputError, match=match):
        rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, **kwargs)


def test_pickoff_required_in_every_chunk_and_finite():
    counts, truth = dithered_record(seconds=0.2, seed=1)
    d = rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, method="rls", pickoff=True)
    with pytest.raises(InputError, match="takes a pickoff with every chunk"):
        d.process(counts)
    pk = pickoff_for(counts, truth)
    pk[17] = np.nan
    with pytest.raises(InputError, match="pickoff sample 17 is not finite"):
        d.process(counts, pickoff=pk)
    with pytest.raises(InputError, match="without pickoff=True"):
        rlgdemod.Demodulator(fs=4000.0, dither_hz=343.0, method="rls").process(counts, pickoff=pk)
