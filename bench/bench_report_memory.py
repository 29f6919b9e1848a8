"""Peak resident memory and wall time of ``rlgdemod report`` against the record's length: its growth
curve, optionally beside a baseline's (another checkout's code) in the same run.

    python bench/bench_report_memory.py [--minutes 10,30,60,120] [--scenario slow_tracking]
        [--baseline-src /path/to/old/src --baseline-core-dir /path/to/old/build/csrc
         --baseline-max-minutes 30] [--method kalman-iq]

For each length, simulates a record (4 kHz, seed 1) into ``counts.npy`` and ``truth.npy`` (in a
child process, so that the simulator's memory is not the report's), then runs
``python -m rlgdemod report counts.npy --truth truth.npy --fs 4000 -o DIR -q`` as a child process
and reads that child's own peak RSS, CPU time (user + system; ``os.wait4``) and wall time; with
``--baseline-src``, the same
command with that source tree on PYTHONPATH (for lengths up to ``--baseline-max-minutes``: an
in-memory report of hours needs GBs). Prints MB, s and s per hour of record per length, and the
slope of RSS against length (bytes per sample) and the marginal time between the two longest. Wall time is
whatever the machine gives (other jobs count); RSS is not noisy. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

FS_HZ = 4000.0

_SIMULATE = """
import sys, numpy as np
from rlgdemod.sim.simulator import simulate
rec = simulate(sys.argv[1], seconds=float(sys.argv[2]), seed=1)
np.save(sys.argv[3] + "/counts.npy", rec.counts)
np.save(sys.argv[3] + "/truth.npy", rec.truth)
"""


def run_child(cmd: list[str], env: dict) -> tuple[float, float, int, float]:
    """(wall s, peak RSS MB, exit status, CPU s: user + system) of one child process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode(errors="replace").strip()
    proc.stderr.close()
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        print(f"  {' '.join(cmd[:4])}...: exit {proc.returncode}: {err[-300:]}", file=sys.stderr)
    return wall, usage.ru_maxrss / 1024.0, proc.returncode, usage.ru_utime + usage.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", default="10,30,60,120", help="record lengths, comma list")
    ap.add_argument("--scenario", default="slow_tracking")
    ap.add_argument("--method", default=None, help="--method for the report (default: its own)")
    ap.add_argument("--baseline-src", default=None, help="a src/ folder of the code to compare")
    ap.add_argument("--baseline-core-dir", default=None,
                    help="RLGDEMOD_CORE_DIR for the baseline (its own compiled core; default: "
                         "this environment's)")
    ap.add_argument("--baseline-max-minutes", type=float, default=30.0)
    ap.add_argument("--tmp", default=None, help="folder for the records (default: system temp)")
    args = ap.parse_args()

    here = Path(__file__).resolve().parents[1] / "src"
    env_new = dict(os.environ, PYTHONPATH=str(here))
    env_old = None if args.baseline_src is None else dict(os.environ,
                                                          PYTHONPATH=args.baseline_src)
    if env_old is not None and args.baseline_core_dir is not None:
        env_old["RLGDEMOD_CORE_DIR"] = args.baseline_core_dir
    minutes = [float(m) for m in args.minutes.split(",")]
    extra = [] if args.method is None else ["--method", args.method]
    print(f"rlgdemod report growth curve: scenario {args.scenario}, {FS_HZ:g} Hz, seed 1; "
          f"input counts.npy + --truth truth.npy; python {sys.version.split()[0]}")
    head = (f"{'minutes':>7} {'samples':>10} {'RSS, MB':>8} {'wall, s':>8} {'s/h':>6} "
            f"{'cpu, s':>7} {'cpu s/h':>7}")
    if env_old is not None:
        head += (f" | {'base RSS':>8} {'base s':>7} {'base s/h':>8} {'time x base':>11} "
                 f"{'base cpu':>8} {'cpu s/h':>7} {'cpu x base':>10}")
    print(head)
    rows, times = [], []
    for m in minutes:
        with tempfile.TemporaryDirectory(dir=args.tmp) as tmp:
            subprocess.run([sys.executable, "-c", _SIMULATE, args.scenario, str(60.0 * m), tmp],
                           env=env_new, check=True)
            n = int(60.0 * m * FS_HZ)
            cmd = [sys.executable, "-m", "rlgdemod", "report", f"{tmp}/counts.npy", "--truth",
                   f"{tmp}/truth.npy", "--fs", str(FS_HZ), "-q", *extra]
            wall, rss, _, cpu = run_child(cmd + ["-o", f"{tmp}/new"], env_new)
            hours = m / 60.0
            line = (f"{m:7g} {n:10d} {rss:8.0f} {wall:8.1f} {wall / hours:6.1f} {cpu:7.1f} "
                    f"{cpu / hours:7.1f}")
            if env_old is not None and m <= args.baseline_max_minutes:
                w0, r0, _, c0 = run_child(cmd + ["-o", f"{tmp}/old"], env_old)
                line += (f" | {r0:8.0f} {w0:7.1f} {w0 / hours:8.1f} {wall / w0:11.2f} "
                         f"{c0:8.1f} {c0 / hours:7.1f} {cpu / c0:10.2f}")
            print(line, flush=True)
            rows.append((n, rss))
            times.append(wall)
    if len(rows) > 1:
        # between the two longest: beyond the first CONFIGURE_MAX_SAMPLES (35 min at 4 kHz), the
        # configuring chunk, which grows with the record up to there
        (n0, r0), (n1, r1) = rows[-2], rows[-1]
        print(f"RSS slope from {n0} to {n1} samples: {(r1 - r0) * 2 ** 20 / (n1 - n0):+.2f} "
              f"bytes per sample (24 h at {FS_HZ:g} Hz extrapolated: "
              f"{r1 + (r1 - r0) * (86400 * FS_HZ - n1) / (n1 - n0):.0f} MB); marginal time "
              f"{(times[-1] - times[-2]) / ((n1 - n0) / FS_HZ / 3600):.1f} s per hour of record")


if __name__ == "__main__":
    main()
