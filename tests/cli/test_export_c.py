"""rlgdemod export-c: the exported C configuration, compiled with the core on the desktop, gives
the Python package's result (the double build exactly, the float build within 0.01 pulse)."""

import shutil

import numpy as np
import pytest

import firmware_tools as fw
from rlgdemod.errors import InputError
from rlgdemod.export import export_c

pytestmark = pytest.mark.skipif(shutil.which("cc") is None or shutil.which("make") is None,
                                reason="no C compiler (cc) or make on this machine")


@pytest.mark.parametrize("method", list(fw.METHODS))
def test_exported_configuration_reproduces_the_python_result(method, tmp_path):
    # turntable, 3 s, seed 1, from a counter at 2^40, read as a 32-bit counter; two axes so that
    # the tables of more than one axis are exercised (the second axis gets the 1-D record again
    # through the simulator's axes; here: the same scenario with axes=2)
    gen, build = tmp_path / "gen", tmp_path / "build"
    z, py, _ = fw.prepare(gen, method, "turntable", 3.0, 1, counter_start=2**40, axes=2,
                          dither_hz=[343.0, 379.0])
    # kalman-iq's core is built (CAPACITY=1) with its step unrolled for the exported designs'
    # shapes only (tones, of them the body's): here two harmonics and the other gyro's dither. Every
    # method has one: kalman-iq's own, or the read-error guard's predictor beside the others
    capacity = (gen / "gyros_capacity.h").read_text()
    assert "#define RLGD_IQ_SHAPES(DO) DO(3, 0)\n" in capacity
    assert "#define RLGD_IQ_MAX_TONES 3\n" in capacity
    source = (gen / "gyros.c").read_text()
    assert source.count(".num_tones = 3,") == 2  # one model per axis
    assert source.count("_guard_predictor = {") == (0 if method == "kalman-iq" else 2)
    fw.make(gen, build, "desktop")
    out_d, _ = fw.run_desktop(build, "double", 2)
    out_f, _ = fw.run_desktop(build, "float", 2)
    assert out_d.shape == py.shape == z.shape
    # the double build is the same C code the package runs: the same numbers
    np.testing.assert_allclose(out_d, py, rtol=0, atol=1e-9)
    err_f = np.abs(out_f - py).max()
    print(f"{method}: desktop float vs Python double, max |diff| {err_f:.2e} pulses")
    assert err_f < 0.01


#: 30 pulses of angular vibration at 150 Hz on fast sine tracking, drive noise 0.2 (the noise_mild
#: gyro of bench/field_sweep.py): tuning's mode search takes a mode of the body at 150 Hz
VIBRATION = dict(noise_injection=0.2, vibration_pulses=30.0, vibration_hz=[150.0], motion="sine",
                 amplitude_deg=5.0, freq_hz=1.0)


@pytest.mark.parametrize("how", ["given", "tuned"])
def test_exported_vibration_modes_reproduce_the_python_result(how, tmp_path):
    # the mode given by the user (untuned), or found by tuning on the recording: either way the
    # firmware's configuration holds it as a body tone (num_body_tones: its in-phase part is
    # angle); exported as a dither tone, the 30 pulses would be stripped from zero_lag
    gen, build = tmp_path / "gen", tmp_path / "build"
    settings = {"iq_vibration_hz": [150.0]} if how == "given" else {"tune": True}
    z, py, dm = fw.prepare(gen, "kalman-iq", "static", 5.0, 20, settings=settings, **VIBRATION)
    s = dm.settings[0]
    assert s["iq_vibration_hz"] == [150.0]
    assert ("chosen" in s.get("tuning", {})) == (how == "tuned")
    # a record for the modes alone: neither the guard nor the agility acted (both are exported
    # and tested on their own records below)
    assert s["read_error_guard"]["rejected"] == 0 and s["agile_episodes"] == 0
    source = (gen / "gyros.c").read_text()
    assert ".num_tones = 3, .num_body_tones = 1," in source and "150.0}" in source
    # the core is built (CAPACITY=1) with the step unrolled for this design's shape only: two
    # harmonics and the mode (the numbers below are then that shape's code's)
    assert "#define RLGD_IQ_SHAPES(DO) DO(3, 1)\n" in (gen / "gyros_capacity.h").read_text()
    fw.make(gen, build, "desktop")
    out_d, _ = fw.run_desktop(build, "double", 1)
    out_f, _ = fw.run_desktop(build, "float", 1)
    np.testing.assert_allclose(out_d, py, rtol=0, atol=1e-9)
    assert np.abs(out_f - py).max() < 0.01


@pytest.mark.parametrize("tune", [False, True])
def test_exported_agility_follows_a_shock_as_the_package_does(tune, tmp_path):
    # two 200 deg/s shocks with 5 ms edges at rest (bench/field_sweep.py's shock line, seed 20):
    # the package's kalman-iq runs episodes of agility through them; the exported tables carry
    # that agility (before, the firmware's rlgd_demod had none: its fixed gain alone took the
    # shocks), the untuned design's and the tuned one's (with the rewind, the provisional output,
    # the hold, the episode's dither model and the refit)
    gen, build = tmp_path / "gen", tmp_path / "build"
    # with the read-error guard, as the package runs by default (the untuned design's guard holds
    # two of the shocks' samples, the provisional path: the firmware's guard does the same)
    z, py, dm = fw.prepare(gen, "kalman-iq", "static", 6.0, 20, settings={"tune": tune},
                           shocks=2, shock_rate_deg_s=200.0, shock_rise_ms=5.0,
                           shock_hold_ms=10.0)
    s = dm.settings[0]
    assert s["agile_episodes"] >= 2 and ("chosen" in s.get("tuning", {})) == tune
    source = (gen / "gyros.c").read_text()
    assert "gyros_axis0_agility" in source and f".refit_ratio = {1.0 if tune else 0.0}" in source
    fw.make(gen, build, "desktop")
    out_d, _ = fw.run_desktop(build, "double", 1)
    out_f, _ = fw.run_desktop(build, "float", 1)
    np.testing.assert_allclose(out_d, py, rtol=0, atol=1e-9)
    assert np.abs(out_f - py).max() < 0.05


#: Counter faults on a turn with a shock: single-sample read errors of 100 to 10 000 pulses, slips
#: of 1 to 100 pulses that stay, a 200 deg/s shock with 5 ms edges (issue 10's magnitudes)
FAULTS = dict(read_errors=6, read_error_pulses=[100.0, 10000.0], slips=4, slip_pulses=[1, 100],
              shocks=1, shock_rate_deg_s=200.0, shock_rise_ms=5.0, shock_hold_ms=10.0)


@pytest.mark.parametrize("method, tune", [("kalman-iq", False), ("kalman-iq", True),
                                          ("lms", False), ("fir", False), ("notch", False)])
def test_exported_guard_holds_read_errors_and_follows_slips_as_the_package_does(method, tune,
                                                                                tmp_path):
    # the tables carry the read-error guard (its threshold, the step detector of a tuned
    # kalman-iq, the kalman-iq predictor beside the other methods) and the firmware runs it
    # (rlgd_guard_demod_step): the same samples held, read errors and slips found, the same
    # output; without it the target is hundreds of pulses off the package
    gen, build = tmp_path / "gen", tmp_path / "build"
    settings = {"tune": True} if tune else {}
    z, py, dm = fw.prepare(gen, method, "turntable", 6.0, 31, settings=settings, **FAULTS)
    rep = dm.settings[0]["read_error_guard"]
    assert rep["read_errors"] >= 5 and rep["jumps"] >= 2
    fw.make(gen, build, "desktop")
    out_d, summary = fw.run_desktop(build, "double", 1)
    out_f, summary_f = fw.run_desktop(build, "float", 1)
    for key in ("rejected", "read_errors", "jumps"):
        assert summary[key] == summary_f[key] == rep[key], key
    np.testing.assert_allclose(out_d, py, rtol=0, atol=1e-9)
    err_f = np.abs(out_f - py).max()
    bare = tmp_path / "bare"
    fw.make(gen, bare, "desktop", guard=False)
    out_bare, summary_bare = fw.run_desktop(bare, "double", 1)
    unguarded = np.abs(out_bare - py).max()
    print(f"{method}{' tuned' if tune else ''}: {rep['rejected']} held, {rep['read_errors']} read "
          f"errors, {rep['jumps']} jumps; desktop float vs the package {err_f:.2e} pulses; "
          f"without the guard {unguarded:.0f} pulses")
    assert err_f < 0.05
    assert summary_bare["rejected"] == 0 and unguarded > 50


def test_export_from_a_recording_configures_from_the_data(tmp_path):
    gen = tmp_path / "gen"
    from make_recording import write_recording

    rec = write_recording(gen, "static", 2.0, seed=4, dither_hz=351.0)
    ex = export_c(rec.fs, "kalman-iq", counts=rec.counts)  # dither found, tuned on the record
    assert abs(ex.axes[0]["dither_hz"] - 351.0) < 1.0
    assert "RLGD_METHOD_KALMAN_IQ" in ex.source


def test_export_refuses_what_it_cannot_write():
    with pytest.raises(InputError, match="C identifier"):
        export_c(4000.0, "fir", n_axes=1, dither_hz=343.0, name="2bad")
    with pytest.raises(InputError, match="n_axes"):
        export_c(4000.0, "fir", dither_hz=343.0)
    with pytest.raises(InputError, match="pickoff"):
        export_c(4000.0, "lms", n_axes=1, dither_hz=343.0, pickoff=True)


def test_cli_export_c_from_settings_and_from_a_recording(tmp_path, capsys):
    from rlgdemod.cli.main import main
    from make_recording import write_recording

    assert main(["export-c", "-o", str(tmp_path / "a"), "--dither-hz", "343,379,411",
                 "--method", "lms"]) == 0
    text = (tmp_path / "a" / "gyros.c").read_text()
    assert text.count("RLGD_METHOD_LMS") == 3 and ".hp_hz = 70.0" in text
    assert "#define GYROS_NUM_AXES 3" in (tmp_path / "a" / "gyros.h").read_text()
    # the vibration lines a user knows, as a flag: the last tones of the firmware's model
    assert main(["export-c", "-o", str(tmp_path / "v"), "--dither-hz", "343",
                 "--iq-vibration-hz", "90,150"]) == 0
    text = (tmp_path / "v" / "gyros.c").read_text()
    assert ".num_tones = 4, .num_body_tones = 2," in text and ", 90.0, 150.0}" in text
    rec = write_recording(tmp_path, "static", 2.0, seed=4, dither_hz=351.0)
    np.save(tmp_path / "rec.npy", rec.counts)
    assert main(["export-c", str(tmp_path / "rec.npy"), "--fs", str(rec.fs), "-o",
                 str(tmp_path / "b"), "--name", "imu"]) == 0
    out = capsys.readouterr().out
    assert "configured from" in out and "rec.npy" in out
    src = (tmp_path / "b" / "imu.c").read_text()
    assert "RLGD_METHOD_KALMAN_IQ" in src and ".dither_hz = 351." in src


@pytest.mark.parametrize("argv, message", [
    (["export-c", "-o", "x"], "needs --dither-hz"),
    (["export-c", "-o", "x", "--dither-hz", "343", "--name", "9x"], "C identifier"),
    (["export-c", "-o", "x", "--dither-hz", "343", "--tune", "1"], "configured from data"),
    (["export-c", "missing.npz", "-o", "x"], "missing.npz"),
])
def test_cli_export_c_errors_are_one_line(argv, message, tmp_path, capsys, monkeypatch):
    from rlgdemod.cli.main import main

    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
