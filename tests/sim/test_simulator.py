"""Tests of rlgdemod.sim.simulator (its command line: tests/cli/test_simulate.py).

Each property is measured from the outputs with methods written here (FFT peak, Hilbert envelope,
overlapping Allan deviation, numerical integration of the documented rate profiles), not with the
simulator's own code.
"""

import json
import math
import tracemalloc

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy import integrate
from scipy.ndimage import maximum_filter1d
from scipy.signal import hilbert

from rlgdemod.sim import simulator as sim
from rlgdemod.errors import InputError

FS = 4000.0
PULSES_PER_DEG = 3600.0 / 0.466


# --------------------------------------------------------------------------------------------------
# independent measuring tools


def spectral_peak(x, fs, f_lo, f_hi, pad=16):
    """Frequency (Hz) and peak amplitude of the strongest sinusoid in [f_lo, f_hi] (Hann, zero-pad)."""
    x = np.asarray(x, float) - np.mean(x)
    w = np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x * w, pad * len(x)))
    f = np.fft.rfftfreq(pad * len(x), 1 / fs)
    band = (f >= f_lo) & (f <= f_hi)
    k = np.flatnonzero(band)[np.argmax(spec[band])]
    # parabolic refinement on the finely padded spectrum
    a, b, c = spec[k - 1], spec[k], spec[k + 1]
    delta = 0.5 * (a - c) / (a - 2 * b + c)
    return f[k] + delta * (f[1] - f[0]), 2 * (b - 0.25 * (a - c) * delta) / w.sum()


def amplitude_at(x, fs, freq):
    """Amplitude of the component of x at exactly `freq` Hz (Hann-windowed single-bin DFT)."""
    x = np.asarray(x, float) - np.mean(x)
    w = np.hanning(len(x))
    t = np.arange(len(x)) / fs
    return 2 * abs(np.sum(w * x * np.exp(-2j * np.pi * freq * t))) / w.sum()


def oadev(angle, fs, tau):
    """Overlapping Allan deviation of the rate (units of angle per s) at tau s, from angle samples."""
    m = int(round(tau * fs))
    d = angle[2 * m:] - 2 * angle[m:-m] + angle[:-2 * m]
    return math.sqrt(np.mean(d * d) / (2 * (m / fs) ** 2))


def integrate_rate(rate, times, kinks=()):
    """Angle (deg) at `times` of rate(t) (deg/s) from 0, by adaptive quadrature between the kinks."""
    edges = np.unique(np.concatenate([[0.0], times, [k for k in kinks if k < times[-1]]]))
    pieces = [integrate.quad(rate, a, b, epsabs=1e-13, epsrel=1e-13, limit=200)[0]
              for a, b in zip(edges[:-1], edges[1:])]
    cum = np.concatenate([[0.0], np.cumsum(pieces)])
    return cum[np.searchsorted(edges, times)]


# --------------------------------------------------------------------------------------------------
# dither: frequency, amplitude, drift, harmonics


@pytest.mark.parametrize("scenario, overrides, f_hz, amp", [
    ("static", {}, 343.0, 500.0),
    ("far_dither", {}, 560.0, 500.0),
    ("static", {"dither_hz": 411.3, "dither_pulses": 120.0, "q_factor": 80.0}, 411.3, 120.0),
])
def test_dither_frequency_and_amplitude_match_the_settings(scenario, overrides, f_hz, amp):
    rec = sim.simulate(scenario, seconds=2.0, seed=4, **overrides)
    seen = rec.counts - rec.truth  # dither + counter quantisation, as a demodulator sees it
    f, a = spectral_peak(seen, FS, 50, FS / 2 - 1)
    assert f == pytest.approx(f_hz, abs=0.05)
    assert a == pytest.approx(amp, rel=0.005)


def test_dither_drift_moves_the_frequency_by_the_asked_hz():
    rec = sim.simulate("dither_drift", seconds=20.0, seed=1)  # 3 Hz over the record
    n = int(2 * FS)
    f_first, _ = spectral_peak(rec.dither[:n], FS, 300, 400)
    f_last, _ = spectral_peak(rec.dither[-n:], FS, 300, 400)
    assert f_first == pytest.approx(343.0 + 3.0 * 1 / 20, abs=0.05)  # mean over the first 2 s
    assert f_last == pytest.approx(346.0 - 3.0 * 1 / 20, abs=0.05)
    for rec in (rec, sim.simulate("dither_drift", seconds=2.0, seed=1),  # 1.5 Hz/s
                sim.simulate("static", seconds=10.0, dither_thermal_hz=2.0, dither_thermal_period_s=5.0)):
        env = np.abs(hilbert(rec.dither))[400:-400]
        assert np.ptp(env) / 500 < 0.005  # the resonator follows the drift: amplitude held
    t = np.arange(len(rec)) / FS
    phase = 2 * np.pi * (343.0 * t + 2.0 * 5.0 / (2 * np.pi) * (1 - np.cos(2 * np.pi * t / 5.0)))
    analytic = hilbert(rec.dither)[400:-400] * np.exp(-1j * phase[400:-400])
    assert np.ptp(np.unwrap(np.angle(analytic))) < 0.05  # rad: the frequency follows the drift law


def test_harmonics_have_the_asked_relative_amplitudes():
    rec = sim.simulate("harmonics", seconds=2.0, seed=2)  # 1 % 3rd, 0.5 % 5th
    seen = rec.counts - rec.truth
    f1, a1 = spectral_peak(seen, FS, 300, 400)
    assert amplitude_at(seen, FS, 3 * f1) / a1 == pytest.approx(0.01, rel=0.05)
    assert amplitude_at(seen, FS, 5 * f1) / a1 == pytest.approx(0.005, rel=0.1)
    clean = sim.simulate("static", seconds=2.0, seed=2)
    assert amplitude_at(clean.dither, FS, 3 * 343.0) < 1e-3


# --------------------------------------------------------------------------------------------------
# noise injection: amplitude wander and hold times


def recovered_drive(rec, q=200.0, f=343.0, amp=500.0):
    """Drive level (1 = nominal) inverted from the Hilbert envelope: A + tau dA/dt = level * amp."""
    env = np.abs(hilbert(rec.dither))
    tau = q / (math.pi * f)  # envelope time constant of the resonator, s
    return ((env + tau * np.gradient(env) * rec.fs) / amp)[4000:-4000]  # drop the Hilbert edges


def test_noise_injection_makes_the_amplitude_wander_mild_vs_strong():
    ratios = {}
    for scenario in ("static", "noise_mild", "noise_strong"):
        rec = sim.simulate(scenario, seconds=100.0, seed=7, arw_deg_rth=0.0)
        env = np.abs(hilbert(rec.dither))[4000:-4000]
        ratios[scenario] = env.std() / env.mean()
        assert env.mean() == pytest.approx(500.0, rel=0.05)  # the mean of a wandering amplitude
    assert ratios["static"] < 1e-6
    assert 0.035 < ratios["noise_mild"] < 0.065  # ~5 %
    assert 0.15 < ratios["noise_strong"] < 0.25  # ~20 %
    assert ratios["noise_strong"] > 3 * ratios["noise_mild"]


@pytest.mark.parametrize("scenario, hold_ms, threshold", [
    ("noise_strong", (50.0, 90.0), 0.05),
    ("noise_mild", (50.0, 90.0), 0.02),
    ("noise_strong", (100.0, 150.0), 0.05),
])
def test_drive_levels_are_held_for_the_asked_times(scenario, hold_ms, threshold):
    rec = sim.simulate(scenario, seconds=30.0, seed=3, arw_deg_rth=0.0, noise_hold_ms=list(hold_ms))
    d = recovered_drive(rec)
    # step detector: difference of the 10 ms means either side of each sample, local maxima
    w, g = 40, 4
    c = np.concatenate([[0.0], np.cumsum(d)])
    k = np.arange(w + g, len(d) - w - g)
    score = np.abs((c[k + g + w] - c[k + g]) - (c[k - g] - c[k - g - w])) / w
    jumps = k[(score > threshold) & (score == maximum_filter1d(score, 2 * w + 1))]
    gaps_ms = np.diff(jumps) / rec.fs * 1000
    assert gaps_ms.min() > hold_ms[0] - 3  # no level is held shorter than asked
    inside = (gaps_ms > hold_ms[0] - 3) & (gaps_ms < hold_ms[1] + 3)
    assert inside.mean() > 0.85  # the rest: two holds merged by a small, undetected jump
    assert np.median(gaps_ms[inside]) == pytest.approx(np.mean(hold_ms), rel=0.08)
    levels = d[(k[score < 0.2 * threshold])]  # away from the steps
    half = 0.8 if scenario == "noise_strong" else 0.2
    assert levels.min() > 1 - half - 0.05 and levels.max() < 1 + half + 0.05
    assert levels.min() < 1 - 0.9 * half and levels.max() > 1 + 0.9 * half  # the whole range used


# --------------------------------------------------------------------------------------------------
# sensor errors: ARW, bias, scale factor


@pytest.mark.parametrize("arw, fs, seed", [(0.003, 4000.0, 11), (0.02, 1000.0, 2)])
def test_arw_from_the_allan_deviation_of_a_static_truth(arw, fs, seed):
    rec = sim.simulate("static", seconds=400.0, fs=fs, seed=seed, arw_deg_rth=arw, dither_pulses=0.0)
    angle_deg = rec.truth * 0.466 / 3600
    for tau in (0.1, 1.0):
        sigma = oadev(angle_deg, rec.fs, tau)  # deg/s
        arw_seen = sigma * math.sqrt(tau) * 60  # deg/sqrt(h): white rate noise, sigma ~ tau^-1/2
        assert arw_seen == pytest.approx(arw, rel=0.10)


def test_bias_and_scale_factor_enter_the_truth():
    base = dict(seconds=1.0, seed=5, arw_deg_rth=0.0)
    t = np.arange(int(FS)) / FS
    rec = sim.simulate("static", bias_deg_h=36.0, **base)
    assert np.allclose(rec.truth - rec.truth[0], 36.0 / 3600 * t * PULSES_PER_DEG, atol=1e-9, rtol=0)
    rec = sim.simulate("high_rate", scale_factor_ppm=250.0, **base)
    want = 100.0 * t * PULSES_PER_DEG * (1 + 250e-6)
    assert np.allclose(rec.truth - rec.truth[0], want, atol=1e-6, rtol=0)


# --------------------------------------------------------------------------------------------------
# body motion: truth integrates the documented rate profiles


def sector_rate(t, v=90.0, sector=90.0, acc=400.0):
    ta = v / acc
    tc = (sector - v * ta) / v
    sweep = 2 * ta + tc
    tau = t % (2 * sweep)
    sign = 1.0 if tau < sweep else -1.0
    tau = tau if tau < sweep else tau - sweep
    if tau < ta:
        return sign * acc * tau
    if tau < ta + tc:
        return sign * v
    return sign * (v - acc * (tau - ta - tc))


def sector_kinks(seconds, v=90.0, sector=90.0, acc=400.0):
    ta = v / acc
    tc = (sector - v * ta) / v
    sweep = 2 * ta + tc
    base = np.array([0, ta, ta + tc, sweep, sweep + ta, sweep + ta + tc])
    return np.concatenate([base + i * 2 * sweep for i in range(int(seconds / (2 * sweep)) + 2)])


def triangle_rate(t, sector=10.0, acc=400.0):
    """Sector too short for the cruise rate: up to sqrt(acc sector) and down, out and back."""
    peak = math.sqrt(acc * sector)
    ramp = peak / acc
    tau = t % (4 * ramp)
    tri = tau if tau < ramp else 2 * ramp - tau if tau < 3 * ramp else tau - 4 * ramp
    return acc * tri


def turntable_rate(t, static=1.0, step=1.0, rates=(20.0, 50.0, -50.0, 100.0), acc=200.0):
    if t < static:
        return 0.0
    i = min(int((t - static) // step), len(rates) - 1)
    prev = 0.0 if i == 0 else rates[i - 1]
    since = t - (static + i * step)
    ramp = abs(rates[i] - prev) / acc
    if since < ramp:
        return prev + math.copysign(acc, rates[i] - prev) * since
    return rates[i]


def turntable_kinks():
    out = [1.0]
    prev = 0.0
    for i, r in enumerate((20.0, 50.0, -50.0, 100.0)):
        out += [1.0 + i + abs(r - prev) / 200.0, 2.0 + i]
        prev = r
    return out


@pytest.mark.parametrize("scenario, overrides, rate, kinks", [
    ("high_rate", {}, lambda t: 100.0, []),
    ("fast_tracking", {"phase_deg": 40.0},
     lambda t: 5.0 * 2 * math.pi * math.cos(2 * math.pi * t + math.radians(40.0)), []),
    ("slow_tracking", {}, lambda t: 1.0 * 2 * math.pi * 0.1 * math.cos(2 * math.pi * 0.1 * t), []),
    ("radar_scan", {}, sector_rate, sector_kinks(4.0)),
    ("radar_scan", {"sector_deg": 10.0}, triangle_rate,
     [i * math.sqrt(10.0 / 400.0) for i in range(80)]),
    ("turntable", {}, turntable_rate, turntable_kinks()),
])
def test_truth_integrates_each_rate_profile(scenario, overrides, rate, kinks):
    rec = sim.simulate(scenario, seconds=4.0, seed=9, arw_deg_rth=0.0, **overrides)
    idx = np.arange(0, len(rec), 37)
    want = integrate_rate(rate, idx / FS, kinks) * PULSES_PER_DEG
    assert np.max(np.abs((rec.truth - rec.truth[0])[idx] - want)) < 1e-6


def test_user_rate_and_angle_arrays():
    n = int(2 * FS)
    t = np.arange(n) / FS
    rates = 30 * np.sin(2 * np.pi * 0.7 * t) + 5 * np.sign(np.sin(2 * np.pi * 3 * t))
    rec = sim.simulate("static", seconds=2.0, seed=1, arw_deg_rth=0.0, rate_deg_s=rates)
    want = integrate.cumulative_trapezoid(rates, t, initial=0.0) * PULSES_PER_DEG
    assert np.max(np.abs(rec.truth - rec.truth[0] - want)) < 1e-6
    assert rec.params["motion"] == "user"
    json.dumps(rec.params)
    angles = np.cumsum(rates) / FS
    rec = sim.simulate("static", seconds=2.0, seed=1, arw_deg_rth=0.0, angle_deg=angles - angles[0])
    assert np.max(np.abs(rec.truth - rec.truth[0] - (angles - angles[0]) * PULSES_PER_DEG)) < 1e-6


def test_axis_scale_and_per_axis_motion():
    rec = sim.simulate("three_axes", seconds=1.0, seed=3, arw_deg_rth=0.0)
    t = np.arange(len(rec)) / FS
    profile = 1.0 * np.sin(2 * np.pi * 0.2 * t) * PULSES_PER_DEG
    for a, scale in enumerate((1.0, -0.5, 0.25)):
        assert np.max(np.abs(rec.truth[:, a] - rec.truth[0, a] - scale * profile)) < 1e-6


# --------------------------------------------------------------------------------------------------
# the counter: floor quantisation, wrap-around, unwrapping


def test_counts_are_the_floor_of_the_total_angle():
    rec = sim.simulate("radar_scan", seconds=2.0, seed=8, counter_bits=64, counter_start=2**40)
    assert rec.counts.dtype == np.int64 and rec.truth.dtype == np.float64
    frac = (rec.truth - 2**40) + rec.dither + 0.5 - (rec.counts - 2**40)
    assert frac.min() > -1e-6 and frac.max() < 1 + 1e-6
    assert abs(np.mean(rec.counts - rec.truth - rec.dither)) < 0.02  # no half-pulse offset
    assert rec.truth[0] - 2**40 == pytest.approx(rec.params["counter_phase_pulses"], abs=1e-3)


@pytest.mark.parametrize("bits, start, scenario", [
    (16, 32000, "counter_wrap"),
    (32, 2**31 - 3_000_000, "high_rate"),
    (16, -32000, "three_axes"),
])
def test_counts_wrap_exactly_at_the_counter_width(bits, start, scenario):
    kw = dict(seconds=4.0, seed=6, counter_start=start)
    if scenario == "three_axes":
        kw["rate_deg_s"] = -40.0
        kw["motion"] = "rate"
    wide = sim.simulate(scenario, counter_bits=64, **kw)
    rec = sim.simulate(scenario, counter_bits=bits, **kw)
    assert rec.counter_bits == bits and rec.counts.dtype == np.int64
    half = 2 ** (bits - 1)
    assert rec.counts.min() >= -half and rec.counts.max() < half
    expect = np.array([((int(c) + half) % 2**bits) - half for c in wide.counts.ravel()])
    assert np.array_equal(rec.counts.ravel(), expect)
    assert np.any(np.abs(np.diff(rec.counts, axis=0)) > half)  # it did wrap
    assert np.array_equal(sim.unwrap_counts(rec.counts, bits), wide.counts)
    assert np.array_equal(rec.unwrapped(), wide.counts)
    assert np.array_equal(rec.truth, wide.truth)


def test_unwrap_counts_matches_a_plain_loop():
    rng = np.random.default_rng(0)
    walk = np.cumsum(rng.integers(-30000, 30000, 500))
    wrapped = ((walk + 2**15) % 2**16) - 2**15
    out, total = [int(wrapped[0])], int(wrapped[0])
    for prev, cur in zip(wrapped[:-1], wrapped[1:]):
        step = (int(cur) - int(prev)) % 2**16
        total += step - 2**16 if step >= 2**15 else step
        out.append(total)
    assert sim.unwrap_counts(wrapped, 16).tolist() == out
    assert sim.wrap_counts(walk, 16).tolist() == wrapped.tolist()


@pytest.mark.parametrize("bits", [2, 16, 62, 63])
def test_unwrap_counts_past_both_ends_of_the_range_at_every_width(bits):
    # 63 bits once overflowed (2**63 does not fit in int64); the steps are 1, -half, -half+1, -2:
    # as large as a counter allows either way
    half = 2 ** (bits - 1)
    walk = np.array([half - 2, half - 1, half, half + 1, 1, -half + 2, -half + 1, -half - 1],
                    dtype=np.int64)
    np.testing.assert_array_equal(sim.unwrap_counts(sim.wrap_counts(walk, bits), bits), walk)


@settings(max_examples=60, deadline=None)
@given(bits=st.integers(2, 64), start=st.integers(-2**40, 2**40),
       steps=st.lists(st.integers(-2**50, 2**50), min_size=1, max_size=40))
def test_unwrap_undoes_wrap(bits, start, steps):
    half = 2 ** (bits - 1)
    steps = [((s + half) % 2**bits) - half for s in steps]  # each step within half the range
    walk = np.array(np.cumsum([start] + steps).tolist(), dtype=np.int64)
    wrapped = sim.wrap_counts(walk, bits)
    assert wrapped.min() >= -half and wrapped.max() < half
    assert all((int(w) - int(x)) % 2**bits == 0 for w, x in zip(wrapped, walk))
    back = sim.unwrap_counts(wrapped, bits)
    offset = back - walk
    assert np.all(offset == offset[0])
    assert int(offset[0]) % 2**bits == 0
    if -half <= start < half:
        assert np.array_equal(back, walk)


# --------------------------------------------------------------------------------------------------
# determinism and chunking


def assert_same(a, b, params=True):
    assert np.array_equal(a.counts, b.counts)
    assert np.array_equal(a.truth, b.truth)
    assert np.array_equal(a.dither, b.dither)
    if params:
        assert a.params == b.params


def test_same_seed_same_record_different_seed_different_record():
    a = sim.simulate("noise_strong", seconds=2.0, seed=42)
    b = sim.simulate("noise_strong", seconds=2.0, seed=42)
    assert_same(a, b)
    c = sim.simulate("noise_strong", seconds=2.0, seed=43)
    assert not np.array_equal(a.counts, c.counts)
    assert not np.array_equal(a.truth, c.truth)
    assert a.params["dither_phase_deg"] != c.params["dither_phase_deg"]
    # a record is reproducible from its own params
    p = {k: v for k, v in a.params.items() if k not in ("scenario", "seconds", "fs", "seed",
                                                        "n_samples", "units")}
    again = sim.simulate("static", seconds=2.0, seed=42, **p)
    assert_same(a, again, params=False)
    assert {**again.params, "scenario": "noise_strong"} == a.params


@pytest.mark.parametrize("scenario, overrides", [
    ("noise_strong", {}),
    ("lock_in", {}),
    ("three_axes", {"noise_injection": [0.2, 0.5, 0.8], "harmonic3": 0.01}),
    ("dither_drift", {"dither_thermal_hz": 1.0, "dither_thermal_period_s": 3.0}),
    ("radar_scan", {"counter_bits": 16}),
    ("static", {"rate_deg_s": np.linspace(-50, 50, 24000)}),
    ("static", {"dither_pulses": 0.0, "lockin_deg_s": 0.05, "lockin_model": "deadzone",
                "bias_deg_h": 200.0}),
])
def test_chunk_size_does_not_change_the_record(scenario, overrides):
    ref = sim.simulate(scenario, seconds=6.0, seed=5, **overrides)
    for chunk in (1000, 4096, 100_000):
        assert_same(ref, sim.simulate(scenario, seconds=6.0, seed=5, _chunk_samples=chunk,
                                      **overrides))


def test_working_memory_is_bounded():
    def extra_mb(seconds):
        tracemalloc.start()
        rec = sim.simulate("noise_mild", seconds=seconds, seed=0)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return (peak - rec.counts.nbytes - rec.truth.nbytes - rec.dither.nbytes) / 1e6
    short, long = extra_mb(20.0), extra_mb(300.0)
    assert long < 30.0
    assert long < short + 10.0


# --------------------------------------------------------------------------------------------------
# three axes


@pytest.mark.parametrize("coupling", [0.005, 0.02])
def test_three_axes_frequencies_and_coupling(coupling):
    rec = sim.simulate("three_axes", seconds=2.0, seed=12, coupling=coupling)
    freqs = rec.params["dither_hz"]
    assert freqs == [343.0, 379.0, 411.0]
    seen = rec.counts - rec.truth
    for a in range(3):
        f, amp = spectral_peak(seen[:, a], FS, 100, 1000)
        assert f == pytest.approx(freqs[a], abs=0.05)
        assert amp == pytest.approx(500.0, rel=0.01)
        for b in range(3):
            if b != a:
                assert amplitude_at(seen[:, a], FS, freqs[b]) == pytest.approx(coupling * 500,
                                                                               rel=0.05)


def test_coupling_matrix_and_per_axis_values():
    matrix = [[0, 0.01, 0], [0, 0, 0.03], [0.002, 0, 0]]
    rec = sim.simulate("three_axes", seconds=2.0, seed=2, coupling=matrix,
                       dither_pulses=[400.0, 500.0, 300.0], dither_hz=[350.0, 390.0, 430.0])
    seen = rec.counts - rec.truth
    amps = (400.0, 500.0, 300.0)
    freqs = (350.0, 390.0, 430.0)
    for a in range(3):
        for b in range(3):
            got = amplitude_at(seen[:, a], FS, freqs[b])
            want = amps[a] if a == b else matrix[a][b] * amps[b]
            assert got == pytest.approx(want, rel=0.02, abs=0.15)


# --------------------------------------------------------------------------------------------------
# a simulated record respects its documented invariants whatever the scenario


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenario=st.sampled_from([s for s in sim.list_scenarios() if s != "lock_in"]),
       seed=st.integers(0, 2**32), seconds=st.floats(0.01, 0.3),
       fs=st.sampled_from([2000.0, 4000.0, 10000.0]),
       bits=st.sampled_from([None, 16, 32, 64]))
def test_records_respect_their_invariants(scenario, seed, seconds, fs, bits):
    kw = {} if bits is None else {"counter_bits": bits}
    try:
        rec = sim.simulate(scenario, seconds=seconds, fs=fs, seed=seed, **kw)
    except InputError as exc:  # only a dither above fs/2, or faults too many for the record
        assert "Nyquist" in str(exc) or "do not fit" in str(exc)
        return
    n = int(round(seconds * fs))
    axes = rec.params["axes"]
    shape = (n,) if axes == 1 else (n, axes)
    assert rec.counts.shape == rec.truth.shape == rec.dither.shape == shape
    assert rec.counts.dtype == np.int64 and rec.fs == fs
    bits = rec.counter_bits
    half = 2.0 ** (bits - 1)
    assert rec.counts.min() >= -half and rec.counts.max() < half
    frac = np.mod(rec.truth + rec.dither + 0.5 - rec.counts + 1e-6, 2.0 ** bits)
    assert np.all(frac < 1 + 2e-6)
    json.dumps(rec.params)
    assert set(sim.list_scenarios()) >= {"static", "slow_tracking", "fast_tracking", "high_rate",
                                          "radar_scan", "turntable", "noise_mild", "noise_strong",
                                          "far_dither", "harmonics", "dither_drift", "three_axes"}


def test_lock_in_leaves_a_random_error_and_deadzone_locks_an_undithered_gyro():
    # Adler kicks: ~2 Omega_L / sqrt(A w^2) = 0.016 pulse at each of ~686 crossings/s, random phases
    rec = sim.simulate("lock_in", seconds=40.0, seed=1, arw_deg_rth=0.0)
    err = (rec.counts - rec.truth - rec.dither).reshape(-1, 4000).mean(axis=1)  # 1 s means
    assert 0.08 < np.std(np.diff(err)) < 0.6  # pulses per s: a random walk
    off = sim.simulate("noise_mild", seconds=40.0, seed=1, arw_deg_rth=0.0, noise_injection=0.43)
    err_off = (off.counts - off.truth - off.dither).reshape(-1, 4000).mean(axis=1)
    assert np.std(np.diff(err_off)) < 0.02  # quantisation only: ~0.29 / sqrt(4000) * sqrt(2)
    # an undithered gyro turning below the lock-in threshold shows nothing; above, the Adler beat
    locked = sim.simulate("static", seconds=1.0, dither_pulses=0.0, lockin_deg_s=0.05,
                          lockin_model="deadzone", motion="rate", rate_deg_s=0.04, arw_deg_rth=0.0)
    assert np.ptp(locked.counts) == 0
    beat = sim.simulate("static", seconds=1.0, dither_pulses=0.0, lockin_deg_s=0.05,
                        lockin_model="deadzone", motion="rate", rate_deg_s=0.1, arw_deg_rth=0.0)
    ratio = (beat.counts[-1] - beat.counts[0]) / (beat.truth[-1] - beat.truth[0])
    assert ratio == pytest.approx(math.sqrt(1 - 0.5**2), abs=0.01)


def test_the_record_carries_its_lock_in_error_and_the_angle_a_demodulator_can_follow():
    rec = sim.simulate("lock_in", seconds=3.0, seed=2, arw_deg_rth=0.0, motion="rate",
                       rate_deg_s=30.0)
    assert rec.lock_error is not None and rec.lock_error.shape == rec.truth.shape
    # the counter shows exactly the whole pulses of truth + dither + the lock-in error
    np.testing.assert_array_equal(rec.counts, np.floor(rec.truth + rec.dither + rec.lock_error + 0.5))
    # on a turn the kicks add up to a walk of tenths of a pulse over 3 s (the gyro's error)
    assert np.ptp(rec.lock_error) > 0.3
    sensed = rec.sensed()
    low = sensed - rec.truth  # the lock-in error below the dither: its walk, not its kicks
    assert np.sqrt(np.mean((low - rec.lock_error) ** 2)) < 0.25 * np.std(rec.lock_error)
    spectrum = np.abs(np.fft.rfft(low - low.mean()))
    f = np.fft.rfftfreq(len(low), 1 / rec.fs)
    assert spectrum[f > 343.0].max() < 1e-3 * spectrum.max()  # nothing left at the dither
    # without lock-in: no lock-in error, and the sensed angle is truth itself
    plain = sim.simulate("static", seconds=0.5, seed=2)
    assert plain.lock_error is None and plain.sensed() is plain.truth
    # kept samples only, per axis
    three = sim.simulate("three_axes", seconds=0.5, seed=2, lockin_deg_s=0.05, drops=2)
    assert three.lock_error.shape == three.truth.shape == three.counts.shape
    assert three.sensed().shape == three.truth.shape


# --------------------------------------------------------------------------------------------------
# errors


@pytest.mark.parametrize("kwargs, word", [
    ({"scenario": "radar"}, "radar"),
    ({"dither_freq": 343.0}, "dither_freq"),
    ({"fs": 0.0}, "fs"),
    ({"seconds": -1.0}, "seconds"),
    ({"seconds": 1e-4}, "samples"),
    ({"seed": -3}, "seed"),
    ({"dither_hz": 2500.0}, "Nyquist"),
    ({"dither_hz": 1990.0, "dither_drift_hz": 20.0}, "drift"),
    ({"dither_pulses": -1.0}, "dither_pulses"),
    ({"counter_bits": 65}, "counter_bits"),
    ({"counter_bits": 32.5}, "counter_bits"),
    ({"noise_injection": 1.5}, "noise_injection"),
    ({"noise_hold_ms": [90, 50]}, "noise_hold_ms"),
    ({"arw_deg_rth": float("nan")}, "arw_deg_rth"),
    ({"q_factor": "high"}, "q_factor"),
    ({"motion": "spin"}, "motion"),
    ({"motion": "user"}, "motion"),
    ({"axes": 4}, "axes"),
    ({"axes": 3, "dither_hz": [343.0, 379.0]}, "dither_hz"),
    ({"rate_deg_s": np.zeros(10)}, "rate_deg_s"),
    ({"rate_deg_s": np.zeros(8000), "motion": "sine"}, "motion"),
    ({"scenario": "turntable", "accel_deg_s2": 10.0}, "turntable"),
    ({"axes": 3, "coupling": [[0.1, 0, 0], [0, 0, 0], [0, 0, 0]]}, "coupling"),
    ({"lockin_model": "kalman"}, "lockin_model"),
    ({"lockin_deg_s": 0.05, "dither_pulses": 0.0}, "deadzone"),
])
def test_bad_names_and_values_raise_input_error(kwargs, word):
    with pytest.raises(InputError, match=word):
        sim.simulate(**kwargs)


def test_error_messages_list_the_valid_names():
    with pytest.raises(InputError) as exc:
        sim.simulate("nope")
    assert "static" in str(exc.value) and "radar_scan" in str(exc.value)
    with pytest.raises(InputError) as exc:
        sim.simulate("static", ditherhz=343)
    assert "dither_hz" in str(exc.value) and "arw_deg_rth" in str(exc.value)
    with pytest.raises(InputError, match="counter_bits"):
        sim.unwrap_counts(np.arange(4), 1)
    with pytest.raises(InputError, match="integers"):
        sim.unwrap_counts(np.arange(4.0), 16)


# --------------------------------------------------------------------------------------------------
# absurd sizes (the docstring examples run in tests/test_doctests.py)


@pytest.mark.parametrize("kw, words", [
    ({"seconds": 1e300}, "more than the simulator's"),   # was numpy's "Maximum allowed dimension"
    ({"fs": 1e20}, r"fs must be <= 1e\+06"),            # was a singular resonator matrix
])
def test_absurd_record_sizes_are_input_errors(kw, words):
    with pytest.raises(InputError, match=words):
        sim.simulate("static", **kw)


