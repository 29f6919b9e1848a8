"""`rlgdemod demod` end to end from CSV beside the same counts as .npy, in one run.

    python bench/bench_csv.py [--rows 2000000] [--gyros 1,3] [--repeat 1] [--src DIR]

Writes a synthetic counter record (dither at 343/379/411 Hz, 0.5 pulse/sample drift, seed 0) with
--rows rows as .npy and as CSV (a ``# fs=4000`` comment, a header ``counts`` or ``counts_0..``),
then runs ``python -m rlgdemod demod FILE -o OUT.npz`` on each in a fresh interpreter (the same
settings: everything configured from the record, kalman-iq tuned), best of --repeat: wall time,
CPU time of the child, and the CSV/.npy ratio. ``--src DIR`` runs another checkout's package (a
"before" figure: PYTHONPATH=DIR). The load average is printed first. Nothing is asserted.

One gyro is saved as a 1-D .npy (an (n, 1) .npy, an internal error until issue 12, now reads as
one gyro too).
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def record(rows: int, gyros: int) -> np.ndarray:
    k = np.arange(rows)[:, None]
    hz = np.array([343.0, 379.0, 411.0][:gyros])
    rng = np.random.default_rng(0)
    z = np.floor(500 * np.sin(2 * np.pi * hz * k / 4000.0) + 0.5 * k + rng.uniform(size=(rows, gyros)))
    return z.astype(np.int64)


def run(path: Path, out: Path, env: dict) -> tuple[float, float]:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    rate = ["--fs", "4000"] if path.suffix == ".npy" else []  # the CSV says it in a comment
    subprocess.run([sys.executable, "-m", "rlgdemod", "demod", str(path), "-o", str(out), *rate],
                   check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=2_000_000)
    ap.add_argument("--gyros", default="1,3")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--src", default=None, help="PYTHONPATH of the package to run")
    a = ap.parse_args()
    env = dict(os.environ)
    if a.src:
        env["PYTHONPATH"] = a.src
    print("load average (1, 5, 15 min):", " ".join(f"{v:.2f}" for v in os.getloadavg()),
          f"on {os.cpu_count()} CPUs; package from", a.src or "the environment")
    print(f"{'input':<28} {'wall, s':>8} {'CPU, s':>8} {'npy/csv (wall)':>15} {'(CPU)':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for gyros in (int(g) for g in a.gyros.split(",")):
            z = record(a.rows, gyros)
            npy, csv = work / f"g{gyros}.npy", work / f"g{gyros}.csv"
            np.save(npy, z[:, 0] if gyros == 1 else z)  # (n, 1) .npy: see the note below
            header = "counts" if gyros == 1 else ",".join(f"counts_{j}" for j in range(gyros))
            np.savetxt(csv, z, fmt="%d", delimiter=",", header=f"fs=4000\n{header}", comments="")
            text = csv.read_text().replace("fs=4000", "# fs=4000", 1)
            csv.write_text(text)
            res = {}
            for kind, path in (("npy", npy), ("csv", csv)):
                res[kind] = min((run(path, work / "out.npz", env) for _ in range(a.repeat)),
                                key=lambda r: r[0])
            for kind in ("npy", "csv"):
                wall, cpu = res[kind]
                ratio = (f"{res['npy'][0] / wall:15.2f} {res['npy'][1] / cpu:7.2f}"
                         if kind == "csv" else "")
                print(f"{f'{gyros} gyro(s), {a.rows} rows, .{kind}':<28} {wall:8.2f} {cpu:8.2f} {ratio}",
                      flush=True)


if __name__ == "__main__":
    main()
