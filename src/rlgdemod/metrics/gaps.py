"""The samples a record's gaps spoil for a comparison a fixed number of samples apart.

A record demodulated with its times (``demodulate(..., t=...)``) gives one output per given
sample; across a gap, output ``k + D`` is not ``D`` samples after output ``k``. The FIR comparison
(:mod:`rlgdemod.metrics.evaluation`) leaves those pairs out: :func:`gap_starts` finds the gaps (:func:`gaps_of_times` from the samples' times),
:func:`merged` joins the index ranges they spoil, :func:`without` reads a signal without them, a
block at a time.

Examples
--------
>>> import numpy as np
>>> gap_starts(np.array([0, 1, 2, 5, 6, 9])).tolist(), gap_starts(np.array([5, 6]), 3).tolist()
([3, 5], [0])
>>> gaps_of_times(10.0 + np.array([0, 1, 4, 5]) / 4000.0, 4000.0).tolist()
[2]
>>> merged([(5, 8), (1, 3), (2, 4)])
[(1, 4), (5, 8)]
>>> without(np.arange(10.0), 0, 10, [(2, 4), (7, 8)])[0:7].tolist()
[0.0, 1.0, 4.0, 5.0, 6.0, 8.0, 9.0]
"""

from __future__ import annotations

import numpy as np

from rlgdemod.metrics.kernels import Blocks, read_span

__all__ = ["gap_starts", "gaps_of_times", "merged", "without"]


def gap_starts(sample_numbers, previous: int | None = None) -> np.ndarray:
    """The indices of the given samples that follow missing ones (``sample_numbers`` stepping
    by more than 1 there; from ``previous``, the number before the first, when they go on from
    an earlier chunk), int64; empty for a record without gaps or without numbers."""
    if sample_numbers is None:
        return np.zeros(0, dtype=np.int64)
    numbers = np.asarray(sample_numbers, dtype=np.int64).reshape(-1)
    if previous is None:
        return np.flatnonzero(np.diff(numbers) > 1).astype(np.int64) + 1
    return np.flatnonzero(np.diff(numbers, prepend=np.int64(previous)) > 1).astype(np.int64)


def gaps_of_times(time_s, fs: float | None, block: int = 1 << 20) -> np.ndarray:
    """:func:`gap_starts` of samples given by their times, s, at ``fs`` (an output file's
    ``time_s``, memory-mapped), read a block at a time; empty without times or a rate."""
    if time_s is None or fs is None:
        return np.zeros(0, dtype=np.int64)
    n, found = len(time_s), [np.zeros(0, dtype=np.int64)]
    for a in range(1, n, block):  # each block with the sample before it
        t = np.asarray(time_s[a - 1:min(n, a + block)], dtype=np.float64)
        found.append(np.flatnonzero(np.diff(t) * float(fs) > 1.5).astype(np.int64) + a)
    return np.concatenate(found)


def without(x, start: int, stop: int, drop: list[tuple[int, int]]) -> Blocks:
    """``x[start:stop]`` without the index ranges ``drop`` (sorted, disjoint ``[a, b)`` of x's
    indices), a block at a time: the samples whose comparison a gap spoils left out."""
    runs, pos = [], start
    for a, b in drop:
        a, b = max(a, start), min(b, stop)
        if a >= b:
            continue
        if a > pos:
            runs.append((pos, a))
        pos = max(pos, b)
    if pos < stop:
        runs.append((pos, stop))
    offsets = np.cumsum([0] + [b - a for a, b in runs])

    def block(i: int, j: int) -> np.ndarray:
        parts = []
        r = int(np.searchsorted(offsets, i, side="right")) - 1
        while i < j and r < len(runs):
            a, b = runs[r]
            lo = a + i - int(offsets[r])
            hi = min(b, lo + (j - i))
            parts.append(read_span(x, lo, hi))
            i += hi - lo
            r += 1
        return np.concatenate(parts) if parts else np.zeros(0)

    return Blocks(int(offsets[-1]), block)


def merged(ranges) -> list[tuple[int, int]]:
    """The index ranges ``[a, b)`` sorted, overlapping or touching ones joined."""
    out: list[list[int]] = []
    for a, b in sorted(ranges):
        if out and a <= out[-1][1]:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    return [(a, b) for a, b in out]
