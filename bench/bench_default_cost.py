"""The default's whole cost (detection, tuning, demodulation) against an older tree, in one run.

    python bench/bench_default_cost.py [--baseline 1e753dd] [--seconds 60] [--rounds 4]
                                       [--repeat 7] [--instructions]
    python bench/bench_default_cost.py --baseline-tree DIR [--baseline-core DIR] ...

Issue 10 asks that the default cost at most 1.5 times what it cost before its work (commit
``1e753dd``, the default ``--baseline``). This builds that commit's C core in a git worktree (in a
temporary directory, removed afterwards; ``--baseline-tree`` takes a checkout already there, and
``--baseline-core`` its built core, the directory of ``librlgdemod_core.so``), then times
``rlgdemod.demodulate(counts, fs=4000.0)`` on ``bench_common.synthetic_record`` (a 500-pulse dither
at 343 Hz on a steady rate, ``--seconds`` long, nothing configured: the dither found and the noise
tuned on the record, as a user calls it) in both trees, each in its own Python process, the two
alternated ``--rounds`` times. Each process prints the best and the median of ``--repeat`` calls,
wall clock and CPU time (``time.process_time``, all threads); OpenBLAS runs on one thread in both
(its idle threads spin, which CPU time would count). The ratio column is this tree's time over
the baseline's: the issue's limit is 1.5. The machine's speed swings within seconds, which the
alternation spreads over both trees; read the best-against-best line. ``--instructions`` also counts
the instructions of one call in each tree with callgrind (one call and three in the same process,
the difference halved: the imports and the first call's set-up cancel), which do not depend on the
load (minutes: Python under valgrind). Nothing here is asserted.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: the tree before issue 10's work (its first commit's parent)
ISSUE_10_BASELINE = "1e753dd"

#: what each process runs: N calls, then its figures on one line
CHILD = """
import sys, time
sys.path.insert(0, {bench!r})
import numpy as np
from bench_common import synthetic_record
import rlgdemod
counts, _ = synthetic_record({n})
for _ in range(2):
    rlgdemod.demodulate(counts, fs=4000.0)
wall, cpu = [], []
for _ in range({repeat}):
    t0, c0 = time.perf_counter(), time.process_time()
    rlgdemod.demodulate(counts, fs=4000.0)
    wall.append(time.perf_counter() - t0)
    cpu.append(time.process_time() - c0)
print("FIGURES", min(wall), float(np.median(wall)), min(cpu), float(np.median(cpu)))
"""

#: the same record, ``sys.argv[1]`` calls, for callgrind
CALLS = """
import sys
sys.path.insert(0, {bench!r})
from bench_common import synthetic_record
import rlgdemod
counts, _ = synthetic_record({n})
for _ in range(int(sys.argv[1])):
    rlgdemod.demodulate(counts, fs=4000.0)
"""


def tree_env(src: Path | None, core: Path | None) -> dict:
    """The environment of a child that imports the package from ``src`` with the core in
    ``core`` (None: this process's own, as it is)."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    if src is not None:
        env["PYTHONPATH"] = str(src)
    if core is not None:
        env["RLGDEMOD_CORE_DIR"] = str(core)
    return env


def build_baseline(commit: str, where: Path) -> tuple[Path, Path]:
    """A worktree of ``commit`` in ``where`` with its C core built (Release, the Python library):
    ``(its src directory, its core directory)``."""
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-f", str(where),
                    commit], check=True, capture_output=True, text=True)
    build = where / "build-bench"
    subprocess.run(["cmake", "-S", str(where), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                    "-DRLGD_PYTHON=ON"], check=True, capture_output=True, text=True)
    subprocess.run(["cmake", "--build", str(build), "-j", str(os.cpu_count() or 1)], check=True,
                   capture_output=True, text=True)
    core = next((p.parent for p in build.rglob("librlgdemod_core.*") if p.suffix in
                 (".so", ".dylib", ".dll")), None)
    if core is None:
        raise SystemExit(f"bench_default_cost.py: {commit}'s build in {build} made no "
                         f"librlgdemod_core")
    return where / "src", core


def add_baseline_arguments(ap: argparse.ArgumentParser) -> None:
    """The options naming the baseline (this script's and bench/accuracy_vs_baseline.py's)."""
    ap.add_argument("--baseline", default=ISSUE_10_BASELINE, help="a commit of this repository")
    ap.add_argument("--baseline-tree", type=Path,
                    help="a checkout already there (its src/ is used)")
    ap.add_argument("--baseline-core", type=Path,
                    help="the baseline's built core (the directory of librlgdemod_core)")


@contextlib.contextmanager
def baseline(args: argparse.Namespace, ap: argparse.ArgumentParser):
    """``(tree, core directory, label)`` of the baseline :func:`add_baseline_arguments` named:
    ``--baseline-tree`` as given, or ``--baseline`` built in a temporary worktree
    (:func:`build_baseline`), removed when the block ends."""
    if args.baseline_tree is not None:
        if args.baseline_core is None:
            ap.error("--baseline-tree needs --baseline-core (the directory of its built "
                     "librlgdemod_core)")
        yield args.baseline_tree, args.baseline_core, str(args.baseline_tree)
        return
    tmp = Path(tempfile.mkdtemp(prefix="rlgd-baseline-"))
    try:
        print(f"building {args.baseline} in {tmp / 'tree'} ...", flush=True)
        _, core = build_baseline(args.baseline, tmp / "tree")
        yield tmp / "tree", core, args.baseline
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                        str(tmp / "tree")], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)


def figures(env: dict, n: int, repeat: int) -> tuple[float, float, float, float]:
    """(best wall, median wall, best CPU, median CPU) of one call, s, in a child process."""
    code = CHILD.format(bench=str(ROOT / "bench"), n=n, repeat=repeat)
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          cwd=tempfile.gettempdir())
    line = next((ln for ln in proc.stdout.splitlines() if ln.startswith("FIGURES")), None)
    if proc.returncode != 0 or line is None:
        raise SystemExit(f"bench_default_cost.py: a child failed: {proc.stderr.strip()[-400:]}")
    return tuple(float(v) for v in line.split()[1:])


def instructions(env: dict, n: int) -> float:
    """Instructions of one call (callgrind: three calls less one, halved)."""
    code = CALLS.format(bench=str(ROOT / "bench"), n=n)
    total = []
    with tempfile.TemporaryDirectory() as tmp:
        for calls in (1, 3):
            proc = subprocess.run(["valgrind", "--tool=callgrind",
                                   f"--callgrind-out-file={tmp}/cg.{calls}", sys.executable, "-c",
                                   code, str(calls)], env=env, capture_output=True, text=True,
                                  cwd=tmp)
            m = re.search(r"Collected\s*:\s*(\d+)", proc.stderr)
            if proc.returncode != 0 or m is None:
                raise SystemExit(f"bench_default_cost.py: callgrind failed: "
                                 f"{proc.stderr.strip()[-400:]}")
            total.append(int(m.group(1)))
    return (total[1] - total[0]) / 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_baseline_arguments(ap)
    ap.add_argument("--seconds", type=float, default=60.0, help="record length, s at 4 kHz")
    ap.add_argument("--rounds", type=int, default=4, help="alternations of the two trees")
    ap.add_argument("--repeat", type=int, default=7, help="calls a process times")
    ap.add_argument("--instructions", action="store_true", help="also count them (callgrind)")
    args = ap.parse_args()
    n = int(round(args.seconds * 4000.0))
    with baseline(args, ap) as (tree, core, label):
        trees = [("this tree", tree_env(None, None)),
                 (f"baseline {label}", tree_env(tree / "src", core))]
        print(f"demodulate(counts, fs=4000.0), nothing configured, on {n} samples "
              f"({args.seconds:g} s, bench_common.synthetic_record); best and median of "
              f"{args.repeat} calls a process, ms; load average "
              f"{os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
        print(f"{'round':>5}  {'tree':<24}{'wall best':>10}{'median':>9}{'cpu best':>10}"
              f"{'median':>9}{'samples/s (best)':>18}")
        best = {name: [float("inf")] * 4 for name, _ in trees}
        for r in range(1, args.rounds + 1):
            for name, env in trees:
                f = figures(env, n, args.repeat)
                best[name] = [min(a, b) for a, b in zip(best[name], f)]
                print(f"{r:>5}  {name:<24}{f[0] * 1e3:>10.1f}{f[1] * 1e3:>9.1f}"
                      f"{f[2] * 1e3:>10.1f}{f[3] * 1e3:>9.1f}{n / f[0]:>18,.0f}", flush=True)
        mine, base = best[trees[0][0]], best[trees[1][0]]
        print(f"this tree / baseline, best against best over the rounds: wall "
              f"{mine[0] / base[0]:.2f}x, CPU {mine[2] / base[2]:.2f}x (issue 10's limit: 1.5x)")
        if args.instructions:
            counts = [instructions(env, n) for _, env in trees]
            print(f"instructions a call (callgrind): this tree {counts[0] / 1e6:.1f} M, baseline "
                  f"{counts[1] / 1e6:.1f} M: {counts[0] / counts[1]:.2f}x")

if __name__ == "__main__":
    main()
