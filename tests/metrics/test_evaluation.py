"""Tests of rlgdemod.metrics (evaluation, kernels, table) on synthetic records with known answers."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from rlgdemod.metrics import kernels
from rlgdemod.errors import InputError
from rlgdemod.metrics import evaluate, format_table, oadev
from rlgdemod.metrics.evaluation import MIN_EVAL_SAMPLES
from conftest import D, FS, delayed, demod_result, dither_case, motion

PA = 0.466


@pytest.fixture(scope="module")
def moving():
    """3 s at 4 kHz of motion, its FIR exactly D late, a zero-lag output with white noise 0.3."""
    t = np.arange(int(3 * FS)) / FS
    truth = motion(t)
    noise = np.random.default_rng(7).normal(0.0, 0.3, t.size)
    return t, truth, noise


def test_rms_of_white_noise(moving):
    t, truth, noise = moving
    m = evaluate(demod_result(truth + noise, fir=delayed(truth, D)), truth)
    vt = m["axes"][0]["vs_truth"]
    s0 = m["settle_samples"]
    assert vt["n_samples"] == t.size - s0
    assert vt["zero_lag_err_rms_pulses"] == pytest.approx(0.3, rel=0.03)
    rms = np.sqrt(np.mean(noise[s0:] ** 2))
    assert vt["zero_lag_err_rms_pulses"] == pytest.approx(rms, rel=1e-12)
    assert vt["zero_lag_err_max_abs_pulses"] == pytest.approx(np.abs(noise[s0:]).max(), rel=1e-12)
    assert vt["zero_lag_err_rms_arcsec"] == pytest.approx(rms * PA, rel=1e-12)
    # the delayed FIR's error is the motion over D samples: ~ rate * D / fs, large
    assert vt["fir_err_rms_pulses"] > 5.0


def test_fir_exactly_delayed_gives_lag_d_and_zero_strip_error(moving):
    _, truth, noise = moving
    m = evaluate(demod_result(truth + noise, fir=delayed(truth, D), stripped=truth.copy()), truth)
    ax = m["axes"][0]
    assert m["fir_delay_samples"] == D and m["fir_delay_ms"] == pytest.approx(10.0)
    # exact at the integer minimum; the parabola through its neighbours moves it by < 1e-3
    assert ax["vs_truth"]["fir_lag_samples"] == pytest.approx(D, abs=1e-3)
    assert ax["vs_truth"]["fir_lag_ms"] == pytest.approx(10.0, abs=1e-3)
    assert abs(ax["vs_truth"]["zero_lag_lag_samples"]) < 0.05
    vf = ax["vs_fir"]
    assert vf["strip_err_std_pulses"] == pytest.approx(0.0, abs=1e-9)
    assert vf["strip_err_max_abs_pulses"] == pytest.approx(0.0, abs=1e-9)
    assert vf["increment_err_max_abs_pulses"] == pytest.approx(0.0, abs=1e-9)
    assert vf["zero_lag_err_std_pulses"] == pytest.approx(0.3, rel=0.03)
    assert vf["n_samples"] == truth.size - m["settle_samples"] - D


def test_a_record_with_gaps_compares_each_sample_with_its_own_fir_angle():
    # given samples of a moving record with gaps: fir[k] is the angle of sample number
    # numbers[k] - D, which across a gap is not sample k - D's; without the numbers the FIR
    # comparison is off by the motion over the gap, with them only the pairs a gap lies between
    # are left out, and the rest is exact
    numbers = np.delete(np.arange(int(3 * FS) + 60), np.r_[3000:3020, 7000:7001, 9000:9039])
    t = numbers / FS
    angle = motion(t)
    st = angle + 0.25
    fir = motion((numbers - D) / FS)
    blind = evaluate(demod_result(angle.copy(), fir=fir, stripped=st))["axes"][0]["vs_fir"]
    assert blind["zero_lag_err_max_abs_pulses"] > 10.0
    m = evaluate(demod_result(angle.copy(), fir=fir, stripped=st), sample_numbers=numbers)
    ax = m["axes"][0]
    vf = ax["vs_fir"]
    assert vf["zero_lag_err_max_abs_pulses"] == pytest.approx(0.0, abs=1e-9)
    assert vf["strip_err_max_abs_pulses"] == pytest.approx(0.25, abs=1e-9)
    assert vf["increment_err_max_abs_pulses"] == pytest.approx(0.0, abs=1e-9)
    assert vf["n_samples"] == numbers.size - m["settle_samples"] - D - 3 * D
    assert vf["increment_n_samples"] == numbers.size - m["settle_samples"] - 2 * D - 3 * 2 * D
    assert any("3 gaps" in n for n in ax["notes"])
    # no gaps: the numbers change nothing
    k = np.arange(numbers.size)
    plain = demod_result(motion(k / FS), fir=motion((k - D) / FS), stripped=motion(k / FS))
    assert evaluate(plain, sample_numbers=k) == evaluate(plain)
    with pytest.raises(InputError, match="one number per sample"):
        evaluate(plain, sample_numbers=k[:-1])


def test_fractional_lag_is_refined():
    t = np.arange(int(3 * FS)) / FS
    lag = 2.5  # samples
    m = evaluate(demod_result(motion(t - lag / FS)), motion(t))
    assert m["axes"][0]["vs_truth"]["zero_lag_lag_samples"] == pytest.approx(lag, abs=0.02)


def test_offset_is_not_read_as_lag(moving):
    # a constant offset (arbitrary counter start, truncation bias) on a moving record
    _, truth, noise = moving
    out = demod_result(truth + 1234.5 + noise, fir=delayed(truth, D) - 0.5)
    vt = evaluate(out, truth)["axes"][0]["vs_truth"]
    assert abs(vt["zero_lag_lag_samples"]) < 0.05
    assert vt["fir_lag_samples"] == pytest.approx(D, abs=1e-3)


def test_pure_ramp_has_no_lag():
    # on a constant rate a shift is an offset: the lag cannot be measured
    t = np.arange(int(2 * FS)) / FS
    ax = evaluate(demod_result(500.0 * (t - 3 / FS)), 500.0 * t)["axes"][0]
    assert ax["vs_truth"]["zero_lag_lag_samples"] is None


def test_lag_beyond_the_search_range():
    t = np.arange(int(3 * FS)) / FS
    late = demod_result(motion(t - 150 / FS))
    ax = evaluate(late, motion(t))["axes"][0]  # default search +-max(100, 2 * delay) samples
    assert ax["vs_truth"]["lag_search_samples"] == 100
    assert ax["vs_truth"]["zero_lag_lag_samples"] is None
    assert any("edge of the +-100 sample search" in note for note in ax["notes"])
    vt = evaluate(late, motion(t), max_lag_samples=200)["axes"][0]["vs_truth"]
    assert vt["zero_lag_lag_samples"] == pytest.approx(150.0, abs=0.02)


def test_static_record_has_no_lag_and_says_why():
    n = int(2 * FS)
    truth = np.full(n, 12.0)
    zl = truth + np.random.default_rng(1).normal(0.0, 0.5, n)
    ax = evaluate(demod_result(zl), truth)["axes"][0]
    assert ax["vs_truth"]["zero_lag_lag_samples"] is None
    assert ax["vs_truth"]["zero_lag_lag_ms"] is None
    assert any(note.startswith("zero_lag lag undefined: ") and "static" in note
               for note in ax["notes"])


def test_drift_of_offset_plus_linear_error(moving):
    t, truth, _ = moving
    c, r = 3.0, 0.8  # pulses, pulses/s
    m = evaluate(demod_result(truth + c + r * t), truth)
    vt, s0, n = m["axes"][0]["vs_truth"], m["settle_samples"], t.size
    w = int(FS)  # 1 s windows fit in the 2.75 s settled record
    assert vt["drift_window_s"] == 1.0
    expected = r * (n - w - s0) / FS  # mean of r*t over [n-w, n) minus over [s0, s0+w)
    assert vt["zero_lag_drift_pulses"] == pytest.approx(expected, rel=1e-9)
    assert vt["zero_lag_drift_arcsec"] == pytest.approx(expected * PA, rel=1e-9)


def test_drift_window_shrinks_on_short_records():
    t = np.arange(int(1.25 * FS)) / FS
    truth = motion(t)
    ax = evaluate(demod_result(truth + 0.5 * t), truth)["axes"][0]
    assert ax["vs_truth"]["drift_window_s"] == pytest.approx(0.5)
    assert any("drift" in note for note in ax["notes"])


@pytest.mark.parametrize("how", ["argument", "settings", "spectral_peak"])
def test_residual_dither_db(how):
    f_d, a_raw, a_err = 343.3, 480.0, 0.9
    _, truth, counts, zl = dither_case(f_d, a_raw, a_err)
    settings = [{"dither_hz": 345.0}] if how == "settings" else None
    kw = {"dither_hz": 341.0} if how == "argument" else {}
    dm = evaluate(demod_result(zl, settings=settings), truth, counts=counts, **kw)["axes"][0]["dither"]
    assert dm["dither_hz_source"] == how
    assert dm["reference"] == "truth"
    assert dm["dither_peak_hz"] == pytest.approx(f_d, abs=0.15)
    expected_db = 20 * math.log10(a_err / a_raw)
    assert dm["zero_lag_residual_dither_db"] == pytest.approx(expected_db, abs=0.1)
    # the absolute amplitudes too: 4x zero padding keeps the Hann scalloping below 0.1 dB
    assert 20 * math.log10(dm["raw_dither_amplitude_pulses"] / a_raw) == pytest.approx(0.0, abs=0.1)
    assert dm["zero_lag_residual_amplitude_arcsec"] == pytest.approx(
        dm["zero_lag_residual_amplitude_pulses"] * PA, rel=1e-12)


def test_residual_dither_against_aligned_fir_without_truth():
    f_d, a_raw, a_err = 343.3, 480.0, 0.9
    _, truth, counts, zl = dither_case(f_d, a_raw, a_err)
    ax = evaluate(demod_result(zl, fir=delayed(truth, D), stripped=zl.copy()), counts=counts,
                  dither_hz=f_d)["axes"][0]
    dm = ax["dither"]
    assert dm["reference"] == "aligned_fir" and "fir_residual_dither_db" not in dm
    expected_db = 20 * math.log10(a_err / a_raw)
    assert dm["stripped_residual_dither_db"] == pytest.approx(expected_db, abs=0.1)


def test_residual_dither_omitted_without_counts(moving):
    _, truth, _ = moving
    ax = evaluate(demod_result(truth.copy()), truth)["axes"][0]
    assert "dither" not in ax
    assert any("residual dither omitted" in note for note in ax["notes"])


def _plain_lag_variance(x, ref, start, max_lag):
    """The lag search's variance by its definition: one pass per shift, mean removed."""
    k0, k1 = max(start, max_lag), x.size - max_lag
    var = []
    for s in range(-max_lag, max_lag + 1):
        e = x[k0:k1] - ref[k0 - s:k1 - s]
        e = e - e.mean()
        var.append(float(e @ e) / e.size)
    return np.array(var)


@pytest.mark.parametrize("kind", ["static_on_a_big_count", "fast_ramp", "turntable", "random_walk",
                                  "dither_and_ramp"])
@pytest.mark.parametrize("max_lag", [1, 2, 7, 100])
def test_lag_search_matches_one_pass_per_shift(kind, max_lag):
    """The lag search reads every shift's variance from correlations, not a pass per shift: it
    must give the definition's curve, exactly at the minimum the lag is read from."""
    rng = np.random.default_rng(max_lag)
    n = 9000
    k = np.arange(n, dtype=float)
    ref = {"static_on_a_big_count": 3e9 + 0.01 * k + rng.normal(0.0, 0.3, n),
           "fast_ramp": 193.0 * k + 3e8,
           "turntable": 2e5 * np.sin(2 * np.pi * 1.3 * k / FS) + 50.0 * k,
           "random_walk": 10.0 * np.cumsum(rng.normal(size=n)),
           "dither_and_ramp": 500.0 * np.sin(2 * np.pi * 343.0 * k / FS) + 0.3 * k}[kind]
    late = min(max_lag - 1, 40)
    signals = {"late": delayed(ref, late) + rng.normal(0.0, 0.3, n) - 0.5,
               "quantised": np.floor(ref + rng.uniform(size=n))}
    start = 3 * max_lag + 11
    shifts, var = kernels.lag_misfit(signals, ref, start, max_lag)
    assert shifts.tolist() == list(range(-max_lag, max_lag + 1))
    for name, x in signals.items():
        plain = _plain_lag_variance(x, ref, start, max_lag)
        np.testing.assert_allclose(var[name], plain, rtol=1e-8, atol=1e-12)
        i = int(np.argmin(plain))
        edge = slice(max(i - 1, 0), i + 2)
        np.testing.assert_allclose(var[name][edge], plain[edge], rtol=1e-12)
        lag, why = kernels.lag_from_misfit(shifts, var[name])
        plain_lag, plain_why = kernels.lag_from_misfit(shifts, plain)
        assert (lag is None) == (plain_lag is None) and why == plain_why
        if lag is not None:
            assert lag == pytest.approx(plain_lag, rel=1e-12, abs=1e-12)


def test_lag_search_too_short_and_mismatched_lengths():
    x = np.arange(30.0)
    assert kernels.lag_misfit({"x": x}, x, 0, 10)[1] is None  # needs 3 x 10 + 1 samples
    with pytest.raises(InputError, match="lag search"):
        kernels.lag_misfit({"x": x, "y": x[:-1]}, x, 0, 2)


def test_oadev_matches_a_plain_loop():
    rng = np.random.default_rng(5)
    angle = np.cumsum(rng.normal(0.0, 1.0, 301))
    fs = 50.0
    tau, sig = oadev(angle, fs, pulse_arcsec=PA, m=[1, 3, 7, 150])
    theta = angle * PA
    for ti, si, m in zip(tau, sig, [1, 3, 7, 150]):
        terms = [(theta[k + 2 * m] - 2 * theta[k + m] + theta[k]) ** 2
                 for k in range(theta.size - 2 * m)]
        assert ti == m / fs
        assert si == pytest.approx(math.sqrt(sum(terms) / (2 * ti**2 * len(terms))), rel=1e-12)
    with pytest.raises(InputError, match="m must be in 1..150"):
        oadev(angle, fs, m=[151])


def test_oadev_of_white_rate_noise_gives_arw():
    fs, seconds, arw = 500.0, 400.0, 0.003  # Hz, s, deg/sqrt(h)
    n = int(fs * seconds)
    sigma_rate = 60.0 * arw * math.sqrt(fs)  # per-sample std of the rate, deg/h
    rate = np.random.default_rng(11).normal(0.0, sigma_rate, n)
    angle = np.cumsum(rate / fs / PA)  # deg/h (= arcsec/s) x s / (arcsec/pulse) = pulses
    m = evaluate(demod_result(angle, fs=fs, delay=D))
    al = m["axes"][0]["allan"]
    assert al["arw_tau_s"] == 1.0 and 1.0 in al["tau_s"]
    assert al["zero_lag_arw_deg_per_sqrt_h"] == pytest.approx(arw, rel=0.10)
    tau = np.array(al["tau_s"])
    sig = np.array(al["zero_lag_oadev_deg_per_h"])
    assert np.all(np.diff(tau) > 0) and len(tau) == len(sig)
    fit = (tau >= 0.01) & (tau <= 10.0)
    slope = np.polyfit(np.log10(tau[fit]), np.log10(sig[fit]), 1)[0]
    assert slope == pytest.approx(-0.5, abs=0.05)
    # no truth: no error curve
    assert "zero_lag_err_oadev_deg_per_h" not in al


def test_allan_of_the_error_with_truth(moving):
    t, truth, noise = moving
    al = evaluate(demod_result(truth + noise), truth)["axes"][0]["allan"]
    # the motion dominates the output's Allan deviation, not the error's
    assert al["zero_lag_err_arw_deg_per_sqrt_h"] < 0.01 * al["zero_lag_arw_deg_per_sqrt_h"]


def test_increment_error_hand_made():
    # fir = an arbitrary angle; stripped[k] = fir[k + d] + e[k] with e = 0.5 * (-1)**k
    n, d = 80, 1  # settle_s = 0: the FIR comparison runs over k = 0 .. n - d - 1
    rng = np.random.default_rng(2)
    fir = np.cumsum(rng.normal(0.0, 3.0, n))
    e = 0.5 * (-1.0) ** np.arange(n)
    stripped = np.concatenate([fir[d:], fir[-1:] + 7.0]) + e  # the last d: no aligned FIR
    out = demod_result(stripped.copy(), fir=fir, stripped=stripped, fs=10.0, delay=d)
    vf = evaluate(out, settle_s=0.0)["axes"][0]["vs_fir"]
    # an alternating +-a sequence of odd length L has mean +-a/L and std a * sqrt(1 - 1/L**2)
    assert vf["n_samples"] == n - d == 79
    assert vf["strip_err_std_pulses"] == pytest.approx(0.5 * math.sqrt(1 - 1 / 79**2), rel=1e-12)
    assert vf["strip_err_max_abs_pulses"] == pytest.approx(0.5, rel=1e-12)
    # e[k] - e[k-1] = +-1 for k = 1 .. 78: even length, mean 0
    assert vf["increment_n_samples"] == n - 2 * d == 78
    assert vf["increment_err_std_pulses"] == pytest.approx(1.0, rel=1e-12)
    assert vf["increment_err_max_abs_pulses"] == pytest.approx(1.0, rel=1e-12)
    assert vf["increment_err_max_abs_arcsec"] == pytest.approx(PA, rel=1e-12)
    assert vf["increment_window_samples"] == d and vf["increment_window_ms"] == pytest.approx(100.0)
    # a plain loop over the definition, with d = 2 and a random error: e[k] - e[k-2]
    d = 2
    e = rng.normal(0.0, 1.0, n)
    stripped = np.concatenate([fir[d:], fir[-d:]]) + e
    vf = evaluate(demod_result(stripped.copy(), fir=fir, stripped=stripped, fs=10.0, delay=d),
                  settle_s=0.3)["axes"][0]["vs_fir"]
    s0 = 3
    inc = [(stripped[k] - stripped[k - d]) - (fir[k + d] - fir[k]) for k in range(s0 + d, n - d)]
    assert vf["increment_n_samples"] == len(inc)
    assert vf["increment_err_std_pulses"] == pytest.approx(np.std(inc), rel=1e-12)
    assert vf["increment_err_max_abs_pulses"] == pytest.approx(np.max(np.abs(inc)), rel=1e-12)


def test_two_axes_give_per_axis_metrics(moving):
    t, truth, noise = moving
    stds = [0.1, 0.3, 0.9]
    truth3 = np.column_stack([truth, -0.5 * truth, truth + 10.0])
    zl3 = truth3 + np.column_stack([s / 0.3 * noise for s in stds])
    rng = np.random.default_rng(4)
    dither3 = [400.0 * np.sin(2 * np.pi * f * t) + rng.normal(0, 0.3, t.size)
               for f in (330.0, 343.0, 356.0)]
    counts3 = truth3 + np.column_stack(dither3)
    out = demod_result(zl3, fir=np.column_stack([delayed(c, D) for c in truth3.T]))
    m = evaluate(out, truth3, counts=counts3, dither_hz=[330.0, 343.0, 356.0])
    assert m["n_axes"] == 3 and [a["axis"] for a in m["axes"]] == [0, 1, 2]
    for j, s in enumerate(stds):
        ax = m["axes"][j]
        assert ax["vs_truth"]["zero_lag_err_rms_pulses"] == pytest.approx(s, rel=0.03)
        assert ax["vs_truth"]["fir_lag_samples"] == pytest.approx(D, abs=1e-3)
        assert ax["dither"]["dither_peak_hz"] == pytest.approx([330.0, 343.0, 356.0][j], abs=0.15)
        one = evaluate(demod_result(zl3[:, j], fir=out.fir[:, j]), truth3[:, j], counts=counts3[:, j],
                       dither_hz=[330.0, 343.0, 356.0][j])
        assert one["axes"][0]["vs_truth"] == ax["vs_truth"]
        assert one["axes"][0]["dither"] == ax["dither"]
    table = format_table(m)
    assert table.startswith("rlgdemod evaluate: method kalman, 3 axes, ")
    assert "axis 0" in table and "axis 2" in table
    with pytest.raises(InputError, match="dither_hz has 2 values for 3 axes"):
        evaluate(out, truth3, counts=counts3, dither_hz=[330.0, 343.0])


def test_json_serialisable_and_units_in_keys(moving):
    _, truth, counts, zl = dither_case()
    m = evaluate(demod_result(zl), truth, counts=counts)
    text = json.dumps(m, allow_nan=False)
    assert "strip_err_std_arcsec" in text and "zero_lag_err_rms_pulses" in text
    units = ("_pulses", "_arcsec", "_samples", "_ms", "_s", "_hz", "_db", "_deg_per_h",
             "_deg_per_sqrt_h")
    unitless = {"method", "n_axes", "axes", "axis", "notes", "reference", "dither_hz_source",
                "vs_fir", "vs_truth", "dither", "allan"}  # names, counts and groups

    def walk(d):
        for key, value in d.items():
            assert key in unitless or key.endswith(units), key
            if isinstance(value, dict):
                walk(value)
    walk(m)
    for ax in m["axes"]:
        walk(ax)
    # a perfect output: residual dither undefined -> None, not -inf
    m = evaluate(demod_result(truth.copy()), truth, counts=counts)
    json.dumps(m, allow_nan=False)
    assert m["axes"][0]["dither"]["zero_lag_residual_dither_db"] is None


def test_format_table_has_units_and_notes(moving):
    _, truth, _ = moving
    text = format_table(evaluate(demod_result(np.full_like(truth, 5.0)), np.full_like(truth, 5.0)))
    lines = text.splitlines()
    assert lines[0].startswith("rlgdemod evaluate: method kalman, 1 axis, 12000 samples = 3 s")
    row = next(line for line in lines if line.startswith("strip_err_std ") and "arcsec" in line)
    assert row.split()[-1] == "0"
    assert any(line.split()[:3] == ["zero_lag_lag", "samples", "n/a"] for line in lines)
    assert any("deg/sqrt(h)" in line for line in lines)
    assert "notes:" in lines and any("no raw counts" in line for line in lines)


def test_input_errors(moving):
    _, truth, _ = moving
    good = demod_result(truth.copy())
    with pytest.raises(InputError, match="truth has 11999 samples, the output has 12000"):
        evaluate(good, truth[:-1])
    bad = truth.copy()
    bad[1234] = np.nan
    with pytest.raises(InputError, match="zero_lag has a non-finite value .* at sample 1234"):
        evaluate(demod_result(bad))
    bad2 = np.column_stack([truth, truth])
    bad2[77, 1] = np.inf
    with pytest.raises(InputError, match="stripped has a non-finite value .* at sample 77, axis 1"):
        evaluate(demod_result(np.column_stack([truth, truth]), stripped=bad2,
                        fir=np.column_stack([truth, truth])))
    short = 1000 + 2 * D + MIN_EVAL_SAMPLES
    with pytest.raises(InputError, match=f"{short - 1} samples, need at least {short}"):
        evaluate(demod_result(truth[:short - 1]))
    evaluate(demod_result(truth[:short]))  # just enough
    with pytest.raises(InputError, match="fs = 2000.0 Hz given, but the output says 4000.0"):
        evaluate(good, fs=2000.0)
    with pytest.raises(InputError, match="no attribute 'fir'"):
        evaluate(argparse.Namespace(zero_lag=truth, stripped=truth, delay=D, fs=FS))
    with pytest.raises(InputError, match="settle_s must be >= 0"):
        evaluate(good, settle_s=-1.0)


def _same(a, b, path=""):
    """Equal to the bit: dicts, lists, arrays (NaN equal to NaN), numbers, strings, None."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), path
        for k in a:
            _same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b, err_msg=path)
    else:
        assert a == b or (a != a and b != b), path


def test_passes_on_threads_give_the_serial_numbers_to_the_bit(moving, monkeypatch):
    """The metrics' passes run on passes.THREADS threads: every number, curve and note (in its
    order) is the one of the passes run one after the other, on three gyros with truth, counts and
    notes from several groups."""
    from rlgdemod.metrics import evaluation, passes

    t, truth, noise = moving
    truth3 = np.column_stack([truth, -0.5 * truth, truth + 10.0])
    zl3 = truth3 + np.column_stack([s * noise for s in (0.3, 1.0, 3.0)])
    counts3 = truth3 + np.column_stack([400.0 * np.sin(2 * np.pi * f * t)
                                        for f in (330.0, 343.0, 356.0)])
    out = demod_result(zl3, fir=np.column_stack([delayed(c, D) for c in truth3.T]))
    runs = {}
    for threads in (1, 2, 3):
        monkeypatch.setattr(passes, "THREADS", threads)
        runs[threads] = evaluation.evaluate_with_curves(out, truth3, counts=counts3,
                                                        settle_s=0.3)
    assert runs[1][0]["axes"][0]["notes"]  # notes to keep in order (the short record's ARW)
    for threads in (2, 3):
        _same(runs[1], runs[threads])
    # an error in a pass on a thread is raised to the caller as it is
    monkeypatch.setattr(passes, "THREADS", 2)
    monkeypatch.setattr(evaluation, "oadev", lambda *a, **k: (_ for _ in ()).throw(
        InputError("from a thread")))
    with pytest.raises(InputError, match="from a thread"):
        evaluation.evaluate(out, truth3)
