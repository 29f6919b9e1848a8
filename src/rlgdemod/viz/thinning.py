"""Series thinned for drawing as they stream by, in bounded memory: the report's figures of a record
of any length.

A :class:`Thinner` takes a series of known length a block at a time, in order, and keeps, for each
of about :data:`ENVELOPE_BUCKETS` equal spans of it (fixed by the length), its lowest and highest
value in time order: drawn, the line covers exactly the range the series covers in every pixel
column (no peak is lost), from ``2 x ENVELOPE_BUCKETS`` points whatever the length. The two points
of a span are drawn at a quarter and three quarters of it, so that every series thinned over the
same samples shares one time axis. A series of at most :data:`DECIMATE_ABOVE` samples is kept
whole. For drawing only: never compute a number from the result.

Examples
--------
>>> import numpy as np
>>> y = np.sin(np.arange(100_000) / 50.0)
>>> t, thin = thin_series({"y": y}, 0, 4000.0)
>>> t.size == thin["y"].size <= 2 * ENVELOPE_BUCKETS, float(thin["y"].max()) == float(y.max())
(True, True)
>>> thin_series({"y": y[:10]}, 5, 1.0)[0].tolist()[:3]
[5.0, 6.0, 7.0]
"""

from __future__ import annotations

import numpy as np

from rlgdemod.metrics.kernels import every

__all__ = ["Thinner", "thin_series", "thin_times", "DECIMATE_ABOVE", "ENVELOPE_BUCKETS"]


#: Series longer than this are drawn through a min/max envelope, points.
DECIMATE_ABOVE = 20_000


#: Buckets (about one per pixel column of a figure's axes) of the min/max envelope.
ENVELOPE_BUCKETS = 1_000


def _bucket_size(n: int) -> int:
    """Samples per bucket of a series of ``n`` samples (1: kept whole)."""
    if n <= DECIMATE_ABOVE or n <= 2 * ENVELOPE_BUCKETS:
        return 1
    return -(-n // ENVELOPE_BUCKETS)


def thin_times(start: int, n: int, fs: float) -> np.ndarray:
    """The times, s, of the points of a series of ``n`` samples from sample ``start`` thinned
    by :class:`Thinner` (every sample's, or two per bucket)."""
    size = _bucket_size(n)
    if size == 1:
        return np.arange(start, start + n, dtype=np.float64) / fs
    first = np.arange(0, n, size, dtype=np.float64)
    width = np.minimum(size, n - first)
    pos = np.stack([first + 0.25 * width, first + 0.75 * width], axis=1).ravel()
    return (start + pos) / fs


class Thinner:
    """The min/max envelope of a series of ``n`` samples, fed a block at a time, in order.

    ``add(block)`` as the blocks come; ``result()`` when all ``n`` samples are in (the values
    matching :func:`thin_times`). NaN is skipped (a bucket of NaN only stays NaN).
    """

    def __init__(self, n: int):
        self.n, self.size = int(n), _bucket_size(int(n))
        self._parts: list[np.ndarray] = []
        self._pending = np.zeros(0)
        self._seen = 0

    def add(self, block) -> None:
        block = np.asarray(block, dtype=np.float64)
        self._seen += block.size
        if self.size == 1:
            self._parts.append(block.copy())
            return
        if self._pending.size:
            block = np.concatenate([self._pending, block])
        whole = block.size // self.size * self.size
        if whole:
            self._parts.append(self._reduce(block[:whole].reshape(-1, self.size)))
        self._pending = block[whole:].copy()

    @staticmethod
    def _reduce(rows: np.ndarray) -> np.ndarray:
        lo = np.fmin.reduce(rows, axis=1)
        hi = np.fmax.reduce(rows, axis=1)
        bad = np.isnan(rows)
        i_lo = np.argmin(np.where(bad, np.inf, rows), axis=1)
        i_hi = np.argmax(np.where(bad, -np.inf, rows), axis=1)
        later_low = i_lo > i_hi  # the maximum first: keep time order
        pair = np.stack([lo, hi], axis=1)
        pair[later_low] = pair[later_low][:, ::-1]
        return pair.ravel()

    def result(self) -> np.ndarray:
        if self._seen != self.n:
            raise ValueError(f"thinner fed {self._seen} samples, expected {self.n}")
        parts = list(self._parts)
        if self.size > 1 and self._pending.size:
            parts.append(self._reduce(self._pending.reshape(1, -1)))
        return np.concatenate(parts) if parts else np.zeros(0)


def thin_series(series: dict, start: int, fs: float) -> tuple[np.ndarray, dict]:
    """Each of ``series`` (name -> an array or a Blocks, all of one length, sample ``start`` of
    the record first) thinned, read a block at a time; and their shared times, s."""
    n = int(next(iter(series.values())).size)
    out = {}
    for name, x in series.items():
        thinner = Thinner(n)
        for _, block in every(x, 1 << 16):
            thinner.add(block)
        out[name] = thinner.result()
    return thin_times(start, n, fs), out
