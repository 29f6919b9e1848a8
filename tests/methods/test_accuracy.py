"""Accuracy targets of issue 6 on the simulator's scenarios, zero lag throughout, with nothing given
but the counts and fs (the dither frequency, the filters and the noise parameters are found in the
record). Fixed seed, 4 s records, error zero_lag - truth after the first second.

Where a target is not reached the test is an xfail whose reason holds the measured figure; the
targets themselves are the issue's and are not loosened.
"""

import numpy as np
import pytest

import rlgdemod
from rlgdemod.sim.simulator import simulate

pytestmark = pytest.mark.slow  # every accuracy-table scenario, ~5 s each (.ci/run runs it)

SECONDS, SEED, SKIP_S = 4.0, 1, 1.0

# scenario, overrides, RMS target, max target (pulses)
TARGETS = [
    ("static", {}, 0.15, 1.0),
    ("slow_tracking", {}, 0.15, 1.0),
    ("high_rate", {}, 0.15, 1.0),
    ("harmonics", {}, 0.15, 1.0),
    ("dither_drift", {}, 0.15, 1.0),
    ("fast_tracking", {}, 0.2, 1.0),
    ("noise_strong", {}, 0.25, 1.5),
    ("radar_scan", {}, 0.25, 1.5),
    ("far_dither", {}, 0.15, 1.0),
    ("static", {"dither_hz": 200.0}, 0.15, 1.0),
    pytest.param("static", {"dither_hz": 800.0}, 0.15, 1.0, marks=pytest.mark.xfail(
        strict=False, reason="at the quantisation floor: 0.1495 RMS / 0.41 max pulses (4 s, seed 1), "
        "0.144 with seed 3, where the 10 ms-late FIR's own error is 0.142 and 0.139. At exactly fs/5 "
        "the dither repeats every 5 samples, so a static gyro's quantisation error is periodic, not "
        "white, and drifts slowly into the body band (test_kalman_iq_at_fs_over_5_is_fir_grade)")),
    ("fast_tracking", {"dither_hz": 250.0}, 0.2, 1.0),
    ("noise_strong", {"dither_hz": 700.0}, 0.25, 1.5),
    ("three_axes", {}, 0.15, 1.0),
]


def _errors(rec, method):
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method=method, counter_bits=rec.counter_bits)
    k0 = int(SKIP_S * rec.fs)
    e = out.zero_lag[k0:] - rec.truth[k0:]
    return np.sqrt(np.mean(e * e, axis=0)), np.max(np.abs(e), axis=0)


@pytest.mark.parametrize("scenario, overrides, rms_target, max_target", TARGETS)
def test_kalman_iq_reaches_the_target(scenario, overrides, rms_target, max_target):
    rec = simulate(scenario, seconds=SECONDS, seed=SEED, **overrides)
    rms, peak = _errors(rec, "kalman-iq")
    assert np.all(rms <= rms_target), (scenario, overrides, rms)
    assert np.all(peak <= max_target), (scenario, overrides, peak)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_kalman_iq_at_fs_over_5_is_fir_grade(seed):
    # A dither at exactly fs/5 makes the quantisation error periodic; what is left of it in the body
    # band is the floor of any demodulator, the delayed FIR included. Zero lag must stay at that floor.
    rec = simulate("static", seconds=SECONDS, seed=seed, dither_hz=800.0)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    k0, d = int(SKIP_S * rec.fs), out.delay
    e_zl = out.zero_lag[k0:] - rec.truth[k0:]
    e_fir = out.fir[k0 + d:] - rec.truth[k0:-d]
    rms_zl, rms_fir = np.sqrt(np.mean(e_zl ** 2)), np.sqrt(np.mean(e_fir ** 2))
    assert rms_zl <= 1.1 * rms_fir and np.max(np.abs(e_zl)) <= 1.0, (rms_zl, rms_fir)


@pytest.mark.parametrize("scenario", ["static", "fast_tracking", "turntable", "radar_scan",
                                      "noise_mild", "noise_strong", "harmonics", "dither_drift",
                                      "three_axes"])
def test_kalman_iq_beats_the_paper(scenario):
    rec = simulate(scenario, seconds=SECONDS, seed=SEED)
    rms_iq, max_iq = _errors(rec, "kalman-iq")
    rms_p, max_p = _errors(rec, "kalman-paper")
    assert np.all(rms_iq < rms_p) and np.all(max_iq < max_p), (rms_iq, rms_p, max_iq, max_p)


def test_the_paper_still_reproduces_its_figures():
    # Seed paper, section 3: zero-lag (stripping) error within about +-1 pulse, its std below 1 pulse
    # against the aligned FIR; the 10 ms (D-sample) increment error within +-2 pulses.
    from rlgdemod.metrics.evaluation import evaluate

    rec = simulate("turntable", seconds=SECONDS, seed=SEED)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method="kalman-paper", dither_hz=343.0,
                              counter_bits=rec.counter_bits)
    m = evaluate(out, counts=rec.unwrapped(), truth=rec.truth)
    vs_fir = m["axes"][0]["vs_fir"] if "axes" in m else m["vs_fir"]
    assert vs_fir["zero_lag_err_std_pulses"] < 1.0
    assert vs_fir["increment_err_max_abs_pulses"] <= 2.0


# A default must be safe on a record that is at rest through the tuning window and manoeuvres later
# (kalman-iq tuned on its first 4 s used to pick the quietest body noise: 1.16 RMS / 10.9 max pulses
# on the first case, 2.60 / 21.6 on the second, against the paper's 0.37 / 1.68 and 0.43 / 2.97).
STATIC_START = [
    ("turntable", {"static_s": 5.0}),
    ("turntable", {"static_s": 5.0, "accel_deg_s2": 400.0,   # scan-like reversals, 400 deg/s^2
                   "turntable_rates_deg_s": [90.0, -90.0, 90.0, -90.0, 90.0]}),
]


def _errors_of(rec, zl):
    k0 = int(SKIP_S * rec.fs)
    e = zl[k0:] - rec.truth[k0:]
    return np.sqrt(np.mean(e * e, axis=0)), np.max(np.abs(e), axis=0)


@pytest.mark.parametrize("scenario, overrides", STATIC_START)
def test_kalman_iq_static_start_then_manoeuvre(scenario, overrides):
    rec = simulate(scenario, seconds=10.0, seed=SEED, **overrides)
    rms_iq, max_iq = _errors(rec, "kalman-iq")
    rms_p, max_p = _errors(rec, "kalman-paper")
    assert np.all(rms_iq <= rms_p) and np.all(max_iq <= max_p), (rms_iq, rms_p, max_iq, max_p)


@pytest.mark.parametrize("scenario, overrides", STATIC_START)
def test_kalman_iq_streamed_static_start_keeps_the_floor(scenario, overrides):
    # streaming: tuning sees only the 4.5 s first chunk, at rest; the guard keeps q_body safe
    from rlgdemod.methods.kalman_iq_tuning import Q_BODY_SAFE

    rec = simulate(scenario, seconds=10.0, seed=SEED, **overrides)
    demod = rlgdemod.Demodulator(fs=rec.fs, counter_bits=rec.counter_bits)
    n1 = int(4.5 * rec.fs)
    zl = np.concatenate([demod.process(rec.counts[:n1]).zero_lag,
                         demod.process(rec.counts[n1:]).zero_lag])
    tuning = demod.settings[0]["tuning"]
    assert tuning["chosen"]["iq_q_body"] >= Q_BODY_SAFE and "no motion" in tuning["guard"]
    rms_iq, max_iq = _errors_of(rec, zl)
    rms_p, max_p = _errors(rec, "kalman-paper")
    assert np.all(rms_iq <= rms_p) and np.all(max_iq <= max_p), (rms_iq, rms_p, max_iq, max_p)


@pytest.mark.parametrize("scenario", ["turntable", "radar_scan"])
def test_kalman_iq_untuned_defaults_follow_manoeuvres(scenario):
    rec = simulate(scenario, seconds=SECONDS, seed=SEED)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, tune=False, counter_bits=rec.counter_bits)
    rms_iq, max_iq = _errors_of(rec, out.zero_lag)
    rms_p, max_p = _errors(rec, "kalman-paper")
    assert np.all(rms_iq <= rms_p) and np.all(max_iq <= max_p), (rms_iq, rms_p, max_iq, max_p)
