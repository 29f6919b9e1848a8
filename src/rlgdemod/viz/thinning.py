"""Series thinned for drawing as they stream by, in bounded memory: the report's figures of a record
of any length.

A :class:`Thinner` takes a series of known length a block at a time, in order, and keeps, for each
of about :data:`ENVELOPE_BUCKETS` equal spans of it (fixed by the length), its lowest and highest
value in time order: drawn, the line covers exactly the range the series covers in every pixel
column (no peak is lost), from ``2 x ENVELOPE_BUCKETS`` points whatever the length, each drawn
at its own sample's time. A series of at most :data:`DECIMATE_ABOVE` samples is kept
whole. For drawing only: never compute a number from the result. :func:`envelope` does the same
for a series in memory, with its times.

Examples
--------
>>> import numpy as np
>>> y = np.sin(np.arange(100_000) / 50.0)
>>> t, thin = thin_series({"y": y}, 0, 4000.0)
>>> t["y"].size == thin["y"].size <= 2 * ENVELOPE_BUCKETS, float(thin["y"].max()) == float(y.max())
(True, True)
>>> thin_series({"y": y[:10]}, 5, 1.0)[0]["y"].tolist()[:3]
[5.0, 6.0, 7.0]
"""

from __future__ import annotations

import numpy as np

from rlgdemod.metrics.kernels import every

__all__ = ["Thinner", "thin_series", "envelope", "DECIMATE_ABOVE", "ENVELOPE_BUCKETS"]


#: Series longer than this are drawn through a min/max envelope, points.
DECIMATE_ABOVE = 20_000


#: Buckets (about one per pixel column of a figure's axes) of the min/max envelope.
ENVELOPE_BUCKETS = 1_000


def _bucket_size(n: int) -> int:
    """Samples per bucket of a series of ``n`` samples (1: kept whole)."""
    if n <= DECIMATE_ABOVE or n <= 2 * ENVELOPE_BUCKETS:
        return 1
    return -(-n // ENVELOPE_BUCKETS)


class Thinner:
    """The min/max envelope of a series of ``n`` samples, fed a block at a time, in order.

    ``add(block)`` as the blocks come; ``result()`` when all ``n`` samples are in: the kept
    samples' indices (from 0) and values, in time order. NaN is skipped (a bucket of NaN only
    stays NaN).
    """

    def __init__(self, n: int):
        self.n, self.size = int(n), _bucket_size(int(n))
        self._idx: list[np.ndarray] = []
        self._val: list[np.ndarray] = []
        self._pending = np.zeros(0)
        self._seen = 0  # samples added
        self._base = 0  # index of the first pending sample

    def add(self, block) -> None:
        block = np.asarray(block, dtype=np.float64)
        self._seen += block.size
        if self.size == 1:
            self._val.append(block.copy())
            return
        if self._pending.size:
            block = np.concatenate([self._pending, block])
        whole = block.size // self.size * self.size
        if whole:
            self._reduce(block[:whole].reshape(-1, self.size))
        self._pending = block[whole:].copy()

    def _reduce(self, rows: np.ndarray) -> None:
        i_lo, i_hi = np.argmin(rows, axis=1), np.argmax(rows, axis=1)
        r = np.arange(rows.shape[0])[:, None]
        nan = np.isnan(rows[r[:, 0], i_lo])  # argmin finds a NaN first: those rows again
        if nan.any():
            some = rows[nan]
            bad = np.isnan(some)
            i_lo[nan] = np.argmin(np.where(bad, np.inf, some), axis=1)
            i_hi[nan] = np.argmax(np.where(bad, -np.inf, some), axis=1)
        idx = np.sort(np.stack([i_lo, i_hi], axis=1), axis=1)
        self._val.append(rows[r, idx].ravel())
        self._idx.append((self._base + r * rows.shape[1] + idx).ravel())
        self._base += rows.size

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        if self._seen != self.n:
            raise ValueError(f"thinner fed {self._seen} samples, expected {self.n}")
        if self.size == 1:
            return np.arange(self.n), (np.concatenate(self._val) if self._val else np.zeros(0))
        if self._pending.size:
            self._reduce(self._pending.reshape(1, -1))
            self._pending = np.zeros(0)
        if not self._val:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        return np.concatenate(self._idx), np.concatenate(self._val)


def thin_series(series: dict, start: int, fs: float) -> tuple[dict, dict]:
    """Each of ``series`` (name -> an array or a Blocks, all of one length, sample ``start`` of
    the record first) thinned, read a block at a time: ``(times, values)``, each a dict by
    name (the times in s)."""
    times, values = {}, {}
    for name, x in series.items():
        thinner = Thinner(x.size)
        for _, block in every(x, 1 << 16):
            thinner.add(block)
        idx, values[name] = thinner.result()
        times[name] = (start + idx) / fs
    return times, values


def envelope(x, y, max_points: int = DECIMATE_ABOVE,
             buckets: int = ENVELOPE_BUCKETS) -> tuple[np.ndarray, np.ndarray]:
    """Thin a long series for drawing: the min and the max of each of ``buckets`` equal spans.

    Series of at most ``max_points`` points are returned as they are. Otherwise each bucket keeps
    its lowest and its highest point, in time order, so the drawn line covers exactly the range
    the full series covers in every pixel column (no peak is lost) with ``2 * buckets`` points.
    For drawing only: never compute a number from the result.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.arange(100_000) / 4000.0
    >>> y = np.sin(2 * np.pi * 343 * x)
    >>> xd, yd = envelope(x, y)
    >>> xd.size <= 2 * ENVELOPE_BUCKETS, float(yd.max()) == float(y.max())
    (True, True)
    >>> envelope(x[:10], y[:10])[1].size
    10
    """
    x, y = np.asarray(x), np.asarray(y)
    n = y.size
    if n <= max_points or n <= 2 * buckets:
        return x, y
    size = -(-n // buckets)
    full = n // size  # whole buckets, read in place (no copy of the series)
    whole = y[:full * size].reshape(full, size)
    base = np.arange(full) * size
    i_lo = base + np.argmin(whole, axis=1)
    i_hi = base + np.argmax(whole, axis=1)
    if full * size < n:  # the last, shorter bucket
        tail = y[full * size:]
        i_lo = np.append(i_lo, full * size + np.argmin(tail))
        i_hi = np.append(i_hi, full * size + np.argmax(tail))
    idx = np.stack([np.minimum(i_lo, i_hi), np.maximum(i_lo, i_hi)], axis=1).ravel()
    return x[idx], y[idx]
