"""The numerical kernels of the metrics: block-wise error statistics, the lag search and the
overlapping Allan deviation (the amplitude spectrum: :mod:`rlgdemod.metrics.spectra`).

:mod:`rlgdemod.metrics.evaluation` assembles the figures of merit from them, and
:mod:`rlgdemod.viz.figure_data` draws its figures from the same kernels, so a figure and its table
row are the same number. NumPy, and for the Allan sums (a pass per averaging factor over the whole
record) the C kernel ``rlgd_allan_sum`` of the compiled core; angles in pulses unless a name says
otherwise. Long records
are formed a block at a time (:class:`Blocks`): no full-length temporary per statistic.
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.core.library import library
from rlgdemod.errors import InputError

__all__ = ["STATIC_RATE_STD_DEG_PER_H", "rate_spread_deg_per_h", "Blocks", "Table", "is_blocks",
           "every", "strided", "VIEW_ABOVE_SAMPLES", "block_difference", "spread_and_peak",
           "SpreadPeak", "spreads_and_peaks",
           "increment_error", "lag_misfit", "lag_from_misfit", "too_short_for_lag", "oadev_m_grid",
           "oadev", "read_span"]


# Samples per block of the loops over a long record (the Allan sums, each tau's; the lag
# search's correlations, about 3 x max_lag multiply-adds per sample): a block of each slice and of
# the working buffer stays in the CPU cache and no temporary is allocated per block, so the loops
# run at cache speed, not memory speed.
_OADEV_BLOCK_SAMPLES = 1 << 13
_OADEV_CHUNK_BLOCKS = 16  # blocks per chunk of the one pass over the record (1 MB)
_LAG_BLOCK_SAMPLES = 1 << 12


# Samples per block of the statistics and differences formed a block at a time (small enough
# that each block's temporaries come from the allocator's cache, not from fresh pages).
_STATS_BLOCK_SAMPLES = 1 << 13


#: A slice of a :class:`Blocks` longer than this is a view (another Blocks), not an array: a
#: record on disk stays on disk until a kernel reads it a block at a time.
VIEW_ABOVE_SAMPLES = 1 << 20


class Blocks:
    """A 1-D record formed a block at a time: ``x[i:j]`` is ``block(i, j)``, a new array.

    The errors the metrics are read from (``stripped - aligned FIR`` and so on) are used this way:
    on a long record each full-length temporary costs a pass over memory and, freshly allocated,
    its page faults, which outweigh the arithmetic. A record stored on disk is one too (its blocks
    read from the file), so that every kernel here runs on it in bounded memory. A slice longer
    than :data:`VIEW_ABOVE_SAMPLES` is a Blocks over that span (nothing is read); ``size``,
    ``shape`` and ``ndim`` are an array's.
    """

    ndim = 1

    def __init__(self, size: int, block):
        self.size = int(size)
        self._block = block

    @property
    def shape(self) -> tuple[int]:
        return (self.size,)

    def __getitem__(self, sl: slice):
        i, j, step = sl.indices(self.size)
        if step != 1:
            raise ValueError("only contiguous slices of a Blocks")
        j = max(i, j)
        if j - i > VIEW_ABOVE_SAMPLES:
            return Blocks(j - i, lambda a, b: self._block(i + a, i + b))
        return self._block(i, j)

    def spans(self, step: int = 1 << 16):
        """``(start, block)`` over the whole record, ``step`` samples at a time."""
        for i in range(0, self.size, step):
            yield i, self._block(i, min(i + step, self.size))


class Table:
    """Columns of one length (each an array or a :class:`Blocks`), read as an ``(n, columns)``
    array is: ``t[:, j]`` is column j, ``t[i:j]`` rows i .. j as an array."""

    ndim = 2

    def __init__(self, columns):
        self.columns = list(columns)
        self.shape = (int(self.columns[0].size), len(self.columns))
        self.size = self.shape[0] * self.shape[1]

    def __getitem__(self, key):
        if isinstance(key, tuple):
            rows, col = key
            if rows != slice(None):
                raise ValueError("a Table's column is read whole: t[:, j]")
            return self.columns[col]
        return np.stack([np.asarray(c[key], dtype=np.float64) for c in self.columns], axis=1)


def is_blocks(a) -> bool:
    """Whether ``a`` is read a block at a time (a :class:`Blocks` or :class:`Table`)."""
    return isinstance(a, (Blocks, Table))


def every(x, step: int = 1 << 16):
    """``(start, block)`` over all of ``x`` (an array or a :class:`Blocks`)."""
    if isinstance(x, Blocks):
        yield from x.spans(step)
        return
    for i in range(0, x.size, step):
        yield i, x[i:i + step]


def strided(x, start: int, step: int) -> np.ndarray:
    """``x[start::step]`` of an array or a :class:`Blocks` (read a block at a time)."""
    if not isinstance(x, Blocks):
        return np.asarray(x[start::step])
    parts = []
    for i, block in x.spans(step * max(1, (1 << 16) // step)):
        first = start - i if i <= start else (start - i) % step
        parts.append(block[first::step].copy())  # not a view: the block is let go
    return np.concatenate(parts) if parts else np.zeros(0)


def block_difference(a: np.ndarray, b: np.ndarray) -> Blocks:
    """``a - b`` (equal lengths), a block at a time."""
    return Blocks(a.size, lambda i, j: a[i:j] - b[i:j])


def spread_and_peak(e, stat: str) -> tuple[float, float]:
    """``(std or rms, max |e|)`` of every sample of ``e`` (an array or a :class:`Blocks`).

    In blocks, with no full-length temporary, in one pass: the std merges each block's mean and
    sum of squared deviations from it (Chan et al.: nothing large cancels, as with ``np.std``'s
    two passes), the rms is ``sqrt(mean(e^2))``; NaN if ``e`` is empty. :class:`SpreadPeak` is
    the same, fed by a pass that does more with the blocks.
    """
    acc = SpreadPeak(stat)
    for i in range(0, e.size, _STATS_BLOCK_SAMPLES):
        acc.add(e[i:i + _STATS_BLOCK_SAMPLES])
    return acc.result()


def spreads_and_peaks(signals: dict, ref, stat: str) -> dict[str, tuple[float, float]]:
    """:func:`spread_and_peak` of each of ``signals`` (all of one length) less ``ref`` (at least
    as long), in one pass: ``ref`` read once for all of them; each the same to the bit as
    ``spread_and_peak(block_difference(x, ref), stat)``."""
    accs = {name: SpreadPeak(stat) for name in signals}
    n = next(iter(signals.values())).size
    step = 8 * _STATS_BLOCK_SAMPLES  # whole blocks: spread_and_peak's
    for i in range(0, n, step):
        rb = read_span(ref, i, min(i + step, n))
        for name, x in signals.items():
            accs[name].add(read_span(x, i, i + rb.size) - rb)
    return {name: acc.result() for name, acc in accs.items()}


class SpreadPeak:
    """:func:`spread_and_peak` fed a span at a time, in order: ``add(span)`` (each span but the
    last a multiple of 8192 samples long, so that the blocks are spread_and_peak's and the result
    is the same to the bit), ``result()``."""

    def __init__(self, stat: str):
        self.stat = stat
        self.mean, self.total, self.seen, self.hi, self.lo = 0.0, 0.0, 0, -math.inf, math.inf

    def add(self, span: np.ndarray) -> None:
        step = _STATS_BLOCK_SAMPLES
        for i in range(0, span.size, step):
            block = span[i:i + step]
            self.hi, self.lo = max(self.hi, float(block.max())), min(self.lo, float(block.min()))
            m = block.size
            self.seen += m
            if self.stat != "std":
                self.total += float(block @ block)
                continue
            block_mean = float(block.mean())
            dev = block - block_mean
            delta = block_mean - self.mean
            self.total += float(dev @ dev) + delta * delta * (self.seen - m) * m / self.seen
            self.mean += delta * m / self.seen

    def result(self) -> tuple[float, float]:
        if self.seen == 0 or math.isnan(self.hi) or math.isnan(self.lo):
            return float("nan"), float("nan")
        return math.sqrt(self.total / self.seen), max(self.hi, -self.lo)


def lag_misfit(signals: dict[str, np.ndarray], ref: np.ndarray, start: int,
                max_lag: int) -> tuple[np.ndarray, dict[str, np.ndarray] | None]:
    """Variance of ``x[k] - ref[k - s]`` over k, for each shift ``s = -max_lag .. max_lag``.

    Positive ``s`` means ``x`` is late. The same samples ``k = max(start, max_lag) .. n - max_lag``
    of each signal ``x`` (all of one length ``n``; ``ref`` at least as long) are used for every
    shift; the variance removes the difference's mean, so that a constant offset (an arbitrary
    counter start, the -0.5 pulse bias of truncation) does not read as a time shift.

    Over all those samples, without a pass over the record per shift: with ``u = x - ref`` and
    ``D_s[k] = ref[k] - ref[k - s]`` (a sum of ``s`` increments of the reference),
    ``x[k] - ref[k - s] = u[k] + D_s[k]``, so the variance at every shift follows from the
    correlations of ``u`` with the reference's increments at lags ``-max_lag .. max_lag - 1``
    and of the increments with themselves at lags ``0 .. max_lag - 1`` (plus O(max_lag^2) sums at
    the window's edges): one pass over the record in blocks (``u`` less the mean of its first
    block, so that only small numbers are summed), instead of ``2 max_lag + 1`` passes. The correlations are formed by FFT: each block's
    spectra multiplied and summed over the blocks (the sum of the blocks' correlations is the
    inverse transform of the sum of their cross spectra), one inverse transform at the end, so
    a few FFTs per block instead of 3 x ``max_lag`` multiply-adds per sample and signal. The increments are small numbers (the reference's rate less its
    mean), so nothing large cancels except at a signal's own best shift; there, and at its two
    neighbours (the points the lag is read from), the variance is recomputed directly over every
    sample, one pass each.

    Returns ``(shifts, {name: variance in pulses^2})``, the dict None when fewer than
    ``2 max_lag + 1`` samples remain.
    """
    shifts = np.arange(-max_lag, max_lag + 1)
    L = int(max_lag)
    n = next(iter(signals.values())).size
    if ref.size < n:
        raise InputError(f"lag search: the reference has {ref.size} samples, the signals {n}")
    for name, x in signals.items():
        if x.size != n:
            raise InputError(f"lag search: {name} has {x.size} samples, the first signal {n}")
    k0, k1 = max(start, L), n - L
    if k1 - k0 < 2 * L + 1:
        return shifts, None
    count = k1 - k0
    block = min(_LAG_BLOCK_SAMPLES, count)

    # Mean of D_s over the window, from the samples the shifted window of ref gains and loses.
    later = np.cumsum(ref[k1:k1 + L] - ref[k0:k0 + L])  # window sum change, s = -1 .. -L
    earlier = np.cumsum(ref[k0 - L:k0][::-1] - ref[k1 - L:k1][::-1])  # s = 1 .. L
    d_mean = -np.concatenate([later[::-1], [0.0], earlier]) / count  # index i: shift i - L
    rate = float(d_mean[L + 1])  # mean of ref[k] - ref[k - 1], pulses/sample
    # D_s = s rate + D'_s, D'_s a sum of s increments less the mean rate ("dt" below)
    dp_mean = d_mean - shifts * rate

    def increments(a: int, b: int) -> np.ndarray:
        """ref[k] - ref[k - 1] - rate for k = a .. b - 1 (zero where k < 1: never used)."""
        lo = max(a, 1)
        out = np.zeros(b - a)
        out[lo - a:] = np.diff(ref[lo - 1:b]) - rate
        return out

    # one pass: sums of u, u^2, u x increments at lags l (c), and of increments x increments (g,
    # shared by the signals); u taken less the mean of its first block (the variance below holds
    # for any such offset: it removes what is left of u's mean, so only small numbers are summed)
    offset: dict[str, float] = {}
    u_sq = dict.fromkeys(signals, 0.0)
    u_sum = dict.fromkeys(signals, 0.0)
    # c[q] = sum of dt[k + q] u[k] (lag l = L - 1 - q) and g[q] = sum of dt[k + q] dt[k + L - 1]
    # (lag l = L - 1 - q): per block, the cross spectrum of dt (w + 2L - 1 values) with u and with
    # dt's middle w values, zero-padded to fft_len >= w + 2L - 1 so that the circular
    # correlation's first 2L values are the linear ones; summed over the blocks
    fft_len = _lag_fft_len(L)
    width = fft_len - 2 * L
    cross_c = {name: np.zeros(fft_len // 2 + 1, dtype=np.complex128) for name in signals}
    cross_g = np.zeros(fft_len // 2 + 1, dtype=np.complex128)
    # one batch of transforms per block, zero-padded in place: dt, dt's middle, each signal's u
    padded = np.zeros((2 + len(signals), fft_len))
    for b0 in range(k0, k1, width):
        b1 = min(b0 + width, k1)
        w = b1 - b0
        if w < width:  # the last, shorter block: what the longer ones left is cleared
            padded[:] = 0.0
        span = ref[b0 - L:b1 + L]
        dt = padded[0, :w + 2 * L - 1]
        np.subtract(np.diff(span), rate, out=dt)  # increments k = b0 - L + 1 .. b1 + L - 1
        padded[1, :w] = dt[L - 1:L - 1 + w]
        rb = span[L:L + w]  # ref[b0:b1], from the same read
        for row, (name, x) in enumerate(signals.items(), start=2):
            u = padded[row, :w]
            np.subtract(x[b0:b1], rb, out=u)
            if name not in offset:
                offset[name] = float(u.mean())
            u -= offset[name]
            u_sq[name] += float(u @ u)
            u_sum[name] += float(u.sum())
        spec = np.fft.rfft(padded, axis=1)
        cross_g += spec[0] * np.conj(spec[1])
        for row, name in enumerate(signals, start=2):
            cross_c[name] += spec[0] * np.conj(spec[row])
    c = {name: np.fft.irfft(spec, fft_len)[:2 * L] for name, spec in cross_c.items()}
    g_lag = np.fft.irfft(cross_g, fft_len)[:L][::-1]  # g_lag[l]: sum of dt[k] dt[k - l]

    # Sum P(s) of D'_s^2 over the window, shift by shift: D'_{s+1}[k] = D'_s[k] + dt[k - s], so
    #   P(s + 1) = P(s) + 2 sum_{j<s} G(s - j; W - j) + G(0; W - s)          (s = 0 .. L - 1)
    #   P(-q) = P(1 - q) + 2 sum_{0<j<q} G(q - j; W + q) + G(0; W + q)        (q = 1 .. L)
    # with G(l; U) the sum over U of dt[k] dt[k - l]: the window's g_lag[l] corrected at its two
    # edges, k0 and k1, by the products over the samples the shifted window gains and loses.
    # One lag at a time: O(max_lag) memory, O(max_lag^2) time.
    def edge_products(edge: int, lag: int, backward: bool) -> np.ndarray:
        """Running sums of dt[k] dt[k - lag] over k = edge - 1, edge - 2, .. (backward, L - 1
        terms) or k = edge, edge + 1, .. (L terms), with a 0 first."""
        k = edge - 1 - np.arange(L - 1) if backward else edge + np.arange(L)
        if k.size == 0:
            return np.zeros(1)
        base = int(k.min()) - lag
        d = increments(base, int(k.max()) + 1)
        return np.concatenate([[0.0], np.cumsum(d[k - base] * d[k - lag - base])])

    later_cross = np.zeros(L)  # [s]: sum_{j<s} G(s - j; W - j)
    earlier_cross = np.zeros(L + 1)  # [q]: sum_{0<j<q} G(q - j; W + q)
    for lag in range(L):
        back = edge_products(k0, lag, True) - edge_products(k1, lag, True)  # [j]: W - j vs W
        fwd = edge_products(k1, lag, False) - edge_products(k0, lag, False)  # [q]: W + q vs W
        if lag == 0:
            later_sq = g_lag[0] + back[:L]  # [s]: G(0; W - s)
            earlier_sq = g_lag[0] + fwd  # [q]: G(0; W + q)
            continue
        later_cross[lag:] += g_lag[lag] + back[:L - lag]  # s = lag + j, j = 0 .. L - 1 - lag
        earlier_cross[lag + 1:] += g_lag[lag] + fwd[lag + 1:]  # q = lag + j, j = 1 .. L - lag
    p_sq = np.zeros(2 * L + 1)  # index i: shift i - L
    p_sq[L + 1:] = np.cumsum(2.0 * later_cross + later_sq)
    p_sq[:L] = np.cumsum(2.0 * earlier_cross[1:] + earlier_sq[1:])[::-1]
    spread = p_sq - count * dp_mean * dp_mean  # sum of (D'_s - its mean)^2

    out = {}
    for name, x in signals.items():
        c_lag = c[name][::-1]  # c_lag[l + L], l = -L .. L - 1: sum of u[k] dt[k - l]
        cross = np.zeros(2 * L + 1)  # sum of u D'_s
        cross[L + 1:] = np.cumsum(c_lag[L:])  # s = 1 .. L: lags 0 .. s - 1
        cross[:L] = -np.cumsum(c_lag[:L][::-1])[::-1]  # s = -t: minus lags -1 .. -t
        # sum of (u + D'_s - their means)^2: u's mean is u_sum / count
        var = (u_sq[name] - u_sum[name] ** 2 / count + 2.0 * cross
               - 2.0 * dp_mean * u_sum[name] + spread) / count
        u_mean = offset[name] + u_sum[name] / count  # the mean of x - ref over the window
        out[name] = _lag_refine_minimum(var, x, ref, k0, k1, shifts, u_mean + d_mean, block)
    return shifts, out


def _lag_fft_len(max_lag: int) -> int:
    """Length of the lag search's FFTs: a power of two of at least 16 x ``max_lag`` (so that a
    block's 2 x max_lag samples of overlap are a small part of it) and 8192."""
    return 1 << max(13, int(math.ceil(math.log2(16 * max(int(max_lag), 1)))))


def _lag_refine_minimum(var: np.ndarray, x: np.ndarray, ref: np.ndarray, k0: int, k1: int,
                        shifts: np.ndarray, means: np.ndarray, block: int) -> np.ndarray:
    """``var`` with its minimum and the minimum's neighbours recomputed directly: the variance of
    ``x[k] - ref[k - s] - means[i]`` over ``k0 .. k1``, the three shifts in one pass. Moves to a
    neighbour that turns out lower, so the result's minimum is a minimum of the direct variances."""
    var = var.copy()
    done: set[int] = set()
    i = int(np.argmin(var))
    buf = np.empty(block)
    while True:
        todo = [idx for idx in (i - 1, i, i + 1) if 0 <= idx < var.size and idx not in done]
        if todo:  # the shifts still to do in one pass: x and the span of ref they need read once
            s_lo, s_hi = int(shifts[todo[0]]), int(shifts[todo[-1]])
            totals = dict.fromkeys(todo, 0.0)
            for b0 in range(k0, k1, block):
                b1 = min(b0 + block, k1)
                xb, rb = x[b0:b1], ref[b0 - s_hi:b1 - s_lo]
                e = buf[:b1 - b0]
                for idx in todo:
                    off = s_hi - int(shifts[idx])  # ref[b0 - s] is rb[off]
                    np.subtract(xb, rb[off:off + b1 - b0], out=e)
                    e -= means[idx]
                    totals[idx] += float(e @ e)
            for idx in todo:
                var[idx] = totals[idx] / (k1 - k0)
                done.add(idx)
        lo = min((idx for idx in (i - 1, i, i + 1) if 0 <= idx < var.size), key=lambda k: var[k])
        if lo == i:
            return var
        i = lo


def lag_from_misfit(shifts: np.ndarray, var: np.ndarray) -> tuple[float | None, str | None]:
    """The shift minimising :func:`lag_misfit`'s variance, refined by a parabola.

    The integer minimum is refined by a parabola through the variance at the minimum and its two
    neighbours (for a delayed copy of a smooth signal the variance is quadratic in the shift, the
    RMS is not). Returns ``(lag, None)`` or ``(None, reason)``.
    """
    max_lag = int(shifts[-1])
    lo, hi = float(var.min()), float(var.max())
    if not hi - lo > lo:
        return None, (f"the truth's motion within +-{max_lag} samples, apart from a constant "
                      "rate, is smaller than the output's RMS error (a static record?)")
    i = int(np.argmin(var))
    if i == 0 or i == shifts.size - 1:
        return None, f"the best shift is at the edge of the +-{max_lag} sample search"
    y0, y1, y2 = var[i - 1], var[i], var[i + 1]
    curvature = y0 - 2.0 * y1 + y2
    frac = 0.5 * (y0 - y2) / curvature if curvature > 0 else 0.0
    return float(shifts[i] + frac), None


def too_short_for_lag(n: int, start: int, max_lag: int) -> str:
    return (f"record too short for the lag search over +-{max_lag} samples: need "
            f"{max(start, max_lag) + 3 * max_lag + 1} samples, have {n}")


def oadev_m_grid(n_angles: int, m_extra: int | None) -> np.ndarray:
    """Averaging factors 1, 2, 4, .. up to ``(n_angles - 1) // 2``, with ``m_extra`` added.

    Octaves (about 3 per decade, the usual Allan grid): each tau costs O(N) arithmetic, so a
    multi-hour record's Allan curve stays at a few dozen multiply-adds per sample.
    """
    m_max = (n_angles - 1) // 2
    if m_max < 1:
        return np.zeros(0, dtype=np.int64)
    m = 2 ** np.arange(m_max.bit_length(), dtype=np.int64)
    if m_extra is not None and 1 <= m_extra <= m_max:
        m = np.unique(np.append(m, m_extra))
    return m[m <= m_max]


def oadev(angle_pulses: np.ndarray, fs: float, *, pulse_arcsec: float = 0.466,
          m: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping Allan deviation of the rate of an angle record.

    The rate is ``diff(angle) * fs``; its running sum is the angle itself, so the overlapping Allan
    variance at ``tau = m / fs`` is computed from the angle samples directly::

        sigma^2(tau) = sum_k (theta[k + 2m] - 2 theta[k + m] + theta[k])^2 / (2 tau^2 (N - 2m))

    in blocks of a few thousand samples with preallocated buffers (no copy of the record), so
    memory stays bounded: every tau from one pass over the record (read a chunk at a time), O(N)
    per tau, O(N log N) for the default octaves.

    Parameters
    ----------
    angle_pulses : array_like, shape (N,)
        Angle samples, pulses.
    fs : float
        Sample rate, Hz.
    pulse_arcsec : float, optional
        Angle of one pulse, arcsec (default 0.466).
    m : array_like of int, optional
        Averaging factors (tau = m / fs), each in ``1 .. (N - 1) // 2``. Default: octaves,
        ``1, 2, 4, ..`` up to ``(N - 1) // 2``.

    Returns
    -------
    tau_s : ndarray
        Averaging times, s.
    sigma_deg_per_h : ndarray
        Allan deviation of the rate, deg/h (numerically equal to arcsec/s).

    Examples
    --------
    A constant rate has zero Allan deviation; a rate alternating +-r has sigma(1/fs) = r * sqrt(2):

    >>> import numpy as np
    >>> tau, sig = oadev(np.arange(1000) * 3.0, 100.0, pulse_arcsec=1.0, m=[1, 10])
    >>> tau.tolist(), sig.tolist()
    ([0.01, 0.1], [0.0, 0.0])
    >>> angle = np.cumsum(np.resize([1.0, -1.0], 1001)) / 100.0  # rate +-1 pulse/s at 100 Hz
    >>> tau, sig = oadev(angle, 100.0, pulse_arcsec=1.0, m=[1])
    >>> round(float(sig[0]), 6)  # +-1 arcsec/s = +-1 deg/h
    1.414214
    """
    theta = angle_pulses if isinstance(angle_pulses, Blocks) else np.asarray(angle_pulses,
                                                                              dtype=np.float64)
    if theta.ndim != 1:
        raise InputError(f"oadev needs a 1-D angle record, got shape {theta.shape}")
    n = theta.size
    ms = oadev_m_grid(n, None) if m is None else np.asarray(m, dtype=np.int64).ravel()
    if ms.size and (ms.min() < 1 or 2 * ms.max() > n - 1):
        raise InputError(f"oadev: m must be in 1..{(n - 1) // 2} for {n} angle samples, got "
                         f"{ms.min()}..{ms.max()}")
    totals = _oadev_sums(theta, ms.tolist(), min(_OADEV_BLOCK_SAMPLES, max(n, 1)))
    tau = ms / fs
    sigma = np.sqrt(totals / (2.0 * tau * tau * (n - 2 * ms))) * pulse_arcsec
    return ms / fs, sigma


def read_span(x, i: int, j: int) -> np.ndarray:
    """``x[i:j]`` as an array (of a :class:`Blocks`, also a span it would give as a view)."""
    part = x[i:j]
    if isinstance(part, Blocks):
        return np.concatenate([block for _, block in part.spans()]) if part.size else np.zeros(0)
    return np.asarray(part, dtype=np.float64)


def _allan_kernel():
    """The C core's ``rlgd_allan_sum`` (csrc/rlgd_allan.h); the library is loaded at the first
    Allan deviation, not at import."""
    return library("double").rlgd_allan_sum


def _contiguous(x: np.ndarray) -> np.ndarray:
    return x if x.flags.c_contiguous else np.ascontiguousarray(x)


def _oadev_sums(theta, ms: list[int], block: int) -> np.ndarray:
    """``sum_k (theta[k + 2m] - 2 theta[k + m] + theta[k])^2`` over ``k < n - 2m``, per m.

    Every tau in one pass over the record: chunks of ``_OADEV_CHUNK_BLOCKS`` blocks, each read
    once with the tail the small m need (``2 m`` up to a chunk), and for a larger m only its two
    shifted copies (each read once: an octave's ``c + 2 m`` is the next one's ``c + m``). Each
    term is ``(theta[k + 2m] - theta[k + m]) - (theta[k + m] - theta[k])`` (the two m-sample
    increments first, so a large angle, a counter's start, does not cancel), summed by the C
    kernel ``rlgd_allan_sum`` in blocks of ``block`` terms from each chunk's start: within a chunk
    each m's sum runs over the same blocks, in the same order, whether the record is in memory or
    read a block at a time, so the two give the same sums to the bit. (The kernel replaced
    NumPy's three passes per m and block, two subtractions and a dot product, at under half
    their time; it differs from them only in the order of each block's additions.)
    """
    n = theta.size
    kernel = _allan_kernel()
    chunk = block * _OADEV_CHUNK_BLOCKS
    small = [m for m in ms if 2 * m <= chunk]
    large = sorted(m for m in ms if 2 * m > chunk)
    tail = 2 * max(small, default=0)
    totals = dict.fromkeys(ms, 0.0)
    step = np.dtype(np.float64).itemsize

    for c in range(0, max(n - 2 * min(ms, default=n), 0), chunk):
        whole = None
        if small:
            whole = _contiguous(read_span(theta, c, min(c + chunk + tail, n)))
            at = whole.ctypes.data
            for m in small:
                stop = min(c + chunk, n - 2 * m)
                if stop > c:
                    totals[m] += kernel(at, at + m * step, at + 2 * m * step, stop - c, block)
        if not large:
            continue
        width = min(chunk, n - c)
        x0 = whole[:width] if whole is not None else _contiguous(read_span(theta, c, c + width))
        # the chunks at c + m and c + 2 m, each read once: for octaves c + 2 m is the next m's
        # c + m (kept until the m after has used it)
        ahead: dict[int, np.ndarray] = {}
        for m in large:
            stop = min(c + chunk, n - 2 * m)
            if stop > c:
                for start in (c + m, c + 2 * m):
                    if start not in ahead:
                        ahead[start] = _contiguous(read_span(theta, start, min(start + chunk, n)))
                totals[m] += kernel(x0.ctypes.data, ahead[c + m].ctypes.data,
                                    ahead[c + 2 * m].ctypes.data, stop - c, block)
            for start in [s for s in ahead if s < c + 2 * m]:
                del ahead[start]
    return np.array([totals[m] for m in ms], dtype=np.float64)


def increment_error(st: np.ndarray, fir: np.ndarray, d: int, s0: int) -> Blocks:
    """``(stripped[k] - stripped[k - D]) - (fir[k + D] - fir[k])`` for ``k = s0 + D .. n - D``, a
    block at a time (the increments first: small numbers, so nothing large cancels)."""
    k0, stop = s0 + d, st.size - d

    def block(i: int, j: int) -> np.ndarray:
        e = st[k0 + i:k0 + j] - st[k0 - d + i:k0 - d + j]
        e -= fir[k0 + d + i:k0 + d + j] - fir[k0 + i:k0 + j]
        return e

    return Blocks(max(stop - k0, 0), block)


#: A record is static when the standard deviation of its 1 s mean rates (from the FIR angle) is
#: below this, deg/h; only then are Allan deviation and ARW read from it (batch's summary, the
#: report's Allan figure). A turntable moves by deg/s (3600 deg/h), a gyro at rest shows its
#: noise (navigation grade: 0.3 deg/h at 1 s) and the Earth's 15 deg/h constant.
STATIC_RATE_STD_DEG_PER_H = 10.0


def rate_spread_deg_per_h(fir: np.ndarray, fs: float, delay: int,
                          pulse_arcsec: float) -> tuple[float | None, float | None]:
    """Standard deviation and mean of the 1 s mean rates, deg/h (= arcsec/s), from the FIR angle
    settled (from 4 delays on); (None, None) with fewer than three whole seconds.

    >>> rate_spread_deg_per_h(np.arange(40000) * 10.0, 4000.0, 40, 0.466)   # a constant rate
    (0.0, 18640.0)
    """
    step = int(round(fs))
    a = np.asarray(strided(fir, 4 * delay, step), dtype=np.float64)
    if a.size < 4:
        return None, None
    rates = np.diff(a) * pulse_arcsec * fs / step
    return float(np.std(rates)), float(np.mean(rates))
