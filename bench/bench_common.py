"""What the benchmarks share: the synthetic record they time and the best-of-N timer.

Not a benchmark itself: the scripts beside it import it (``from bench_common import ...``; Python
puts the script's folder, bench/, first on the path), so that every script times the same record.
"""

from __future__ import annotations

import time

import numpy as np


def synthetic_record(n: int, fs: float = 4000.0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` samples of a 500-pulse dither at 343 Hz on a 0.5 pulse/sample rate, with uniform
    sub-pulse noise (seed 0): the counts (int64) and a dither pickoff (0.1 rad ahead)."""
    k = np.arange(n)
    rng = np.random.default_rng(0)
    counts = np.floor(500 * np.sin(2 * np.pi * 343 * k / fs) + 0.5 * k + rng.uniform(size=n))
    return counts.astype(np.int64), 500 * np.sin(2 * np.pi * 343 * k / fs + 0.1)


def best_time(fn, repeat: int) -> float:
    """The shortest of ``repeat`` wall-clock runs of ``fn()``, s (the least disturbed by a shared
    machine)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best
