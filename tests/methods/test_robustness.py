"""Issue 10's field faults against the demodulator: the read-error guard, slips, missing samples.

Every record is simulated (rlgdemod.sim, the faults measured in tests/sim/test_faults.py) with
the seed given; every method gets only the counts, fs, counter_bits (and t), as a user would.
Errors are zero_lag - truth, pulses, after the first second.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from rlgdemod import Demodulator, demodulate
from rlgdemod.errors import InputError
from rlgdemod.sim import simulate

CLEAN = [("static", {}), ("slow_tracking", {}), ("fast_tracking", {}), ("high_rate", {}),
         ("turntable", {}), ("radar_scan", {}), ("noise_mild", {}), ("noise_strong", {}),
         ("harmonics", {}), ("dither_drift", {}), ("far_dither", {}), ("three_axes", {}),
         ("static", {"dither_hz": 200.0}), ("static", {"dither_hz": 800.0}),
         ("fast_tracking", {"dither_hz": 250.0}), ("noise_strong", {"dither_hz": 700.0}),
         ("lock_in", {}), ("counter_wrap", {}), ("turntable", {"static_s": 4.5}),
         ("radar_scan", {"noise_injection": 0.2}), ("radar_scan", {"noise_injection": 0.8})]


def run(rec, **kw):
    return demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits, t=rec.sample_numbers,
                      **kw)


def after(rec, seconds=1.0):
    numbers = np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers
    return numbers >= seconds * rec.fs


# --------------------------------------------------------------------------------------------------
# read errors


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_read_errors_leave_the_default_within_its_targets_on_every_sample(seed):
    rec = simulate("read_errors", seconds=6.0, seed=seed)
    out = run(rec)
    e = (out.zero_lag - rec.truth)[after(rec)]
    assert np.sqrt(np.mean(e * e)) <= 0.12
    assert np.max(np.abs(e)) <= 1.0  # the bad samples included
    # every read error counted, exactly there, and nothing else
    np.testing.assert_array_equal(np.flatnonzero(out.rejected), rec.params["read_error_samples"])
    g = out.settings[0]["read_error_guard"]
    assert g["rejected"] == g["read_errors"] == 4 and g["jumps"] == g["released"] == 0


@pytest.mark.parametrize("seed", [1, 2])
def test_read_errors_small_enough_to_be_motion_are_counted_and_leave_no_trace(seed):
    # 10-50 pulses is within what a body can do in a sample (RLGD_GUARD_MOTION_PULSES: a shock's
    # onset), so at its own sample the guard cannot tell such a read error from motion: that
    # sample's output is the method's stepped with the count. The next sample (the counter came
    # back) makes it a read error, and the method goes on from the state that never saw it.
    rec = simulate("read_errors", seconds=6.0, seed=seed, read_error_pulses=[10.0, 50.0])
    out = run(rec)
    bad = rec.params["read_error_samples"]
    np.testing.assert_array_equal(np.flatnonzero(out.rejected), bad)
    g = out.settings[0]["read_error_guard"]
    assert g["rejected"] == g["read_errors"] == 4 and g["jumps"] == g["released"] == 0
    e = out.zero_lag - rec.truth
    keep = after(rec)
    keep[bad] = False
    assert np.sqrt(np.mean(e[keep] ** 2)) <= 0.12 and np.max(np.abs(e[keep])) <= 1.0
    assert np.all(np.abs(e[bad]) <= np.abs(rec.params["read_error_values"]) + 1.0)


def test_read_errors_just_beyond_motion_are_held_on_their_own_sample_too():
    rec = simulate("read_errors", seconds=6.0, seed=3, read_error_pulses=[60.0, 100.0])
    out = run(rec)
    e = (out.zero_lag - rec.truth)[after(rec)]
    assert np.max(np.abs(e)) <= 1.0  # the bad samples included
    assert out.settings[0]["read_error_guard"]["read_errors"] == 4


@pytest.mark.parametrize("method", ["kalman-paper", "fir", "lms", "notch", "integer-period"])
def test_the_guard_protects_every_method_and_the_fir_yardstick(method):
    rec = simulate("read_errors", seconds=4.0, seed=2)
    clean = simulate("read_errors", seconds=4.0, seed=2, read_errors=0)
    out, ref = run(rec, method=method), run(clean, method=method)
    k = after(rec)
    np.testing.assert_array_equal(np.flatnonzero(out.rejected), rec.params["read_error_samples"])
    # the output is the clean record's, within a pulse, on every sample (the FIR was poisoned for
    # its 81 taps before: thousands of pulses)
    assert np.max(np.abs(out.zero_lag - ref.zero_lag)[k]) < 1.0
    assert np.max(np.abs(out.fir - ref.fir)[k]) < 0.5


def test_without_the_guard_a_read_error_smears():  # what the guard is for (guard=False: as before)
    rec = simulate("read_errors", seconds=4.0, seed=1)
    e = (run(rec, guard=False).zero_lag - rec.truth)[after(rec)]
    assert np.max(np.abs(e)) > 50.0


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("name, kw", CLEAN)
def test_no_false_rejections_on_clean_records(name, kw, seed):
    rec = simulate(name, seconds=4.0, seed=seed, **kw)
    for method, x in (("kalman-iq", {}), ("kalman-paper", {}), ("kalman-iq", {"tune": False})):
        out = run(rec, method=method, **x)
        assert out.rejected.sum() == 0, (method, x)
        assert all(s["read_error_guard"]["rejected"] == 0 for s in out.settings)
        # nor a slip found by the step detector (a jump that holds no sample)
        assert all(s["read_error_guard"]["jumps"] == 0 for s in out.settings), (method, x)


def test_on_a_clean_record_the_guard_changes_nothing_bit_for_bit():
    rec = simulate("turntable", seconds=3.0, seed=4)
    for method in ("kalman-iq", "kalman-paper", "fir"):
        a, b = run(rec, method=method), run(rec, method=method, guard=False)
        np.testing.assert_array_equal(a.zero_lag, b.zero_lag)
        np.testing.assert_array_equal(a.fir, b.fir)
        assert b.settings[0]["read_error_guard"]["enabled"] is False


def test_read_errors_at_2_40_in_the_float_build():
    rec = simulate("read_errors", seconds=4.0, seed=3, counter_bits=64, counter_start=2 ** 40)
    out = run(rec, precision="float")
    e = (out.zero_lag - rec.truth)[after(rec)]
    assert np.max(np.abs(e)) <= 1.0 and out.rejected.sum() == 4


def test_streaming_keeps_the_guard_across_chunks():
    rec = simulate("read_errors", seconds=3.0, seed=5, read_error_samples=[6000, 8999, 9000 + 1500],
                   read_error_values=[3000, -700, 120])
    kw = dict(fs=rec.fs, dither_hz=343.0, tune=False)
    whole = demodulate(rec.counts, **kw)
    demod = Demodulator(**kw)
    parts = [demod.process(c) for c in np.split(rec.counts, [4000, 9000, 9001, 10500])]
    np.testing.assert_array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag)
    np.testing.assert_array_equal(np.concatenate([p.rejected for p in parts]), whole.rejected)
    assert demod.settings[0]["read_error_guard"]["read_errors"] == 3


# --------------------------------------------------------------------------------------------------
# slips


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_slips_are_followed_within_a_pulse_5_ms_after(seed):
    rec = simulate("slips", seconds=6.0, seed=seed, slip_pulses=[5, 100])
    out = run(rec)
    e = np.abs(out.zero_lag - rec.truth)
    ks = rec.params["slip_samples"]
    ends = list(ks[1:]) + [len(rec)]
    for k, end in zip(ks, ends):
        assert e[k + 20:end].max() <= 1.0, (k, rec.params["slip_values"])
    g = out.settings[0]["read_error_guard"]
    assert g["jumps"] == 4 and g["read_errors"] == 0


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("name", ["static", "slow_tracking"])
@pytest.mark.parametrize("pulses", [3, -4, 5])
def test_slips_of_a_few_pulses_are_followed_too(name, pulses, seed):
    # a slip is held (its innovation jumps beyond the threshold: 7 sigma, at least 2.4 pulses;
    # its output is the method's with the count, as motion's onset) and followed as a jump: 3 to
    # 5 pulses were below the former 10 sigma / 3 pulses and went into the estimator as a step
    # (1.0-1.5 pulses 5 ms after 3 pulses)
    rec = simulate(name, seconds=4.0, seed=seed, slip_samples=[10000], slip_values=[pulses])
    out = run(rec)
    assert np.abs(out.zero_lag - rec.truth)[10020:].max() <= 1.0
    g = out.settings[0]["read_error_guard"]
    assert g["read_errors"] == 0 and g["jumps"] <= 1


@pytest.mark.parametrize("seed", [1, 2])
def test_slips_of_3_to_5_pulses_under_strong_noise_injection_within_a_pulse(seed):
    # below the threshold (5.96 pulses) inside innovations that peak at 2.0-2.6 pulses: not held
    # but found by the step detector over 16 samples (rlgd_guard.h, STEP) and followed as a jump
    # from its onset; tuning, which leaves the slip's window unscored, picks the clean record's model
    clean = run(simulate("noise_strong", seconds=4.0, seed=seed))
    for pulses in (3, -3, 4, -4, 5, -5):
        rec = simulate("noise_strong", seconds=4.0, seed=seed, slip_samples=[10000],
                       slip_values=[pulses])
        out = run(rec)
        assert np.abs(out.zero_lag - rec.truth)[10020:].max() <= 1.0, pulses
        g = out.settings[0]["read_error_guard"]
        assert g["jumps"] == 1 and g["read_errors"] == 0 and g["released"] == 0, pulses
        assert out.settings[0]["tuning"]["chosen"] == clean.settings[0]["tuning"]["chosen"]


# Every cell of the sweep over new seeds (bench/slip_table.py --seeds 7 .. 18 --slips 3 -3 4 -4 5 -5
# 6 -6: noise_strong, 4 s, a slip at 2.5 s) that the detector before the drive-change nuisance
# (main 585699d) missed by more than 1 pulse where the record without the slip stays within 1
# pulse (its own max from the same sample: 0.57-0.99): seed 9's +-3, +4 (4.78, 1.57, 6.22: a
# drive change inside the window failed the residue), and the 6-pulse slips near the hold threshold
# (1.12-1.30: the loose candidate let them through, and tuning took a stiffer dither model), and
# seed 11's (1.02-1.28: a burst of innovations near the Nyquist frequency in the window failed the
# residue, and tuning took a stiffer model again).
MISSED_BEFORE = [(9, 3), (9, -3), (9, 4), (7, -6), (12, 6), (13, 6), (16, 6), (16, -6), (17, 6),
                 (18, 6), (11, 3), (11, -3), (11, 4), (11, -4), (11, 5), (11, -5), (11, -6)]


@pytest.mark.slow
@pytest.mark.parametrize("seed, pulses", MISSED_BEFORE)
def test_small_slips_with_a_drive_change_or_near_the_threshold_leave_no_trace(seed, pulses):
    # found as slips (the step fitted jointly with a drive change, rlgd_guard.h STEP; the residue
    # from neighbours' means; a slip just above the threshold opens a candidate, or is held and
    # followed as a jump), and the output from 5 ms after is the clean record's + the slip: tuning
    # picks the clean record's model
    clean = simulate("noise_strong", seconds=4.0, seed=seed)
    rec = simulate("noise_strong", seconds=4.0, seed=seed, slip_samples=[10000],
                   slip_values=[pulses])
    a, b = run(clean), run(rec)
    assert np.abs(b.zero_lag - rec.truth)[10020:].max() <= 1.0
    np.testing.assert_allclose((b.zero_lag - rec.truth)[10020:], (a.zero_lag - clean.truth)[10020:],
                               atol=1e-6)
    g = b.settings[0]["read_error_guard"]
    assert g["jumps"] == 1 and g["read_errors"] == 0 and g["released"] == 0


def test_a_slip_under_strong_noise_injection_leaves_no_trace():
    # seed 3, -4 pulses: tuning once chose a stiff dither model for the slip, and an agility
    # episode 0.4 s later ran on it (24.9 pulses); now the output from 5 ms after the slip is the
    # clean record's + the slip (whose own max there, 1.07 pulses, is above 1: no slip's doing)
    clean = simulate("noise_strong", seconds=4.0, seed=3)
    rec = simulate("noise_strong", seconds=4.0, seed=3, slip_samples=[10000], slip_values=[-4])
    a, b = run(clean), run(rec)
    np.testing.assert_allclose((b.zero_lag - rec.truth)[10020:], (a.zero_lag - clean.truth)[10020:],
                               atol=1e-6)
    assert b.settings[0]["agile_episodes"] == 0


# --------------------------------------------------------------------------------------------------
# missing samples


@pytest.mark.parametrize("seed", [1, 2, 3, 5, 8, 18])
def test_gaps_of_up_to_20_samples_are_bridged(seed):
    # seed 5: the gaps in the tuning window moved q_b 3e-4 and 1e-3 by 1 % of their scores, and the
    # first, chosen, gave 1.02 pulses at 4.75 s, past the window (tuning's TIE_FRACTION: 0.73);
    # seeds 8 and 18: 1.12 and 1.09 with 3e-4, 2-3 % of the score from 1e-3 (0.90 and 0.71:
    # TIE_FRACTION_MANOEUVRE)
    rec = simulate("dropped_samples", seconds=6.0, seed=seed, drop_length_samples=[15, 20])
    out = run(rec)
    assert out.zero_lag.shape == rec.counts.shape  # one output per input sample
    numbers = rec.sample_numbers
    keep = after(rec)
    for k, length in zip(rec.params["drop_samples"], rec.params["drop_lengths"]):
        keep &= ~((numbers >= k) & (numbers < k + length + 40))  # from 10 ms after the gap
    e = (out.zero_lag - rec.truth)[keep]
    assert np.max(np.abs(e)) <= 1.0
    assert out.settings[0]["read_error_guard"]["bridged"] == sum(rec.params["drop_lengths"])
    assert out.rejected.sum() == 0
    np.testing.assert_array_equal(out.sample_numbers, numbers)
    # the same in seconds
    sec = demodulate(rec.counts, fs=rec.fs, t=numbers / rec.fs)
    np.testing.assert_array_equal(sec.zero_lag, out.zero_lag)


def test_gaps_in_a_vibrating_record_keep_its_mode():
    # 30 pulses at 150 Hz on fast tracking with four gaps of 20 samples (bench/field_sweep.py
    # --variants), seed 64: the line search took the gapped counts as contiguous, found 149.83 Hz,
    # and the likelihood rejected a mode there: the vibration body, 0.289 / 1.04 pulses. Placed at
    # their sample numbers, the line is at 150.00 and the mode is taken: 0.112 / 0.46
    rec = simulate("static", seconds=6.0, seed=64, vibration_pulses=30.0, vibration_hz=[150.0],
                   drops=4, drop_length_samples=[20, 20], motion="sine", amplitude_deg=5.0,
                   freq_hz=1.0)
    out = run(rec)
    assert out.settings[0]["iq_vibration_hz"] == pytest.approx([150.0], abs=0.01)
    keep = after(rec)
    numbers = rec.sample_numbers
    for k, length in zip(rec.params["drop_samples"], rec.params["drop_lengths"]):
        keep &= ~((numbers >= k) & (numbers < k + length + 40))  # from 10 ms after the gap
    e = (out.zero_lag - rec.truth)[keep]
    assert np.sqrt(np.mean(e * e)) <= 0.13 and np.max(np.abs(e)) <= 1.0


def test_a_quiet_body_keeps_the_narrow_tie():
    # fast sine tracking, seed 27: q_b 3e-6 and 1e-5 score 2.1 % apart; the wide tie of manoeuvre
    # bodies would take 1e-5, 0.121 pulse RMS instead of 0.109
    rec = simulate("static", seconds=6.0, seed=27, motion="sine", amplitude_deg=5.0, freq_hz=1.0)
    out = run(rec)
    assert out.settings[0]["iq_q_body"] == 3e-6
    e = (out.zero_lag - rec.truth)[int(rec.fs):]
    assert np.sqrt(np.mean(e * e)) < 0.115


def test_without_t_a_gap_is_a_jump_and_with_it_the_dither_phase_is_kept():
    rec = simulate("static", seconds=3.0, seed=2, drop_samples=[6000], drop_lengths=[17])
    k = np.searchsorted(rec.sample_numbers, 6017)
    bridged = demodulate(rec.counts, fs=rec.fs, t=rec.sample_numbers)
    blind = demodulate(rec.counts, fs=rec.fs)
    assert np.max(np.abs(bridged.zero_lag - rec.truth)[k + 40:]) < 1.0
    assert np.max(np.abs(blind.zero_lag - rec.truth)[k:k + 400]) > 10.0


def test_times_stream_across_chunk_boundaries():
    rec = simulate("dropped_samples", seconds=4.0, seed=4)
    kw = dict(fs=rec.fs, dither_hz=343.0, tune=False)
    whole = demodulate(rec.counts, t=rec.sample_numbers, **kw)
    # split right at a gap (its first kept sample after it starts a chunk) and elsewhere
    gap_at = int(np.searchsorted(rec.sample_numbers, rec.params["drop_samples"][1]))
    cuts = [1000, gap_at, gap_at + 1, 9000]
    demod = Demodulator(**kw)
    parts = [demod.process(c, t=t) for c, t in zip(np.split(rec.counts, cuts),
                                                   np.split(rec.sample_numbers, cuts))]
    np.testing.assert_array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag)
    with pytest.raises(InputError, match="every chunk"):
        demod.process(rec.counts[:10])


@pytest.mark.parametrize("t, words", [
    (np.array([0, 1, 2, 2, 3, 4]), "sample 3: time does not increase"),
    (np.array([0, 1, 2, 1, 4, 5]), "sample 3: time does not increase"),
    (np.array([0, 1, 2, 100, 101, 102]), "sample 3: 97 samples are missing"),
    (np.array([0.0, 0.00025, 0.0005, 0.00080, 0.001, 0.00125]), "sample 3: time 0.0008 s"),
    (np.array([0.0, 0.00025, np.nan, 0.00075, 0.001, 0.00125]), "sample 2: time t is not finite"),
    (np.arange(5), "one time per sample"),
    (np.array(["a"] * 6), "seconds"),
])
def test_irregular_sampling_is_an_error_naming_the_first_bad_sample(t, words):
    counts = np.arange(6) * 3
    with pytest.raises(InputError, match=words):
        demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False, t=t)


@pytest.mark.parametrize("t0", [0.0001, 12.3456789, 1734500000.123456])
def test_times_from_a_clock_that_started_between_samples(t0):
    # a logger's clock starts anywhere (since boot, a Unix time): the grid is the first time's
    rec = simulate("static", seconds=2.0, seed=3, drop_samples=[3000], drop_lengths=[12])
    kw = dict(fs=rec.fs, dither_hz=343.0, tune=False)
    by_number = demodulate(rec.counts, t=rec.sample_numbers, **kw)
    t = t0 + rec.sample_numbers / rec.fs
    out = demodulate(rec.counts, t=t, **kw)
    np.testing.assert_array_equal(out.zero_lag, by_number.zero_lag)
    np.testing.assert_array_equal(np.diff(out.sample_numbers), np.diff(rec.sample_numbers))
    assert abs(out.time_offset_s) <= 0.5 / rec.fs
    back = out.sample_numbers / rec.fs + out.time_offset_s
    assert np.max(np.abs(back - t)) <= 4 * np.spacing(t0 + 2.0)  # the input's own times
    # across chunks the first chunk's first time holds the grid
    demod = Demodulator(**kw)
    parts = [demod.process(c, t=tt) for c, tt in zip(np.split(rec.counts, [5000]),
                                                      np.split(t, [5000]))]
    np.testing.assert_array_equal(np.concatenate([p.zero_lag for p in parts]), out.zero_lag)
    np.testing.assert_array_equal(parts[1].sample_numbers, out.sample_numbers[5000:])
    # off that grid is still irregular sampling, named at its sample
    bad = t.copy()
    bad[4000] += 0.3 / rec.fs
    with pytest.raises(InputError, match=r"sample 4000: .* \+0\.300 samples off the sample grid"):
        demodulate(rec.counts, t=bad, **kw)


def test_cli_gives_the_output_at_the_time_column_s_own_times(tmp_path):
    rec = simulate("static", seconds=2.0, seed=3, drop_samples=[3000], drop_lengths=[12])
    t = 12.3456789 + rec.sample_numbers / rec.fs
    src = tmp_path / "logged.csv"
    np.savetxt(src, np.c_[t, rec.counts], fmt=["%.7f", "%d"], delimiter=",",
               header="time_s,counts", comments="")
    out = tmp_path / "out.csv"
    r = _cli("demod", str(src), "-o", str(out), "--time-column", "time_s")
    assert r.returncode == 0, r.stderr
    assert out.read_text().startswith("time_s,zero_lag_pulses\n")
    got = np.loadtxt(out, delimiter=",", skiprows=1)
    assert got.shape == (len(rec.counts), 2)
    np.testing.assert_allclose(got[:, 0], t, rtol=0, atol=1e-7)
    want = demodulate(rec.counts, fs=rec.fs, t=rec.sample_numbers).zero_lag
    np.testing.assert_allclose(got[:, 1], want, rtol=0, atol=5e-4)


def test_a_bridged_output_loads_back_with_its_sample_numbers_and_clock_offset(tmp_path):
    # load_result gives the run's sample_numbers and time_offset_s back from the output's time_s
    # (before: None and 0, a bridged record read back as evenly spaced)
    from rlgdemod.io import load_result
    rec = simulate("static", seconds=2.0, seed=3, drop_samples=[3000], drop_lengths=[12])
    t0 = 12.3456789
    src = tmp_path / "logged.csv"
    np.savetxt(src, np.c_[t0 + rec.sample_numbers / rec.fs, rec.counts], fmt=["%.7f", "%d"],
               delimiter=",", header="time_s,counts", comments="")
    for suffix in (".npz", ".csv"):
        out = tmp_path / f"out{suffix}"
        r = _cli("demod", str(src), "-o", str(out), "--time-column", "time_s", "-q",
                 *(["--csv-columns", "all"] if suffix == ".csv" else []))
        assert r.returncode == 0, r.stderr
        back = load_result(out)
        n0 = round(t0 * rec.fs)
        np.testing.assert_array_equal(back.sample_numbers, n0 + rec.sample_numbers)
        assert abs(back.time_offset_s - (t0 - n0 / rec.fs)) < 1e-3 / rec.fs
    # a record without a time column: samples 0, 1, 2 ..., no numbers, as demodulate() gives
    plain = tmp_path / "plain.npz"
    np.savez(tmp_path / "rec.npz", counts=rec.counts, fs=rec.fs)
    assert _cli("demod", str(tmp_path / "rec.npz"), "-o", str(plain), "-q").returncode == 0
    assert load_result(plain).sample_numbers is None and load_result(plain).time_offset_s == 0.0


def test_cli_evaluate_and_batch_compare_a_bridged_output_with_its_own_fir_angles(tmp_path):
    # the output's times say where the gaps were: the FIR comparison leaves out the pairs a gap
    # lies between (before: the motion over each gap, hundreds of pulses on a turntable)
    rec_path = tmp_path / "rec.npz"
    r = _cli("simulate", "dropped_samples", "--seconds", "3", "--seed", "3", "-o", str(rec_path))
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out.npz"
    r = _cli("demod", str(rec_path), "-o", str(out), "--time-column", "sample_numbers", "-q")
    assert r.returncode == 0, r.stderr
    r = _cli("evaluate", str(out), "--json")
    assert r.returncode == 0, r.stderr
    ax = json.loads(r.stdout)["axes"][0]
    assert ax["vs_fir"]["zero_lag_err_std_pulses"] < 0.3
    assert any("gaps in the samples" in n for n in ax["notes"])
    folder = tmp_path / "fleet"
    folder.mkdir()
    rec_path.rename(folder / "rec.npz")
    r = _cli("batch", str(folder), "-o", str(tmp_path / "outs"), "--time-column",
             "sample_numbers", "-q")
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "outs" / "rec.metrics.json").read_text())
    assert m["zero_lag_err_std_pulses"] < 0.3


def test_a_gap_across_chunks_is_checked_too():
    demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    demod.process(np.arange(100) * 2, t=np.arange(100))
    with pytest.raises(InputError, match="sample 100: 60 samples are missing"):
        demod.process(np.arange(10), t=np.arange(160, 170))


def test_a_pickoff_cannot_be_bridged():
    rec = simulate("static", seconds=1.0, seed=1, drop_samples=[2000], drop_lengths=[5])
    with pytest.raises(InputError, match="pickoff"):
        demodulate(rec.counts, fs=rec.fs, method="lms", pickoff=rec.dither, t=rec.sample_numbers,
                   dither_hz=343.0)


# --------------------------------------------------------------------------------------------------
# the command line


def _cli(*argv):
    return subprocess.run([sys.executable, "-m", "rlgdemod.cli", *argv], capture_output=True,
                          text=True)


def test_cli_demod_bridges_a_time_column_and_says_what_the_guard_did(tmp_path):
    rec_path = tmp_path / "rec.csv"
    r = _cli("simulate", "field", "--seconds", "3", "--seed", "1", "-o", str(rec_path))
    assert r.returncode == 0, r.stderr
    assert rec_path.read_text().splitlines()[1] == "sample,counts"
    out = tmp_path / "out.npz"
    r = _cli("demod", str(rec_path), "-o", str(out), "--time-column", "sample")
    assert r.returncode == 0, r.stderr
    assert "read-error guard:" in r.stdout and "missing samples bridged" in r.stdout
    rec = simulate("field", seconds=3.0, seed=1)
    z = np.load(out)
    assert z["zero_lag"].shape == rec.counts.shape and z["rejected"].sum() >= 1
    e = np.abs(z["zero_lag"] - rec.truth)[after(rec)]
    assert np.median(e) < 0.5
    # a bad time column is one line and exit status 2
    r = _cli("demod", str(rec_path), "-o", str(tmp_path / "o2.npz"), "--time-column", "nope")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    r = _cli("demod", str(rec_path), "-o", str(tmp_path / "o3.npz"), "--time-column", "sample",
             "--time-unit", "s")
    # (sample numbers read as seconds: a step of 1 s, which the file's fs contradicts)
    assert r.returncode == 2 and "--time-unit" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
