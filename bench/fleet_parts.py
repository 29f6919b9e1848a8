"""Where the fleet's CPU goes, task by task, on 1 worker and on N: ``rlgdemod batch`` as
``bench/bench_scale.py`` runs it (the same records, clusters and command), with every file's
task timed inside the worker.

    python bench/fleet_parts.py                    # 8 records of 60 s, 1 worker then 2
    python bench/fleet_parts.py --fleet-files 4 --fleet-seconds 10

Per task (``rlgdemod.cli.batch.process_file``, wrapped on the workers with ``client.run``): its
start and end on the wall clock (relative to the batch's start in this process), its thread CPU
split user / sys (``getrusage(RUSAGE_THREAD)``) and its page faults (minor, major), and the same
for its two parts, the demodulation with its writer (``demod``'s code path) and the metrics. Then
per run: the workers' CPU outside the tasks (Dask's own, the summary's plots), this process's CPU
(the client: submitting, the summary), when the last file ended and when the batch returned (the
summary on the critical path), and how the files fell on the workers (balance, stragglers). The
CPU seconds are what a shared machine disturbs least: compare the two runs' sums.
"""

from __future__ import annotations

import argparse
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy: as in Dask's workers

import resource  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from rlgdemod.cli import main as cli_main  # noqa: E402
from rlgdemod.cli.cluster import warm_up  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_scale  # noqa: E402

_FIELDS = ("user", "sys", "minflt", "majflt")


def _thread_usage() -> dict[str, float]:
    r = resource.getrusage(resource.RUSAGE_THREAD)
    return {"user": r.ru_utime, "sys": r.ru_stime, "minflt": r.ru_minflt, "majflt": r.ru_majflt}


def _diff(a: dict, b: dict) -> dict:
    return {k: b[k] - a[k] for k in _FIELDS}


def _install() -> None:
    """On a worker: wrap the batch's task and its two parts; the records go to ``_bench_log``."""
    from rlgdemod.cli import batch

    if getattr(batch, "_bench_log", None) is not None:
        return
    batch._bench_log = []
    parts: dict[str, dict] = {}

    def wrap(name, label):
        orig = getattr(batch, name)

        def timed(*a, **k):
            u0 = _thread_usage()
            try:
                return orig(*a, **k)
            finally:
                d = _diff(u0, _thread_usage())
                acc = parts.setdefault(label, dict.fromkeys(_FIELDS, 0.0))
                for f in _FIELDS:
                    acc[f] += d[f]
        return timed

    batch.demod_run = wrap("demod_run", "demod")
    batch.file_metrics = wrap("file_metrics", "metrics")
    orig_task = batch.process_file

    def task(options, job):
        parts.clear()
        t0, u0 = time.time(), _thread_usage()
        try:
            return orig_task(options, job)
        finally:
            batch._bench_log.append({"name": job["name"], "pid": os.getpid(), "start": t0,
                                     "end": time.time(), **_diff(u0, _thread_usage()),
                                     "parts": {k: dict(v) for k, v in parts.items()}})
    batch.process_file = task
    orig_png = batch.histogram_png

    def png(*a, **k):
        t0, c0 = time.time(), time.thread_time()
        try:
            return orig_png(*a, **k)
        finally:
            batch._bench_log.append({"plot": a[0], "pid": os.getpid(), "start": t0,
                                     "end": time.time(), "cpu": time.thread_time() - c0})
    batch.histogram_png = png


def _collect() -> tuple[list, float]:
    from rlgdemod.cli import batch

    log, batch._bench_log[:] = list(batch._bench_log), []
    return log, sum(os.times()[:2])


def _timed_here(name: str, log: dict) -> None:
    """In this process: the wall clock of the batch's summary steps."""
    from rlgdemod.cli import batch

    orig = getattr(batch, name)
    orig = getattr(orig, "_unwrapped", orig)

    def timed(*a, **k):
        t0 = time.time()
        try:
            return orig(*a, **k)
        finally:
            log[name] = (t0, time.time())
    timed._unwrapped = orig
    setattr(batch, name, timed)


def run_fleet(folder: Path, workers: int):
    c, client, _, _ = bench_scale.cluster(workers)
    here_log: dict = {}
    for name in ("draw_figures", "write_summary"):
        _timed_here(name, here_log)
    try:
        client.run(_install)
        bench_scale.prime_memory(bench_scale.PRIME_MB)  # both runs from the same memory state
        w0 = client.run(_collect)
        c0 = sum(os.times()[:2])
        t0 = time.time()
        rc = cli_main(["batch", str(folder / "fleet"), "--fs", "4000", "-o",
                       str(folder / f"out{workers}"), "--scheduler", c.scheduler_address,
                       "--force", "-q"])
        t1 = time.time()
        here = sum(os.times()[:2]) - c0
        w1 = client.run(_collect)
    finally:
        client.close()
        c.close()
    if rc != 0:
        sys.exit(f"batch failed with status {rc}")
    log = [t for v, _ in w1.values() for t in v]
    tasks = sorted((t for t in log if "name" in t), key=lambda t: t["start"])
    plots = sorted((t for t in log if "plot" in t), key=lambda t: t["start"])
    worker_cpu = sum(w1[k][1] - w0[k][1] for k in w1)
    return t0, t1, here, worker_cpu, tasks, plots, here_log


def report(workers: int, t0, t1, here, worker_cpu, tasks, plots, here_log) -> None:
    pids = sorted({t["pid"] for t in tasks})
    print(f"{workers} worker(s): wall {t1 - t0:.2f} s; CPU here {here:.2f} s, workers "
          f"{worker_cpu:.2f} s")
    print("   file      worker  start    end   wall | user   sys  minflt majflt | demod u/s  "
          "metrics u/s")
    for t in tasks:
        d, m = t["parts"].get("demod", {}), t["parts"].get("metrics", {})
        print(f"   {t['name']:<9} {pids.index(t['pid'])}  {t['start'] - t0:6.2f} {t['end'] - t0:6.2f} "
              f"{t['end'] - t['start']:5.2f} | {t['user']:.3f} {t['sys']:.3f} {t['minflt']:7.0f} "
              f"{t['majflt']:4.0f} | {d.get('user', 0):.3f}/{d.get('sys', 0):.3f}  "
              f"{m.get('user', 0):.3f}/{m.get('sys', 0):.3f}")
    cpu = sum(t["user"] + t["sys"] for t in tasks)
    tot = {f: sum(t[f] for t in tasks) for f in _FIELDS}
    parts = {p: {f: sum(t["parts"].get(p, {}).get(f, 0) for t in tasks) for f in _FIELDS}
             for p in ("demod", "metrics")}
    print(f"   tasks: CPU {cpu:.2f} s (user {tot['user']:.2f}, sys {tot['sys']:.2f}), "
          f"{tot['minflt']:.0f} minor faults; demod {parts['demod']['user']:.2f}/"
          f"{parts['demod']['sys']:.2f} s, metrics {parts['metrics']['user']:.2f}/"
          f"{parts['metrics']['sys']:.2f} s; the rest of the workers' CPU (Dask's, the plots) "
          f"{worker_cpu - cpu:.2f} s")
    first, last = min(t["start"] for t in tasks), max(t["end"] for t in tasks)
    per = {p: [t for t in tasks if t["pid"] == p] for p in pids}
    print(f"   first task started {first - t0:.2f} s after the batch, the last ended at "
          f"{last - t0:.2f} s, the batch returned {t1 - last:.2f} s later (summary, plots); "
          + ", ".join(f"worker {i}: {len(v)} files, busy {sum(t['end'] - t['start'] for t in v):.2f} s"
                      for i, v in enumerate(per.values())))
    print(f"   the summary: draw_figures {here_log['draw_figures'][0] - t0:.2f} .. "
          f"{here_log['draw_figures'][1] - t0:.2f} s, its {len(plots)} plots on the workers "
          + ", ".join(f"{t['start'] - t0:.2f}+{t['end'] - t['start']:.2f} (CPU {t['cpu']:.2f}, "
                      f"worker {pids.index(t['pid']) if t['pid'] in pids else '?'})"
                      for t in plots)
          + f"; write_summary {here_log['write_summary'][0] - t0:.2f} .. "
          f"{here_log['write_summary'][1] - t0:.2f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleet-files", type=int, default=8)
    ap.add_argument("--fleet-seconds", type=float, default=60.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--prime-mb", type=int, default=bench_scale.PRIME_MB,
                    help="MB touched and freed before each timed run (bench_scale.prime_memory)")
    args = ap.parse_args()
    bench_scale.PRIME_MB = args.prime_mb
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start")
    with tempfile.TemporaryDirectory(prefix="rlgdemod-fleet-parts-") as tmp:
        tmp = Path(tmp)
        (tmp / "fleet").mkdir()
        for i in range(args.fleet_files):
            np.save(tmp / "fleet" / f"rec{i:03d}.npy",
                    bench_scale.record(args.fleet_seconds, i))
        warm_up()
        for n in (1, args.workers):
            report(n, *run_fleet(tmp, n))
    print(f"load average {os.getloadavg()[0]:.2f} at the end (a shared machine: compare CPU "
          f"seconds)")


if __name__ == "__main__":
    main()
