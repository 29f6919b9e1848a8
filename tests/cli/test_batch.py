"""rlgdemod batch: a fleet of recordings on Dask, each output demod's, bad files listed, resumable,
and a worker killed mid-task costs a retry only."""

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed", reason="dask[distributed] is not installed (pip install "
                    "'rlgdemod[dask]'): batch's Dask engine is not tested")

from conftest import dithered_record  # noqa: E402

import rlgdemod  # noqa: E402

from rlgdemod.cli import main  # noqa: E402
from rlgdemod.cli import batch as cli_batch  # noqa: E402

ARRAYS = ("zero_lag", "fir", "stripped", "gains", "counts")


@pytest.fixture(scope="module")
def cluster():
    """One LocalCluster of two worker processes for the module (it costs seconds to start)."""
    import logging

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as c, Client(c) as client:
        yield client


def _good(folder: Path, n: int, seconds: float = 3.0, prefix: str = "rec") -> list[Path]:
    paths = []
    for i in range(n):
        counts, _ = dithered_record(seconds=seconds, rate=0.05 * i, seed=i, start=1000 * i)
        p = folder / f"{prefix}{i:02d}.npy"
        np.save(p, counts)
        paths.append(p)
    return paths


def _bad(folder: Path) -> dict:
    (folder / "letters.csv").write_text("counts\n1\n2\nabc\n4\n")
    np.save(folder / "tiny.npy", np.arange(10))            # too short to find a dither in
    (folder / "cut.i16").write_bytes(b"\x01\x00\x02")        # half a sample
    np.save(folder / "notfinite.npy", np.array([1.0, np.nan] * 3000))
    return {"letters": "letters.csv", "tiny": "tiny.npy", "cut": "cut.i16",
            "notfinite": "notfinite.npy"}


def _rows(outdir: Path) -> dict:
    with open(outdir / "summary.csv", newline="") as fh:
        return {r["name"]: r for r in csv.DictReader(fh)}


def _assert_as_demod(path: Path, output: Path, tmp: Path) -> None:
    ref = tmp / f"ref-{path.stem}.npz"
    assert main(["demod", str(path), "--fs", "4000", "-o", str(ref), "-q"]) == 0
    a, b = np.load(ref), np.load(output)
    for k in ARRAYS:
        assert np.array_equal(a[k], b[k], equal_nan=True), (path, k)
    assert str(a["settings"]) == str(b["settings"])


def test_mixed_folder(cluster, tmp_path, capsys):
    src = tmp_path / "in"
    src.mkdir()
    good = _good(src, 3, seconds=5.0)
    bad = _bad(src)
    out = tmp_path / "out"
    rc = main(["batch", str(src), "--fs", "4000", "-o", str(out), "--scheduler", cluster.scheduler.address])
    assert rc == 1  # some failed
    err = capsys.readouterr().err
    rows = _rows(out)
    assert set(rows) == {p.stem for p in good} | set(bad)
    for p in good:
        r = rows[p.stem]
        assert r["status"] == "ok" and r["error"] == "" and r["attempts"] == "1"
        _assert_as_demod(p, out / f"{p.stem}.npz", tmp_path)
        assert float(r["dither_hz_found"]) == pytest.approx(343.0, abs=0.1)
        assert float(r["residual_dither_db"]) < -40
        assert json.loads((out / f"{p.stem}.metrics.json").read_text())["status"] == "ok"
    for name, fname in bad.items():
        r = rows[name]
        assert r["status"] == "failed" and fname in r["error"] and "\n" not in r["error"], r
        assert not (out / f"{name}.npz").exists()
        assert f"failed: {src / fname}" in err
    assert "is not a number" in rows["letters"]["error"]
    assert "truncated" in rows["cut"]["error"]
    # the static records: Allan deviation and ARW read; the summary opens in pandas as it is
    assert rows["rec00"]["static"] == "True" and float(rows["rec00"]["zero_lag_arw_deg_per_sqrt_h"]) > 0
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(out / "summary.csv")
    assert len(frame) == len(rows) and list(frame["name"]) == sorted(rows)
    page = (out / "summary.html").read_text()
    assert page.count("<tr") == len(rows) + 1 and "data:image/png;base64" in page


def test_resume_after_a_killed_batch_redoes_only_the_missing(cluster, tmp_path):
    src = tmp_path / "in"
    src.mkdir()
    good = _good(src, 8, seconds=4.0)
    out = tmp_path / "out"
    # the child imports the very package under test: in CI that is the installed one, whose
    # compiled core src/ does not hold (a child on src/ died at once and nothing was ever done)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(Path(rlgdemod.__file__).resolve().parents[1]), os.environ.get("PYTHONPATH", "")])}
    errors = tmp_path / "stderr.txt"
    # its own LocalCluster of two worker processes, in its own process group: killed whole
    with open(errors, "wb") as stderr:
        proc = subprocess.Popen([sys.executable, "-m", "rlgdemod", "batch", str(src), "--fs", "4000", "-o",
                                 str(out), "--workers", "2", "-q"], env=env, start_new_session=True,
                                stdout=subprocess.DEVNULL, stderr=stderr)
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if any(json.loads(p.read_text()).get("status") == "ok"
                   for p in out.glob("*.metrics.json")):  # written atomically: whole or absent
                break
            time.sleep(0.02)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    # done = a record that says ok (a task writes its record at its start too, to count attempts)
    done_before = {p.name: p.stat().st_mtime_ns for p in out.glob("*.metrics.json")
                   if json.loads(p.read_text()).get("status") == "ok"}
    assert done_before, f"no file was done before the kill; the batch said: {errors.read_text()[-2000:]}"
    assert len(done_before) < len(good), "the kill came after every file was done"
    rc = main(["batch", str(src), "--fs", "4000", "-o", str(out), "--scheduler", cluster.scheduler.address, "-q"])
    assert rc == 0
    rows = _rows(out)
    for name, mtime in done_before.items():  # not redone
        assert (out / name).stat().st_mtime_ns == mtime
    assert sum(r.get("resumed") == "True" for r in rows.values()) == len(done_before)
    for p in good:
        assert rows[p.stem]["status"] == "ok"
        _assert_as_demod(p, out / f"{p.stem}.npz", tmp_path)
    leftovers = [p.name for p in out.iterdir() if p.name.endswith(".partial") or "tmp" in p.name]
    assert leftovers == []
    # --force redoes them all
    assert main(["batch", str(src), "--fs", "4000", "-o", str(out), "--scheduler", cluster.scheduler.address,
                 "-q", "--force"]) == 0
    assert not any(r.get("resumed") == "True" for r in _rows(out).values())


def test_a_worker_killed_mid_task_costs_a_retry(cluster, tmp_path, capsys):
    src = tmp_path / "in"
    src.mkdir()
    good = _good(src, 4, seconds=40.0)
    out = tmp_path / "out"
    pids = cluster.run(os.getpid)  # worker address -> its process
    killed = {}

    def kill_one_busy_worker():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            # running for sure: its attempt counted and its record not yet written
            started = [p.stem for p in good
                       if (out / ".rlgdemod-batch" / f"{p.stem}.attempts").exists()
                       and not (out / f"{p.stem}.metrics.json").exists()]
            for addr, keys in cluster.processing().items():
                busy = [k for k in keys if "rlgdemod-batch" in str(k)]
                # ... on this worker (a task's key ends with its file's name): a worker holding
                # only tasks not yet begun would cost no attempt when killed
                mine = [k for k in busy if any(str(k).endswith(f"-{name}") for name in started)]
                if mine and addr in pids:
                    os.kill(pids[addr], signal.SIGKILL)
                    killed[addr] = busy
                    return
            time.sleep(0.02)

    t = threading.Thread(target=kill_one_busy_worker)
    t.start()
    rc = main(["batch", str(src), "--fs", "4000", "-o", str(out), "--scheduler", cluster.scheduler.address])
    t.join()
    assert killed, "no worker was caught busy"
    assert rc == 0
    rows = _rows(out)
    retried = [r for r in rows.values() if int(r["attempts"]) > 1]
    assert retried, rows
    assert "retried:" in capsys.readouterr().err
    for p in good:
        assert rows[p.stem]["status"] == "ok"
        _assert_as_demod(p, out / f"{p.stem}.npz", tmp_path)
    assert not [p for p in out.iterdir() if p.name.endswith(".partial") or "tmp" in p.name]
    cluster.wait_for_workers(2, timeout=60)  # the nanny restarted it


def test_without_dask_or_matplotlib_it_says_so(tmp_path, monkeypatch, capsys):
    from rlgdemod.cli import cluster as cli_cluster

    src = tmp_path / "in"
    src.mkdir()
    good = _good(src, 2)
    monkeypatch.setattr(cli_cluster, "have_dask", lambda: False)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib fails
    out = tmp_path / "out"
    assert main(["batch", str(src / "*.npy"), "--fs", "4000", "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "dask is not installed" in err and "one file at a time" in err
    assert "matplotlib is not installed" in (out / "summary.html").read_text()
    for p in good:
        _assert_as_demod(p, out / f"{p.stem}.npz", tmp_path)


def test_names_and_inputs(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for d in ("a", "b"):
        np.save(tmp_path / d / "rec.npy", np.zeros(3))
    (tmp_path / "a" / "notes.txt").write_text("x")
    paths = cli_batch.expand_inputs([str(tmp_path / "a"), str(tmp_path / "b" / "*.npy"),
                                     str(tmp_path / "a" / "rec.npy")], tmp_path / "out", False)
    assert [p.parent.name for p in paths] == ["a", "b"]  # each once, .txt not an input
    assert cli_batch.job_names(paths) == ["a__rec.npy", "b__rec.npy"]


def _records_to_plot() -> list[dict]:
    return [{"status": "ok", "seconds": 0.1 * i, "dither_hz_found": 343.0 + i,
             "residual_dither_db": None} for i in range(5)] + [{"status": "failed"}]


def test_the_summary_plots_drawn_on_the_cluster_are_those_drawn_here(cluster):
    pytest.importorskip("matplotlib")
    here, note = cli_batch.draw_figures(_records_to_plot())
    there, note_there = cli_batch.draw_figures(_records_to_plot(), cluster)
    assert note is None and note_there is None
    assert len(here) == 2 and there == here  # a plot per column with numbers, the same bytes


def test_the_summary_plots_are_drawn_here_when_the_cluster_cannot():
    pytest.importorskip("matplotlib")

    class Lost:  # a client whose tasks fail (a worker lost, no matplotlib there)
        def map(self, *a, **k):
            raise RuntimeError("lost")

    imgs, note = cli_batch.draw_figures(_records_to_plot(), Lost())
    assert note is None and imgs == cli_batch.draw_figures(_records_to_plot())[0]
