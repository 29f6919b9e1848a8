"""The resonator-IQ Kalman estimator ("kalman-iq"): C core against the NumPy reference, both builds,
streaming, configuration from the data (dither frequency, tuning) and its reports."""

import numpy as np
import pytest

import rlgdemod
from rlgdemod.core import binding as _core
from rlgdemod.design.autoconfig import detect_dither, filter_settings, integer_period_samples
from rlgdemod.design.filters import design_filters
from rlgdemod.errors import InputError
from rlgdemod.methods import kalman_iq
from rlgdemod.methods.kalman_iq import design_iqkf, iqkf_reference
from rlgdemod.sim.simulator import simulate
from conftest import dithered_record

FIXED = {"method": "kalman-iq", "dither_hz": 343.0, "tune": False}


def _run_core(counts, design, fir_taps, precision="double"):
    p = _core.IQPipeline(fir_taps, design, precision=precision)
    n = counts.shape[0]
    zl, fir, st, ph, om = np.empty(n), np.empty(n), np.empty(n), np.empty((n, 2)), np.empty(n)
    p.process(np.ascontiguousarray(counts, dtype=np.int64), zl, fir, st, ph, om)
    return zl, fir, st, ph, om


@pytest.mark.parametrize("tones", [dict(iq_max_harmonic=5), dict(iq_max_harmonic=3, iq_body_order=3)])
def test_core_matches_numpy_reference(tones):
    # harmonics, a coupled tone and a dither 0.7 Hz off the design: the tracker moves the rotations
    rec = simulate("harmonics", seconds=0.6, seed=3, dither_hz=343.7, counter_start=123456)
    counts = rec.unwrapped()
    des = design_iqkf(4000.0, 343.0, coupled_hz=[411.0], iq_track_block=8, **tones)
    taps = design_filters(4000.0).fir_taps
    zl, _, st, ph, om = _run_core(counts, des, taps)
    ref = iqkf_reference(counts, des)
    np.testing.assert_allclose(zl, ref["zero_lag"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(st, ref["stripped"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(ph, ref["phasor"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(om * 4000.0 / (2 * np.pi), ref["omega_hz"], rtol=0, atol=1e-9)
    assert abs(ref["omega_hz"][-1] - 343.0) > 0.1  # the tracker did move


def test_float_build_tracks_double_at_2_pow_40():
    counts, _ = dithered_record(seconds=2.0, rate=50.0, start=2**40, seed=3)
    dbl = rlgdemod.demodulate(counts, fs=4000.0, precision="double", **FIXED)
    flt = rlgdemod.demodulate(counts, fs=4000.0, precision="float", **FIXED)
    for f in ("zero_lag", "fir", "stripped"):
        assert np.abs(getattr(flt, f) - getattr(dbl, f))[2000:].max() < 0.05, f


def test_counter_at_2_pow_40_gives_the_same_answer():
    counts, _ = dithered_record(seconds=1.0, rate=2.0, seed=4)
    a = rlgdemod.demodulate(counts, fs=4000.0, **FIXED)
    b = rlgdemod.demodulate(counts + 2**40, fs=4000.0, **FIXED)
    assert np.abs((b.zero_lag - 2**40) - a.zero_lag).max() <= 2.0**-12
    np.testing.assert_array_equal(a.gains, b.gains)


@pytest.mark.parametrize("cuts", [[1], [7, 1000, 1001], [3999]])
def test_chunking_equals_one_pass(cuts):
    counts, _ = dithered_record(seconds=1.0, rate=1.3, seed=5)
    whole = rlgdemod.demodulate(counts, fs=4000.0, **FIXED)
    demod = rlgdemod.Demodulator(fs=4000.0, **FIXED)
    parts = [demod.process(c) for c in np.split(counts, cuts)]
    for f in ("zero_lag", "fir", "stripped", "gains"):
        np.testing.assert_array_equal(np.concatenate([getattr(p, f) for p in parts]),
                                      getattr(whole, f))


@pytest.mark.parametrize("hz", [200.0, 260.0, 343.0, 451.5, 560.0, 800.0])
def test_dither_frequency_found_from_the_first_second(hz):
    rec = simulate("slow_tracking", seconds=1.0, seed=7, dither_hz=hz)
    found = detect_dither(rec.unwrapped(), rec.fs)
    assert abs(found[0]["dither_hz"] - hz) < 0.02
    assert abs(found[0]["amplitude_pulses"] - 500.0) < 25.0


def test_each_axis_of_a_block_gets_its_own_frequency_and_the_others_as_tones():
    rec = simulate("three_axes", seconds=1.5, seed=1)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    found = [s["autoconfig"]["dither_hz_found"] for s in out.settings]
    np.testing.assert_allclose(found, [343.0, 379.0, 411.0], atol=0.02)
    assert out.settings[0]["autoconfig"]["coupled_hz"] == pytest.approx([379.0, 411.0], abs=0.02)
    assert 379.0 == pytest.approx(out.settings[0]["iq_tones_hz"][2], abs=0.02)


def test_no_dither_is_an_error_that_says_what_to_do():
    rng = np.random.default_rng(0)
    counts = np.cumsum(rng.integers(-1, 2, 4000))
    with pytest.raises(InputError, match="give dither_hz"):
        rlgdemod.demodulate(counts, fs=4000.0)
    with pytest.raises(InputError, match="0.1 s"):
        detect_dither(counts[:100], 4000.0)


def test_filters_and_integer_period_designed_for_the_found_frequency():
    low = filter_settings(4000.0, 200.0)
    assert low["fir_stop_hz"] == pytest.approx(180.0) and low["fir_taps"] > 81
    d = design_filters(4000.0, **low)
    assert d.fir_report["stopband_attenuation_db"] >= 100.0
    assert filter_settings(4000.0, 343.0)["fir_taps"] == 81  # the paper's design where it fits
    assert integer_period_samples(4000.0, 400.0) == {"period_samples": 10.0, "window_samples": 10}
    # the paper's method, given no settings, is set up for a 560 Hz gyro as well
    rec = simulate("far_dither", seconds=2.0, seed=1)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method="kalman-paper",
                              counter_bits=rec.counter_bits)
    assert out.settings[0]["dither_hz"] == pytest.approx(560.0, abs=0.02)
    e = out.zero_lag[4000:] - rec.truth[4000:]
    assert np.sqrt(np.mean(e * e)) < 0.5


def test_harmonics_that_alias_onto_the_body_band_are_left_out():
    d = design_iqkf(4000.0, 800.0)  # 5 x 800 Hz = fs: the 5th harmonic would sit at 0 Hz
    assert d.tones_hz == [2400.0] and "harmonic 5" in d.dropped[0]
    with pytest.raises(InputError, match="Nyquist"):
        design_iqkf(4000.0, 2100.0)
    with pytest.raises(InputError, match="unknown setting"):
        design_iqkf(4000.0, 343.0, iq_q=1.0)


def test_tuning_is_reported_and_skipped_when_values_are_given():
    rec = simulate("radar_scan", seconds=2.0, seed=2)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    t = out.settings[0]["tuning"]
    assert len(t["candidates"]) >= 6 and t["chosen"]["iq_q_body"] >= 1e-4  # a turning gyro
    # Judged against the simulator's truth, which the tuning never sees, the choice it made from
    # the counts alone is within 10 % of the best candidate and better than the untuned defaults.
    s0 = int(0.5 * rec.fs)

    def truth_rms(result):
        e = result.zero_lag[s0:] - rec.truth[s0:]
        return float(np.sqrt(np.mean(e * e)))

    # (each candidate as the fixed-gain filter it is scored as: with agility a quiet body that
    # follows the scan's steps by agile episodes has a lower RMS and a larger max, which the
    # score's max term weighs; the chosen one starts no episode on this record)
    per_candidate = [truth_rms(rlgdemod.demodulate(rec.counts, fs=rec.fs,
                                                   counter_bits=rec.counter_bits, iq_agile=False,
                                                   **{k: c[k] for k in t["chosen"]}))
                     for c in t["candidates"]]
    assert out.settings[0]["agile_episodes"] == 0
    untuned = truth_rms(rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                                            tune=False))
    assert truth_rms(out) <= 1.10 * min(per_candidate)
    assert truth_rms(out) < untuned
    given = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                                iq_q_body=1e-4)
    assert "tuning" not in given.settings[0] and given.settings[0]["iq_q_body"] == 1e-4


def test_method_names():
    assert rlgdemod.METHODS[:2] == ("kalman", "fir")
    counts, _ = dithered_record(seconds=0.5, seed=9)
    a = rlgdemod.demodulate(counts, fs=4000.0, method="kalman", dither_hz=343.0)
    b = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0)
    np.testing.assert_array_equal(a.zero_lag, b.zero_lag)
    c = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    assert c.method == "kalman-iq"
    with pytest.raises(InputError, match="unknown method"):
        rlgdemod.demodulate(counts, fs=4000.0, method="kalman-x")


def test_streaming_needs_its_first_chunk_to_configure():
    d = rlgdemod.Demodulator(fs=4000.0)
    assert d.needs_data
    with pytest.raises(InputError, match="give dither_hz"):
        _ = d.delay
    counts, _ = dithered_record(seconds=1.5, seed=10)
    d.configure(counts)
    assert not d.needs_data and d.delay == 40
    assert d.settings[0]["autoconfig"]["dither_hz_found"] == pytest.approx(343.0, abs=0.05)


def test_cli_demod_configures_from_the_file(tmp_path):
    from rlgdemod.cli.main import main

    rec = simulate("far_dither", seconds=2.0, seed=2)
    src = tmp_path / "counts.npy"
    np.save(src, rec.unwrapped())
    out = tmp_path / "out.npz"
    assert main(["demod", str(src), "--fs", "4000", "-o", str(out), "-q"]) == 0
    with np.load(out) as f:
        zl = f["zero_lag"]
    e = zl.reshape(-1)[4000:] - rec.truth[4000:]
    assert np.sqrt(np.mean(e * e)) < 0.15


@pytest.mark.parametrize("agile", [False, True])
def test_core_matches_numpy_reference_under_a_drifting_dither(agile):
    # the tracker's learned drift (it moves omega on at every update, and while agile a share a
    # sample): 3 Hz over 1.5 s, the stiff dither model, and, agile, a shock inside the drift
    shock = {"shocks": 1, "shock_at_s": [1.0], "shock_rate_deg_s": 200.0} if agile else {}
    rec = simulate("static", seconds=1.5, seed=21, dither_drift_hz=3.0, **shock)
    counts = rec.unwrapped()
    des = design_iqkf(4000.0, 343.0, iq_q_body=3e-6, iq_q_envelope=3e-4, iq_q_phasor=0.02,
                      iq_agile=agile)
    if agile:
        des = kalman_iq.tuned_agility(des)
    zl, _, st, ph, om = _run_core(counts, des, design_filters(4000.0).fir_taps)
    ref = iqkf_reference(counts, des)
    np.testing.assert_allclose(zl, ref["zero_lag"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(st, ref["stripped"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(om * 4000.0 / (2 * np.pi), ref["omega_hz"], rtol=0, atol=1e-9)
    assert abs(ref["omega_hz"][-1] - 343.0) > 2.5  # the tracker followed the drift
    if agile:  # ... and while agile it went on tracking
        assert ref["agile_events"] >= 1
        assert np.any(np.diff(ref["omega_hz"])[ref["agile"][1:]] != 0)
        # the episode ended once its gains settled, 2 Hz off the design's frequency, where they
        # never come within AGILE_GAIN_TOL of its K_q (it ran to AGILE_MAX_SAMPLES, 16384 samples
        # after its last trigger, past this record's end)
        first = int(np.argmax(ref["agile"]))
        assert not ref["agile"][-1] and ref["agile"][first:].argmin() < 2000


def test_a_drifting_dither_leaves_no_phase_lag_in_band_vibration():
    # 50-150 Hz band vibration, which tuning gives a loose body (it follows what is left of the
    # dither into the output), on a dither drifting 3 Hz over 6 s, the default method: the
    # issue 10 target RMS <= 0.3, max <= 1, and nothing of the dither left in the error (the
    # tracker's learned drift; before it, 0.534 / 1.36 with 0.45 pulse RMS at 343-346 Hz: the
    # (p, p') loop's constant phase lag behind a frequency ramp)
    rec = simulate("vibration_band", seconds=6.0, seed=40, dither_drift_hz=3.0)
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    e = (out.zero_lag - rec.truth)[8000:]
    assert np.sqrt(np.mean(e * e)) <= 0.3 and np.abs(e).max() <= 1.0
    power = np.abs(np.fft.rfft(e * np.hanning(e.size))) ** 2
    hz = np.fft.rfftfreq(e.size, 1.0 / rec.fs)
    near_dither = np.sqrt(power[(hz >= 330) & (hz < 360)].sum() / power.sum()) * e.std()
    assert near_dither < 0.1, near_dither
    assert abs(out.settings[0]["dither_hz_tracked"] - 346.0) < 0.02


@pytest.mark.parametrize("agile", [False, True])
def test_core_matches_numpy_reference_with_a_vibration_mode(agile):
    # a 150 Hz vibration line as a mode of the body (its in-phase part in the zero-lag output, not
    # in the dither estimate), behind a drive-noise dither and, agile, through a shock: the
    # fixed-gain step (run-time sizes), the agile step, the rewind and the provisional output
    shock = {"shocks": 1, "shock_at_s": [1.0], "shock_rate_deg_s": 200.0} if agile else {}
    rec = simulate("static", seconds=1.5, seed=20, noise_injection=0.2, vibration_pulses=30.0,
                   vibration_hz=[150.0], **shock)
    counts = rec.unwrapped()
    des = design_iqkf(4000.0, 343.0, vibration_hz=[150.0], q_vibration=0.003, iq_q_body=3e-5,
                      iq_q_envelope=0.006, iq_q_phasor=0.02, iq_agile=agile)
    if agile:
        des = kalman_iq.tuned_agility(des)
    assert des.body_tones_hz == [150.0] and des.config["num_body_tones"] == 1
    assert des.output_row[des.body_order + 4 + 2 * (len(des.tone_mult) - 1)] == 1.0
    p = _core.IQPipeline(design_filters(4000.0).fir_taps, des, guard=False)
    n = counts.shape[0]
    zl, st = np.empty(n), np.empty(n)
    p.process(np.ascontiguousarray(counts), zl, None, st, None, None)
    ref = iqkf_reference(counts, des)
    np.testing.assert_allclose(zl, ref["zero_lag"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(st, ref["stripped"], rtol=0, atol=1e-9)
    if agile:
        assert ref["agile_events"] >= 1 and ref["rewinds"]
    # the vibration is angle: the output follows it (the truth's 30 pulses at 150 Hz; after 1 s,
    # through the shock when agile)
    err = (zl - rec.truth)[4000:]
    assert np.sqrt(np.mean(err * err)) < (1.0 if agile else 0.3)
    # and the float build gives the same within its precision
    pf = _core.IQPipeline(design_filters(4000.0).fir_taps, des, guard=False, precision="float")
    zf = np.empty(n)
    pf.process(np.ascontiguousarray(counts), zf, None, None, None, None)
    assert np.abs(zf - zl)[2000:].max() < 0.05


# --------------------------------------------------------------------------------------------------
# vibration lines the user gives (the setting iq_vibration_hz)


def _line_record(seconds=1.5):
    # 30 pulses at 150 Hz on a gyro at rest (seed 20): angle the zero-lag output must keep
    return simulate("static", seconds=seconds, seed=20, vibration_pulses=30.0, vibration_hz=[150.0])


def test_given_vibration_lines_are_the_design_with_those_modes():
    rec = _line_record()
    counts = rec.unwrapped()
    plain = dict(FIXED, iq_agile=False, guard=False)  # the fixed-gain step alone
    given = rlgdemod.demodulate(counts, fs=4000.0, iq_vibration_hz=[150.0], **plain)
    s = given.settings[0]
    assert s["iq_vibration_hz"] == [150.0] and "tuning" not in s
    # the same numbers as the design with that mode, stepped by the NumPy reference
    des = design_iqkf(4000.0, 343.0, vibration_hz=[150.0], iq_agile=False)
    assert des.body_tones_hz == [150.0] and s["iq_tones_hz"] == des.tones_hz
    ref = iqkf_reference(counts, des)
    np.testing.assert_allclose(given.zero_lag, ref["zero_lag"], rtol=0, atol=1e-9)
    # a typed settings object and design_iqkf by the settings' names: the same
    from rlgdemod.settings import KalmanIQSettings

    typed = rlgdemod.demodulate(counts, fs=4000.0, settings=KalmanIQSettings(
        iq_vibration_hz=[150.0], tune=False, iq_agile=False), dither_hz=343.0, guard=False)
    np.testing.assert_array_equal(typed.zero_lag, given.zero_lag)
    by_name = design_iqkf(4000.0, 343.0, iq_vibration_hz=[150.0], iq_q_vibration=0.003,
                          iq_agile=False)
    np.testing.assert_array_equal(by_name.gain, des.gain)
    # the lines change the output: without them the untuned body filters the vibration away
    without = rlgdemod.demodulate(counts, fs=4000.0, **plain)
    err = lambda out: np.sqrt(np.mean((out.zero_lag - rec.truth)[4000:] ** 2))  # noqa: E731
    assert np.abs(without.zero_lag - given.zero_lag).max() > 5.0
    assert err(given) < 0.3 < 2.0 < err(without)
    # iq_q_vibration is the modes' random walk
    stiffer = rlgdemod.demodulate(counts, fs=4000.0, iq_vibration_hz=[150.0],
                                  iq_q_vibration=1e-4, **plain)
    ref = iqkf_reference(counts, design_iqkf(4000.0, 343.0, vibration_hz=[150.0], q_vibration=1e-4,
                                             iq_agile=False))
    np.testing.assert_allclose(stiffer.zero_lag, ref["zero_lag"], rtol=0, atol=1e-9)
    assert np.abs(stiffer.zero_lag - given.zero_lag).max() > 1e-3


def test_given_lines_are_every_gyros_or_one_list_per_gyro():
    dm = rlgdemod.Demodulator(fs=4000.0, n_gyros=2, dither_hz=[343.0, 379.0], tune=False,
                              iq_vibration_hz=[150.0])
    assert [s["iq_vibration_hz"] for s in dm.settings] == [[150.0], [150.0]]
    dm = rlgdemod.Demodulator(fs=4000.0, dither_hz=[343.0, 379.0], tune=False,
                              iq_vibration_hz=[[150.0], []])  # two gyros, from the lists
    assert [s["iq_vibration_hz"] for s in dm.settings] == [[150.0], []]
    assert dm.settings[1]["iq_tones_hz"] == [1137.0, 1895.0, 343.0]  # the other gyro's, no mode


def test_given_lines_with_tuning_on_tune_the_q_with_the_modes_and_search_no_lines():
    rec = _line_record(seconds=5.0)
    out = rlgdemod.demodulate(rec.unwrapped(), fs=4000.0, iq_vibration_hz=[150.0])
    s = out.settings[0]
    assert "chosen" in s["tuning"] and "iq_vibration_hz" not in s["tuning"]["chosen"]
    assert s["iq_vibration_hz"] == [150.0]
    assert all(c.get("iq_vibration_hz") is None for c in s["tuning"]["candidates"])  # no search
    # given none (an empty list): no modes, and no search either, where it would take one
    none = rlgdemod.demodulate(rec.unwrapped(), fs=4000.0, iq_vibration_hz=[])
    assert none.settings[0]["iq_vibration_hz"] == []
    found = rlgdemod.demodulate(rec.unwrapped(), fs=4000.0)
    assert found.settings[0]["iq_vibration_hz"] == [150.0]  # what the search finds by itself
    np.testing.assert_array_equal(out.zero_lag, found.zero_lag)  # the same design
    # a line that collides is refused before tuning runs, as without tuning
    with pytest.raises(InputError, match=r"the line 340 Hz is within 20 Hz of another tone"):
        rlgdemod.demodulate(rec.unwrapped(), fs=4000.0, iq_vibration_hz=[340.0])


@pytest.mark.parametrize("value, words", [
    ([-5.0], "setting iq_vibration_hz (gyro 0) must be a list of frequencies in Hz"),
    (["x"], "setting iq_vibration_hz (gyro 0) must be a list of frequencies in Hz"),
    ([float("nan")], "must be a list of frequencies in Hz, each positive and finite"),
    ([2500.0], "setting iq_vibration_hz (gyro 0): the line 2500 Hz is not below fs/2 = 2000 Hz"),
    ([340.0], "the line 340 Hz is within 20 Hz of another tone at 343 Hz (the model: the dither "
              "at 343 Hz, tones at 1029, 1715 Hz); leave that line out"),
    ([1035.0], "the line 1035 Hz is within 20 Hz of another tone at 1029 Hz"),  # the 3rd harmonic
    ([150.0, 160.0], "the line 160 Hz is within 20 Hz of another tone at 150 Hz"),
    ([12.0], "the line 12 Hz is within 20 Hz of 0 Hz"),
    ([1995.0], "the line 1995 Hz is at the Nyquist frequency"),
])
def test_bad_vibration_lines_are_one_line_errors_naming_the_setting(value, words):
    with pytest.raises(InputError) as e:
        rlgdemod.Demodulator(fs=4000.0, n_gyros=1, iq_vibration_hz=value, **FIXED)
    assert words in str(e.value) and "\n" not in str(e.value), str(e.value)
    with pytest.raises(InputError, match=r"setting iq_q_vibration \(gyro 0\) must be positive"):
        rlgdemod.Demodulator(fs=4000.0, n_gyros=1, iq_vibration_hz=[150.0], iq_q_vibration=0,
                              **FIXED)


def test_a_candidate_mapper_is_the_setting_threads_own():
    # rlgdemod.dask sets a cluster's mapper for the length of one configure: another thread
    # tuning meanwhile must run its candidates itself (a module global would hand it the cluster)
    import threading

    from rlgdemod.methods import kalman_iq_tuning as tuning

    seen = {}
    inside, done = threading.Event(), threading.Event()

    def mapper(run, candidates):
        return [run(c) for c in candidates]

    def holder():
        with tuning.candidates_run_by(mapper):
            seen["holder"] = tuning._CANDIDATES_RUN_BY.get()
            inside.set()
            done.wait(5)

    t = threading.Thread(target=holder)
    t.start()
    assert inside.wait(5)
    seen["other"] = tuning._CANDIDATES_RUN_BY.get()
    done.set()
    t.join()
    assert seen["holder"] is mapper
    assert seen["other"] is tuning.run_here
    assert tuning._CANDIDATES_RUN_BY.get() is tuning.run_here


@pytest.mark.parametrize("scenario, guard_acts", [("static", False), ("shock", True),
                                                  ("read_errors", True), ("slips", True),
                                                  ("dropped_samples", None)])
def test_tuning_with_one_shared_fir_scores_as_each_candidate_s_own(scenario, guard_acts,
                                                                   monkeypatch):
    """Tuning computes each window's FIR once and runs the candidates without theirs (the FIR
    costs three times the estimator); a candidate whose guard acted, and a window with gaps, run
    their own FIR. Every score and nll must be what each candidate's own FIR gives, bit for bit,
    on records where the guard holds counts (read errors), follows jumps (slips) and bridges gaps,
    on two windows at once, and in the float build."""
    from rlgdemod.methods import kalman_iq_tuning as tuning
    rec = simulate(scenario, seconds=6.0, seed=4)
    z = np.asarray(rec.counts, dtype=np.int64)
    gaps = None
    if rec.sample_numbers is not None:
        gaps = np.concatenate([[0], np.diff(np.asarray(rec.sample_numbers)) - 1])
    taps = design_filters(rec.fs).fir_taps
    calls = []
    set_fir = _core.IQPipeline.set_fir
    monkeypatch.setattr(_core.IQPipeline, "set_fir",
                        lambda self, on: (calls.append(bool(on)), set_fir(self, on))[1])
    for precision in ("double", "float"):
        out = {}
        for share in (False, True):
            calls.clear()
            best, scores = tuning.tune_iqkf(z, rec.fs, 343.0, taps, gaps=gaps, starts=(0, 4000),
                                            precision=precision, share_fir=share)
            out[share] = best, [(c, s, n) for c, s, n in scores], list(calls)
        assert out[True][0] == out[False][0]
        assert out[True][1] == out[False][1]  # scores and nll: == on floats, bit for bit
        assert all(out[False][2])  # without sharing every candidate ran its own FIR
        shared = out[True][2]
        if guard_acts is None:  # gaps: every window's FIR is the candidate's own
            assert all(shared)
        elif not guard_acts:  # a clean record: every candidate's two windows share the FIR
            assert shared == [False] * (2 * len(scores))
        else:  # the shared FIR tried, and given up where a guard held or followed a count
            assert False in shared and True in shared
