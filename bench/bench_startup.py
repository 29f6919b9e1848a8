"""Start-up time: ``import rlgdemod`` and ``rlgdemod --help`` beside the interpreter and numpy alone.

    python bench/bench_startup.py [--repeat 7]

Each row runs a fresh interpreter once untimed, then --repeat times, and prints the median and the
best wall time and the median CPU time (user + system of the child: less sensitive to a shared
machine's load than the wall clock). ``import scipy.signal`` is the cost rlgdemod no longer pays at
start-up (rlgdemod.lazy). The load average is printed first. Nothing is asserted.

The children run with bytecode caching on, whatever this process's environment says
(``PYTHONDONTWRITEBYTECODE`` is dropped), and the untimed run writes the ``.pyc`` files: an
installed package has them (pip compiles them at install time), and a source checkout run with
caching off would time Python's compiler instead (0.25 s of ``rlgdemod demod --help`` here).

``import rlgdemod`` loads the API at its first use (PEP 562), so the row "first use" is what a
program pays the first time it reads ``rlgdemod.demodulate``; "console script" runs the installed
``rlgdemod`` command itself, where there is one beside this interpreter.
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
    ("first use: from rlgdemod import demodulate", "from rlgdemod import demodulate"),
]

#: the children's environment: bytecode cached, as an installed package has it (see above)
CHILD_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def console_script() -> str | None:
    """The ``rlgdemod`` command installed beside this interpreter (a virtual environment's
    bin/), or None."""
    path = os.path.join(os.path.dirname(sys.executable), "rlgdemod")
    return path if os.access(path, os.X_OK) else None


def run(command: list[str]) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(command, check=False, stdout=subprocess.DEVNULL, env=CHILD_ENV)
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
    rows = [(label, [sys.executable, "-c", code]) for label, code in ROWS]
    script = console_script()
    if script:
        rows.append(("console script: rlgdemod --help", [script, "--help"]))
    for label, command in rows:
        run(command)  # untimed: writes the bytecode, warms the file cache
        runs = [run(command) for _ in range(a.repeat)]
        walls, cpus = [w for w, _ in runs], [c for _, c in runs]
        print(f"{label:42} {statistics.median(walls):12.3f} {min(walls):10.3f} "
              f"{statistics.median(cpus):11.3f}", flush=True)


if __name__ == "__main__":
    main()
