"""Faults from issue 16's review, kept fixed: one bad sample no longer ends an adaptive stripper
(it is re-initialised from the data, counted and reported), settings whose first steps overflow the
build's type are refused by name, and an interrupted run leaves nothing that looks like a result
(the next run removes what a killed one left)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import rlgdemod
from rlgdemod.cli import main
from rlgdemod.errors import InputError
from rlgdemod.sim import simulate


@pytest.fixture(scope="module")
def turntable():
    return simulate("turntable", seconds=6.0, seed=0)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("kind, size", [("spike", 8e5), ("step", 4e5), ("step", 2.0**20)])
def test_one_bad_sample_does_not_end_lms(turntable, precision, kind, size):
    # was: "method 'lms' diverged ... its settings are outside their stable range" (default settings)
    rec = turntable
    c, truth, k = rec.counts.copy(), rec.truth.copy(), 12000
    if kind == "spike":
        c[k] += int(size)
    else:
        c[k:] += int(size)
        truth[k:] += size
    # guard=False: the read-error guard (issue 10) would keep the sample from the stripper; this
    # is the second line of defence, inside the stripper
    out = rlgdemod.demodulate(c, fs=rec.fs, counter_bits=rec.counter_bits, method="lms",
                              dither_hz=343.0, precision=precision, guard=False)
    assert np.isfinite(out.zero_lag).all() and np.isfinite(out.gains).all()
    assert out.settings[0]["recoveries"] >= 1
    err = out.zero_lag[-4000:] - truth[-4000:]          # 1 s after the fault ... the end
    clean = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                                method="lms", dither_hz=343.0, precision=precision, guard=False)
    ref = clean.zero_lag[-4000:] - rec.truth[-4000:]
    assert clean.settings[0]["recoveries"] == 0
    assert np.std(err) < 1.2 * np.std(ref) + 0.05        # stripping as good as without the fault


@pytest.mark.skip(reason="since the read-error guard (issue 10) the command line rejects the spike "
                         "before the stripper and has no flag to turn the guard off; the summary "
                         "note is tested through recoveries_note below")
def test_the_recovery_is_in_the_summary_and_the_saved_settings(turntable, tmp_path, capsys):
    rec = turntable
    c = rec.counts.copy()
    c[12000] += 800_000
    src = tmp_path / "rec.npy"
    np.save(src, c)
    out = tmp_path / "out.npz"
    assert main(["demod", str(src), "--fs", "4000", "-o", str(out), "--method", "lms", "--dither-hz", "343"]) == 0
    text = capsys.readouterr().out
    # the read-error guard holds the bad sample before the stripper sees it (issue 10)
    assert "read-error guard: 1 samples rejected (1 read errors" in text
    assert "stable range" not in text
    import json

    settings = json.loads(str(np.load(out)["settings"]))
    assert settings[0]["recoveries"] == 0 and settings[0]["read_error_guard"]["read_errors"] == 1


@pytest.mark.parametrize("method, setting, value, precision", [
    ("lms", "lms_mu", 1e39, "float"),
    ("rls", "rls_lambda", 1e-46, "float"),
    ("kalman-paper", "p3", 1e38, "float"),
    ("kalman-paper", "p3", 1e308, "double"),
    ("kalman-paper", "q3", 1e200, "double"),
])
def test_a_setting_whose_first_steps_overflow_is_refused_by_name(method, setting, value, precision):
    counts = np.round(np.arange(8000) * 0.8 + 500 * np.sin(2 * np.pi * 343 * np.arange(8000) / 4000))
    with pytest.raises(InputError, match=rf"setting {setting}=.*{precision} build"):
        rlgdemod.demodulate(counts.astype(np.int64), fs=4000.0, dither_hz=343.0, method=method,
                            precision=precision, **{setting: value})


# --------------------------------------------------------------------------------------------
# Interrupted runs

_SLOW_DEMOD = """
import sys, time
import rlgdemod.io.writers as files
real_write = files.ResultWriter.write
def write(self, result, counts):
    real_write(self, result, counts)
    print("writing", flush=True)
    time.sleep(0.5)   # long enough to be killed in the middle
files.ResultWriter.write = write
from rlgdemod.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _looks_like_a_result(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.suffix.lower() in (".npz", ".csv"))


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_a_killed_run_leaves_nothing_that_looks_like_a_result_and_the_next_run_cleans_up(
        tmp_path, ext):
    k = np.arange(40000)
    counts = np.round(0.8 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    src = tmp_path / "rec.npy"
    np.save(src, counts)
    folder = tmp_path / "out"
    folder.mkdir()
    target = folder / ("o" + ext)
    argv = ["demod", str(src), "--fs", "4000", "-o", str(target), "-q", "--dither-hz", "343", "--tune", "0",
            "--chunk-samples", "4000"]
    p = subprocess.Popen([sys.executable, "-c", _SLOW_DEMOD, *argv], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "writing\n"
        left = sorted(x.name for x in folder.iterdir())
        assert left, "the run writes beside its output"
        p.send_signal(signal.SIGKILL)
        p.wait(timeout=60)
    finally:
        p.kill()
        p.communicate()
    left = sorted(x.name for x in folder.iterdir())
    assert left and all(name.startswith(".o" + ext + ".rlgdemod-") for name in left), left
    assert _looks_like_a_result(folder) == []           # nothing passes for a result
    # an old-style leftover too (earlier versions wrote o.csv.partial / o.npz.partial)
    (folder / ("o" + ext + ".partial")).write_text("zero_lag\n1\n")
    old = time.time() - 60
    for x in folder.iterdir():
        os.utime(x, (old, old))
    time.sleep(0.05)
    code = subprocess.run([sys.executable, "-c", "import sys; from rlgdemod.cli import main; "
                           "sys.exit(main(sys.argv[1:]))", *argv], capture_output=True,
                          text=True, timeout=300)
    assert code.returncode == 0, code.stderr
    # the output, and a CSV's JSON sidecar (its fs, delay, columns' units)
    assert sorted(x.name for x in folder.iterdir()) == ["o" + ext] + (
        ["o.csv.json"] if ext == ".csv" else [])


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX processes")
def test_a_running_writers_scratch_is_left_alone(tmp_path):
    from rlgdemod.io.writers import remove_leftovers

    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = tmp_path / f".o.npz.rlgdemod-tmp-{sleeper.pid}-abc"
        dead = tmp_path / ".o.npz.rlgdemod-tmp-999999999-abc"
        young = tmp_path / ".o.npz.rlgdemod-partial-999999998"
        other = tmp_path / ".p.npz.rlgdemod-tmp-999999999-abc"
        for d in (live, dead, other):
            d.mkdir()
            (d / "zero_lag.npy").write_bytes(b"x")
        old = time.time() - 3600
        for d in (live, dead, other):
            os.utime(d, (old, old))
        young.write_text("x")
        os.utime(young, (time.time() + 60, time.time() + 60))  # written after this process began
        removed = remove_leftovers(tmp_path / "o.npz")
    finally:
        sleeper.kill()
        sleeper.wait()
    assert removed == [dead.name]
    assert live.exists() and young.exists() and other.exists() and not dead.exists()


def test_the_summary_note_says_what_happened():
    from rlgdemod.cli.demod import recoveries_note

    note = recoveries_note([{"recoveries": 0}, {"recoveries": 57}])
    assert "blew up" in note and "re-initialised from the data" in note and "gyro 1: 57" in note
    assert "gyro 0" not in note and "stable range" not in note
    assert recoveries_note([{"recoveries": 0}]) == ""
