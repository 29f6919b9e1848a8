"""rlgdemod.settings_file: settings that travel. What a run's configuration and tuning found,
saved (``demod --save-settings``) and given back (``--settings``, ``Demodulator(settings=...)``),
gives the batch run's output bit for bit in chunks of any size; a Demodulator that cannot tune
says so."""

import subprocess
import sys

import numpy as np
import pytest

import rlgdemod
from rlgdemod.cli.main import main
from rlgdemod.sim.simulator import simulate


def run(*args):
    r = subprocess.run([sys.executable, "-m", "rlgdemod.cli", *map(str, args)],
                       capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


# --------------------------------------------------------------------------------------------------
# settings that travel: --save-settings, --settings, Demodulator(settings=...)


@pytest.mark.parametrize("scenario,n_gyros", [("turntable", 1), ("three_axes", 3)])
def test_saved_settings_give_the_batch_output_bit_for_bit_in_4_sample_chunks(
        tmp_path, scenario, n_gyros):
    from rlgdemod.settings_file import load_settings

    rec = simulate(scenario, 5.0, seed=2)
    src = tmp_path / "rec.npz"
    np.savez(src, counts=rec.counts, fs=rec.fs)
    out, saved = tmp_path / "out.npz", tmp_path / "run.json"
    assert main(["demod", str(src), "-o", str(out), "-q", "--save-settings", str(saved)]) == 0
    batch = np.load(out)
    settings = load_settings(saved)
    assert settings.n_gyros == n_gyros and settings.method == "kalman-iq"
    assert all(settings.tuned)  # tuning ran in the batch, and the file says what it chose
    live = rlgdemod.Demodulator(fs=rec.fs, settings=settings)
    assert not live.needs_data  # nothing left to find or tune
    parts = [live.process(c) for c in np.array_split(rec.counts, len(rec.counts) // 4)]
    for name in ("zero_lag", "fir", "stripped", "gains"):
        got = np.concatenate([getattr(p, name) for p in parts])
        np.testing.assert_array_equal(got, batch[name], err_msg=name)
    # the file path works as settings= too, and --settings gives the same file again
    again = rlgdemod.demodulate(rec.counts, fs=rec.fs, settings=str(saved))
    np.testing.assert_array_equal(again.zero_lag, batch["zero_lag"])
    out2 = tmp_path / "again.npz"
    assert main(["demod", str(src), "-o", str(out2), "-q", "--settings", str(saved)]) == 0
    np.testing.assert_array_equal(np.load(out2)["zero_lag"], batch["zero_lag"])
    # an output carries its run's settings too: the .npz (a batch's NAME.npz) gives them back
    from_output = rlgdemod.demodulate(rec.counts, fs=rec.fs, settings=str(out))
    np.testing.assert_array_equal(from_output.zero_lag, batch["zero_lag"])


def test_streaming_that_cannot_tune_says_so_with_a_warning(tmp_path):
    from rlgdemod.errors import UntunedWarning

    rec = simulate("turntable", 3.0, seed=1)
    chunks = np.array_split(rec.counts, len(rec.counts) // 4)
    demod = rlgdemod.Demodulator(fs=rec.fs, dither_hz=343.0)  # finding it needs 0.1 s
    with pytest.warns(UntunedWarning, match=r"kalman-iq not tuned: first chunk of 4 samples, "
                                            r"tuning needs 4040.*--save-settings"):
        demod.process(chunks[0])
    for c in chunks[1:]:  # said once, not per chunk
        demod.process(c)
    assert "skipped" in demod.settings[0]["tuning"]
    # the configuration did not want tuning: nothing to say
    quiet = rlgdemod.Demodulator(fs=rec.fs, dither_hz=343.0, tune=False)
    quiet.process(chunks[0])
    # a whole record too short to tune on: no split would tune it; the summary says so
    short = tmp_path / "short.npy"
    np.save(short, rec.counts[:2000])
    code, stdout, stderr = run("demod", short, "--fs", "4000", "-o", tmp_path / "o.npz")
    assert code == 0 and stderr == "", stderr
    assert "note: not tuned, the record is too short: first chunk of 2000 samples" in stdout


def test_settings_that_do_not_fit_the_run_are_one_line_errors(tmp_path):
    rec = simulate("static", 2.0, seed=1)
    src = tmp_path / "rec.npz"
    np.savez(src, counts=rec.counts, fs=rec.fs)
    saved = tmp_path / "run.json"
    assert main(["demod", str(src), "-o", str(tmp_path / "o.npz"), "-q", "--save-settings",
                 str(saved)]) == 0
    cases = [
        (["--fs", "8000"], "the settings are for fs 4000 Hz"),
        (["--method", "lms"], "the settings are for method 'kalman-iq', not 'lms'"),
        (["--dither-hz", "350"], "dither_hz given both"),
    ]
    for extra, message in cases:
        code, _, stderr = run("demod", src, "-o", tmp_path / "x.npz", "--settings", saved, *extra)
        last = stderr.strip().splitlines()[-1]  # (--fs 8000 also warns that the file says 4000)
        assert code == 2 and last.startswith("rlgdemod: error: ") and message in last, stderr
    (tmp_path / "bad.json").write_text('{"format": "something else"}')
    code, _, stderr = run("demod", src, "-o", tmp_path / "x.npz", "--settings", tmp_path / "bad.json")
    assert code == 2 and "not an rlgdemod settings file" in stderr
    with pytest.raises(rlgdemod.InputError, match="the settings are for 1 gyro"):
        rlgdemod.Demodulator(fs=4000.0, n_gyros=3, settings=str(saved))


@pytest.mark.parametrize("method", ["kalman-paper", "lms", "notch", "integer-period"])
def test_every_method_replays_bit_for_bit_from_its_saved_settings(tmp_path, method):
    # the band-pass reference (kalman-paper, lms) too: its order found for the spec is saved as
    # not given (a forced order designs another filter), a measured period as the one measured
    rec = simulate("three_axes", 3.0, seed=4)
    src = tmp_path / "rec.npz"
    np.savez(src, counts=rec.counts, fs=rec.fs)
    out, saved = tmp_path / "out.npz", tmp_path / "run.json"
    extra = ["--period-samples", "measure"] if method == "integer-period" else []
    assert main(["demod", str(src), "-o", str(out), "-q", "--method", method, "--save-settings",
                 str(saved), *extra]) == 0
    live = rlgdemod.Demodulator(fs=rec.fs, settings=str(saved))
    got = np.concatenate([live.process(c).zero_lag
                          for c in np.array_split(rec.counts, len(rec.counts) // 4)])
    np.testing.assert_array_equal(got, np.load(out)["zero_lag"])


# --------------------------------------------------------------------------------------------------
# kalman-iq's vibration modes travel too (iq_vibration_hz, iq_q_vibration: settings since issue 10)


def _vibration_record(seed=20, **extra):
    # bench/field_sweep.py's "30 p at 150 Hz" cell on the noise_mild gyro: tuning's mode search
    # takes a mode at 150 Hz
    return simulate("static", seconds=6.0, seed=seed, noise_injection=0.2, motion="sine",
                    amplitude_deg=5.0, freq_hz=1.0, **extra)


@pytest.mark.parametrize("vibration", [True, False])
def test_a_run_with_vibration_modes_replays_bit_for_bit_from_its_saved_settings(tmp_path,
                                                                               vibration):
    import json

    from rlgdemod.settings_file import SavedSettings, load_settings, save_settings

    rec = _vibration_record(**({"vibration_pulses": 30.0, "vibration_hz": [150.0]}
                               if vibration else {}))
    batch = rlgdemod.demodulate(rec.counts, fs=rec.fs)  # nothing configured by hand
    s = batch.settings[0]
    want = [150.0] if vibration else []
    assert s["iq_vibration_hz"] == want and s["iq_q_vibration"] == 0.003
    assert ("iq_vibration_hz" in s["tuning"]["chosen"]) == vibration  # tuning took the mode
    path = tmp_path / "run.json"
    save_settings(path, SavedSettings.from_run(batch.settings))
    kept = json.loads(path.read_text())["gyros"][0]["settings"]
    assert kept["iq_vibration_hz"] == want and kept["iq_q_vibration"] == 0.003
    again = rlgdemod.demodulate(rec.counts, fs=rec.fs, settings=load_settings(path))
    assert again.settings[0]["iq_vibration_hz"] == want
    for name in ("zero_lag", "fir", "stripped", "gains"):
        np.testing.assert_array_equal(getattr(again, name), getattr(batch, name), err_msg=name)
    # and in a stream of 4-sample chunks, as a real-time loop runs it
    live = rlgdemod.Demodulator(fs=rec.fs, settings=str(path))
    assert not live.needs_data
    got = np.concatenate([live.process(c).zero_lag
                          for c in np.array_split(rec.counts, len(rec.counts) // 4)])
    np.testing.assert_array_equal(got, batch.zero_lag)
    # the command line: --save-settings, then --settings, the same output
    src, out, saved = tmp_path / "rec.npz", tmp_path / "out.npz", tmp_path / "cli.json"
    np.savez(src, counts=rec.counts, fs=rec.fs)
    assert main(["demod", str(src), "-o", str(out), "-q", "--save-settings", str(saved)]) == 0
    out2 = tmp_path / "again.npz"
    assert main(["demod", str(src), "-o", str(out2), "-q", "--settings", str(saved)]) == 0
    np.testing.assert_array_equal(np.load(out2)["zero_lag"], np.load(out)["zero_lag"])
    np.testing.assert_array_equal(np.load(out)["zero_lag"], batch.zero_lag)


def test_a_settings_file_written_before_the_modes_were_settings_still_loads(tmp_path):
    import json

    from rlgdemod.settings_file import FORMAT_VERSION, SavedSettings, load_settings, save_settings

    rec = simulate("turntable", 5.0, seed=2)
    batch = rlgdemod.demodulate(rec.counts, fs=rec.fs)
    path = tmp_path / "run.json"
    save_settings(path, SavedSettings.from_run(batch.settings))
    data = json.loads(path.read_text())
    assert data["version"] == FORMAT_VERSION == 1  # the layout is the same: a setting more
    for g in data["gyros"]:
        del g["settings"]["iq_vibration_hz"], g["settings"]["iq_q_vibration"]
    path.write_text(json.dumps(data))
    old = rlgdemod.demodulate(rec.counts, fs=rec.fs, settings=load_settings(path))
    np.testing.assert_array_equal(old.zero_lag, batch.zero_lag)
    assert old.settings[0]["iq_vibration_hz"] == []
    # and a run's settings from before (an output's), without the two keys, are taken too
    runs = [{k: v for k, v in s.items() if k not in ("iq_vibration_hz", "iq_q_vibration")}
            for s in batch.settings]
    again = rlgdemod.demodulate(rec.counts, fs=rec.fs, settings=SavedSettings.from_run(runs))
    np.testing.assert_array_equal(again.zero_lag, batch.zero_lag)
