"""The fleet's per-file work without Dask: one process alone, then two processes at once, each
doing its share of the same files (``demod`` then the batch's metrics, as a batch task does), their
CPU seconds side by side. If two cost more CPU than one for the same files, the cause is the
machine (two busy processes sharing it), not Dask's workers.

    python bench/fleet_pair.py                     # 8 records of 60 s, 3 alternating pairs
    python bench/fleet_pair.py --files 4 --seconds 10 --repeats 1

Each process imports and warms up (``rlgdemod.cli.cluster.warm_up``) before the clock, with the
allocator environment of rlgdemod's workers (``WORKER_MALLOC_ENVIRON``) and BLAS single-threaded;
then the processes start together (a line on their stdin). Memory is primed before each run
(``bench_scale.prime_memory``).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_scale  # noqa: E402

from rlgdemod.cli.cluster import WORKER_MALLOC_ENVIRON  # noqa: E402

_CHILD = r'''
import os, resource, sys, time
from rlgdemod.cli import main as cli_main
from rlgdemod.cli.batch import file_metrics
from rlgdemod.cli.cluster import warm_up
warm_up()
out_dir, files = sys.argv[1], sys.argv[2:]
print("ready", flush=True)
sys.stdin.readline()
r0, t = resource.getrusage(resource.RUSAGE_SELF), time.perf_counter()
for k, f in enumerate(files):
    out = os.path.join(out_dir, f"{os.getpid()}-{k}.npz")
    cli_main(["demod", f, "--fs", "4000", "-o", out, "-q"])
    file_metrics(out)
r1 = resource.getrusage(resource.RUSAGE_SELF)
print(r1.ru_utime - r0.ru_utime, r1.ru_stime - r0.ru_stime, time.perf_counter() - t,
      r1.ru_minflt - r0.ru_minflt, flush=True)
'''


def run(groups: list[list[str]], out_dir: str) -> list[tuple[float, ...]]:
    env = {**os.environ, **WORKER_MALLOC_ENVIRON, "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    procs = [subprocess.Popen([sys.executable, "-c", _CHILD, out_dir, *g], env=env, text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE) for g in groups]
    for p in procs:
        if p.stdout.readline().strip() != "ready":
            sys.exit("a child process failed to start")
    bench_scale.prime_memory(bench_scale.PRIME_MB)
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    out = [tuple(float(v) for v in p.stdout.readline().split()) for p in procs]
    for p in procs:
        p.wait()
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--files", type=int, default=8)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--prime-mb", type=int, default=bench_scale.PRIME_MB,
                    help="MB touched and freed before each timed run (bench_scale.prime_memory)")
    args = ap.parse_args()
    bench_scale.PRIME_MB = args.prime_mb
    with tempfile.TemporaryDirectory(prefix="rlgdemod-fleet-pair-") as tmp:
        files = []
        for i in range(args.files):
            files.append(os.path.join(tmp, f"rec{i:03d}.npy"))
            np.save(files[-1], bench_scale.record(args.seconds, i))
        for _ in range(args.repeats):
            load = os.getloadavg()[0]
            (one,) = run([files], tmp)
            two = run([files[0::2], files[1::2]], tmp)
            print(f"load {load:4.1f}: one process, {args.files} files: CPU {one[0] + one[1]:.2f} s "
                  f"(user {one[0]:.2f}, sys {one[1]:.2f}), wall {one[2]:.2f} s;  two at once, "
                  f"{args.files // 2} each: CPU {sum(r[0] + r[1] for r in two):.2f} s (user "
                  f"{sum(r[0] for r in two):.2f}, sys {sum(r[1] for r in two):.2f}), wall "
                  f"{max(r[2] for r in two):.2f} s: {sum(r[0] + r[1] for r in two) / (one[0] + one[1]):.2f} "
                  f"times the CPU", flush=True)


if __name__ == "__main__":
    main()
