"""Tests of the simulator's field faults (issue 10): read errors, slips, shocks, vibration, drops.

Each fault is measured on its own: against the same record (same seed) simulated without it, or
from the counts and truth with the measuring tools written here (differences, a single-bin DFT).
"""

import math

import numpy as np
import pytest

from rlgdemod.sim import simulator as sim
from rlgdemod.errors import InputError

FS = 4000.0
PULSES_PER_DEG = 3600.0 / 0.466


def amplitude_at(x, fs, freq):
    """Amplitude of the component of x at exactly `freq` Hz (Hann-windowed single-bin DFT)."""
    x = np.asarray(x, float) - np.mean(x)
    w = np.hanning(len(x))
    t = np.arange(len(x)) / fs
    return 2 * abs(np.sum(w * x * np.exp(-2j * np.pi * freq * t))) / w.sum()


def counter_error(rec):
    """What the counter shows beyond the whole pulses of truth + dither (0 for a sound counter)."""
    return rec.unwrapped() - np.floor(rec.truth + rec.dither + 0.5).astype(np.int64)


# --------------------------------------------------------------------------------------------------
# read errors


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_read_errors_are_single_samples_of_the_drawn_sizes(seed):
    rec = sim.simulate("read_errors", seconds=6.0, seed=seed)
    ks, vals = rec.params["read_error_samples"], rec.params["read_error_values"]
    assert len(ks) == len(vals) == 4
    err = counter_error(rec)
    expected = np.zeros(len(rec), dtype=np.int64)
    expected[ks] = vals
    np.testing.assert_array_equal(err, expected)  # exactly there, exactly that big, nowhere else
    mags = np.abs(vals)
    assert np.all((mags >= 100) & (mags <= 10000))
    t = np.asarray(ks) / FS
    assert np.all((t >= 1.0) & (t <= 5.9))
    assert np.min(np.diff(np.sort(ks))) > 0.05 * FS  # each on its own
    # the truth is not touched: the same record without read errors has the same truth
    clean = sim.simulate("read_errors", seconds=6.0, seed=seed, read_errors=0)
    np.testing.assert_array_equal(rec.truth, clean.truth)
    np.testing.assert_array_equal(np.flatnonzero(rec.counts != clean.counts), np.sort(ks))


def test_read_error_sizes_span_the_range_and_both_signs():
    vals = []
    for seed in range(8):
        vals += sim.simulate("static", seconds=3.0, seed=seed, read_errors=8,
                             faults_after_s=0.5).params["read_error_values"]
    mags = np.abs(vals)
    assert min(vals) < 0 < max(vals)
    assert mags.min() < 300 and mags.max() > 3000  # log-uniform over 100..10000


def test_explicit_read_errors_and_their_wrap():
    rec = sim.simulate("counter_wrap", seconds=1.0, seed=0, read_error_samples=[1000, 2500],
                       read_error_values=[7000, -123])
    assert rec.params["read_error_samples"] == [1000, 2500]
    err = counter_error(rec)
    assert err[1000] == 7000 and err[2500] == -123
    assert np.count_nonzero(err) == 2
    assert rec.counts.max() < 2**15 and rec.counts.min() >= -2**15  # still a 16-bit counter


# --------------------------------------------------------------------------------------------------
# slips


def test_slips_stay_and_the_truth_follows_the_counter():
    rec = sim.simulate("slips", seconds=6.0, seed=2)
    clean = sim.simulate("slips", seconds=6.0, seed=2, slips=0)
    ks, vals = rec.params["slip_samples"], rec.params["slip_values"]
    assert len(ks) == 4 and all(20 <= abs(v) <= 100 for v in vals)
    step = np.zeros(len(rec), dtype=np.int64)
    step[ks] = vals
    offset = np.cumsum(step)
    np.testing.assert_array_equal(rec.slip_offset, offset)
    np.testing.assert_array_equal(rec.unwrapped() - clean.unwrapped(), offset)
    np.testing.assert_allclose(rec.truth - rec.slip_offset, clean.truth, rtol=0, atol=1e-9)  # body
    np.testing.assert_array_equal(counter_error(rec), 0)  # the counter shows truth + dither


# --------------------------------------------------------------------------------------------------
# shocks


@pytest.mark.parametrize("shape, edge_10_90", [("half_sine", math.acos(-0.8) / math.pi
                                                 - math.acos(0.8) / math.pi),
                                                ("ramp", 0.8)])
def test_shock_peak_rate_rise_time_and_return(shape, edge_10_90):
    kw = dict(seconds=3.0, seed=4, arw_deg_rth=0.0, shock_at_s=[1.5], shock_rate_deg_s=-180.0,
              shock_rise_ms=5.0, shock_hold_ms=8.0, shock_shape=shape)
    rec = sim.simulate("shock", **kw)
    clean = sim.simulate("shock", **{**kw, "shocks": 0, "shock_at_s": []})
    body = rec.truth - clean.truth  # the shock alone, pulses
    rate = np.diff(body) * FS / PULSES_PER_DEG  # deg/s, mean over each sample interval
    tm = (np.arange(len(rate)) + 0.5) / FS
    assert rate.min() == pytest.approx(-180.0, abs=0.5)
    frac = rate / -180.0
    up = tm[np.argmax(frac > 0.1)], tm[np.argmax(frac > 0.9)]
    assert up[1] - up[0] == pytest.approx(edge_10_90 * 5e-3, abs=1.5 / FS)
    assert tm[np.argmax(frac > 1e-9)] == pytest.approx(1.5, abs=1 / FS)
    # back to rest after rise + hold + fall, having turned by rate x (rise + hold)
    end = 1.5 + 18e-3
    assert np.all(np.abs(rate[tm > end + 1 / FS]) < 1e-6)
    assert np.all(np.abs(rate[tm < 1.5 - 1 / FS]) < 1e-6)
    assert body[-1] == pytest.approx(-180.0 * 13e-3 * PULSES_PER_DEG, rel=1e-9)


def test_drawn_shocks_are_apart_and_inside_the_record():
    rec = sim.simulate("shock", seconds=10.0, seed=1)
    at = rec.params["shock_at_s"]
    assert len(at) == 2 and 1.0 <= at[0] < at[1] - 0.1 and at[1] < 9.9


# --------------------------------------------------------------------------------------------------
# vibration


def test_vibration_tones_have_the_asked_amplitude_and_frequencies():
    kw = dict(seconds=4.0, seed=3, arw_deg_rth=0.0)
    rec = sim.simulate("vibration", **kw)
    clean = sim.simulate("vibration", **kw, vibration_pulses=0.0)
    vib = rec.truth - clean.truth
    for f in (60.0, 140.0):
        assert amplitude_at(vib, FS, f) == pytest.approx(15.0, rel=2e-3)
    assert amplitude_at(vib, FS, 100.0) < 0.05
    assert np.max(np.abs(vib - vib.mean())) <= 30.0 + 1e-9


def test_band_vibration_stays_in_its_band_with_the_asked_rms():
    kw = dict(seconds=8.0, seed=5, arw_deg_rth=0.0)
    rec = sim.simulate("vibration_band", **kw)
    clean = sim.simulate("vibration_band", **kw, vibration_pulses=0.0)
    vib = rec.truth - clean.truth
    vib = vib - vib.mean()
    assert np.sqrt(np.mean(vib ** 2)) == pytest.approx(30.0 / math.sqrt(2), rel=0.05)
    spec = np.abs(np.fft.rfft(vib * np.hanning(len(vib)))) ** 2
    f = np.fft.rfftfreq(len(vib), 1 / FS)
    inside = spec[(f >= 45) & (f <= 155)].sum()
    assert inside > 0.999 * spec.sum()


# --------------------------------------------------------------------------------------------------
# dropped samples


def test_dropped_samples_leave_gaps_in_the_sample_numbers_and_keep_the_counter():
    rec = sim.simulate("dropped_samples", seconds=6.0, seed=7)
    full = sim.simulate("dropped_samples", seconds=6.0, seed=7, drops=0)
    ks, lengths = rec.params["drop_samples"], rec.params["drop_lengths"]
    assert len(ks) == 4 and all(1 <= n <= 20 for n in lengths)
    assert len(rec) == len(full) - sum(lengths)
    numbers = rec.sample_numbers
    gaps = np.flatnonzero(np.diff(numbers) > 1)
    np.testing.assert_array_equal(numbers[gaps] + 1, ks)          # each gap starts where said
    np.testing.assert_array_equal(np.diff(numbers)[gaps] - 1, lengths)  # and is as long
    np.testing.assert_allclose(rec.t, numbers / FS)
    # the kept samples are the full record's: truth at each kept sample, the counter kept counting
    np.testing.assert_array_equal(rec.truth, full.truth[numbers])
    np.testing.assert_array_equal(rec.counts, full.counts[numbers])
    assert full.sample_numbers is None


# --------------------------------------------------------------------------------------------------
# everything at once, several axes, chunking, errors


def test_faults_do_not_depend_on_the_chunking():
    a = sim.simulate("field", seconds=3.0, seed=9)
    b = sim.simulate("field", seconds=3.0, seed=9, _chunk_samples=1111)
    for name in ("counts", "truth", "dither", "slip_offset", "sample_numbers"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_three_axes_draw_their_own_counter_faults():
    rec = sim.simulate("three_axes", seconds=4.0, seed=1, read_errors=2, slips=1)
    ks = rec.params["read_error_samples"]
    assert len(ks) == 3 and all(len(k) == 2 for k in ks) and ks[0] != ks[1]
    err = counter_error(rec)
    for a in range(3):
        assert sorted(np.flatnonzero(err[:, a]).tolist()) == sorted(ks[a])


def test_new_scenarios_are_listed():
    names = sim.list_scenarios()
    for name in ("read_errors", "slips", "shock", "vibration", "vibration_band",
                 "dropped_samples", "field"):
        assert name in names


@pytest.mark.parametrize("kwargs, word", [
    ({"read_errors": -1}, "read_errors"),
    ({"read_error_pulses": [10, 5]}, "read_error_pulses"),
    ({"read_error_samples": [5]}, "go together"),
    ({"read_error_samples": [99999], "read_error_values": [5]}, "outside"),
    ({"read_error_samples": [5], "read_error_values": [0]}, "is 0"),
    ({"slip_pulses": [1.5, 3]}, "whole"),
    ({"drop_samples": [0], "drop_lengths": [3]}, "first and last"),
    ({"shock_shape": "square"}, "shock_shape"),
    ({"shock_rise_ms": 0}, "shock_rise_ms"),
    ({"vibration_hz": [3000.0], "vibration_pulses": 1.0}, "vibration_hz"),
    ({"read_errors": 500}, "do not fit"),
])
def test_bad_fault_parameters_are_input_errors(kwargs, word):
    with pytest.raises(InputError, match=word):
        sim.simulate("static", seconds=2.0, **kwargs)
