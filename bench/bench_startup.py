"""Start-up time: ``import rlgdemod`` and ``rlgdemod --help`` beside the interpreter and numpy alone.

    python bench/bench_startup.py [--repeat 7]

Each row runs a fresh interpreter --repeat times and prints the median and the best wall time and
the median CPU time (user + system of the child: less sensitive to a shared machine's load than
the wall clock). ``import scipy.signal`` is the cost rlgdemod no longer pays at start-up
(rlgdemod._lazy). The load average is printed first. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

ROWS = [
    ("python -c pass", "pass"),
    ("import numpy", "import numpy"),
    ("import scipy.signal (not paid any more)", "import scipy.signal"),
    ("import rlgdemod", "import rlgdemod"),
    ("rlgdemod --help", "import sys; sys.argv = ['rlgdemod', '--help']\n"
                        "from rlgdemod.cli import main\nmain()"),
    ("rlgdemod demod --help", "import sys; sys.argv = ['rlgdemod', 'demod', '--help']\n"
                              "from rlgdemod.cli import main\nmain()"),
]


def run(code: str) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=False, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    print("load average (1, 5, 15 min):", " ".join(f"{v:.2f}" for v in os.getloadavg()),
          f"on {os.cpu_count()} CPUs")
    print(f"{'':42} {'wall median':>12} {'wall best':>10} {'CPU median':>11}  (s)")
    for label, code in ROWS:
        runs = [run(code) for _ in range(a.repeat)]
        walls, cpus = [w for w, _ in runs], [c for _, c in runs]
        print(f"{label:42} {statistics.median(walls):12.3f} {min(walls):10.3f} "
              f"{statistics.median(cpus):11.3f}", flush=True)


if __name__ == "__main__":
    main()
