"""What writing a record's outputs into the page cache costs on this machine, and what changes it:
how long the memory was free before (this VM reports free memory to its host, which takes it
back), and whether two processes write into the same files at once.

    python bench/page_cache_writes.py                  # 704 MB (a 1 h record's outputs), 3 rounds
    python bench/page_cache_writes.py --mb 64 --rounds 1 --free-seconds 0.1

Plain ``pwrite``s of 8 MB from one buffer (as ``parallel.blocks.write_rows`` does), into fresh
files in a temporary folder; sys CPU seconds per case. Free memory: the same writes (a) after the
previous files' pages were free for ``--free-seconds``, (b) right after other files were removed,
(c) after ``--free-seconds`` and then ``bench_scale.prime_memory`` (the benches' priming). Writers:
one process writing six files whole, against two at once writing the two halves of each of the six
files, or three files each.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_scale  # noqa: E402

CHUNK = 8 << 20


def _write(paths: list[str], start: int, nbytes: int, queue=None) -> float:
    """sys seconds of writing ``nbytes`` from ``start`` into each file of ``paths``."""
    buf = np.ones(CHUNK, dtype=np.uint8)
    s0 = os.times().system
    for p in paths:
        fd = os.open(p, os.O_WRONLY | os.O_CREAT)
        for off in range(start, start + nbytes, CHUNK):
            os.pwrite(fd, buf, off)
        os.close(fd)
    sys_s = os.times().system - s0
    if queue is not None:
        queue.put(sys_s)
    return sys_s


def _fresh(folder: Path, n: int) -> list[str]:
    for f in folder.iterdir():
        f.unlink()
    return [str(folder / f"f{i}") for i in range(n)]


def _together(jobs) -> float:
    q = multiprocessing.Queue()
    procs = [multiprocessing.Process(target=_write, args=(*j, q)) for j in jobs]
    for p in procs:
        p.start()
    for p in procs:
        p.join()
    return sum(q.get() for _ in procs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb", type=int, default=704, help="MB written per case (default 704)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--free-seconds", type=float, default=4.0)
    ap.add_argument("--prime-mb", type=int, default=bench_scale.PRIME_MB)
    args = ap.parse_args()
    per_file = max(CHUNK, (args.mb << 20) // 6 // (2 * CHUNK) * 2 * CHUNK)
    print(f"load average {os.getloadavg()[0]:.2f} at the start; {6 * per_file >> 20} MB per case "
          f"in 6 files")
    with tempfile.TemporaryDirectory(prefix="rlgdemod-page-cache-") as tmp:
        folder = Path(tmp)
        for _ in range(args.rounds):
            _fresh(folder, 0)
            time.sleep(args.free_seconds)
            a = _write(_fresh(folder, 6), 0, per_file)
            b = _write(_fresh(folder, 6), 0, per_file)  # right after a's files were removed
            _fresh(folder, 0)
            time.sleep(args.free_seconds)
            bench_scale.prime_memory(args.prime_mb)
            c = _write(_fresh(folder, 6), 0, per_file)
            print(f"free memory: after {args.free_seconds:g} s free, sys {a:.2f} s; right after a "
                  f"free {b:.2f} s; after {args.free_seconds:g} s and priming {c:.2f} s", flush=True)
            files = _fresh(folder, 6)
            bench_scale.prime_memory(args.prime_mb)
            one = _write(files, 0, per_file)
            files = _fresh(folder, 6)
            bench_scale.prime_memory(args.prime_mb)
            half = per_file // 2
            same = _together([(files, 0, half), (files, half, half)])
            files = _fresh(folder, 6)
            bench_scale.prime_memory(args.prime_mb)
            apart = _together([(files[:3], 0, per_file), (files[3:], 0, per_file)])
            print(f"writers (primed): one process sys {one:.2f} s; two at once into the same "
                  f"files {same:.2f} s; two into different files {apart:.2f} s", flush=True)
    print(f"load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
