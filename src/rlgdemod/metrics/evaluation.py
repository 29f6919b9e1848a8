"""Quality metrics of a demodulated ring laser gyro record.

:func:`evaluate` judges a :class:`~rlgdemod.result.DemodResult` (or anything with the same
attributes) in two ways:

* **Against the time-aligned FIR** (the seed paper's own yardstick, no truth needed). The FIR output
  ``fir[k]`` is the low-passed angle of sample ``k - delay``, so ``fir[k + delay]`` is the exact
  low-passed angle of sample ``k``: the *aligned FIR*. The stripping error is
  ``stripped[k] - fir[k + D]``; the D-sample cumulative increment error (the paper's 10 ms increment
  at 4 kHz) is ``(stripped[k] - stripped[k - D]) - (fir[k + D] - fir[k])``; the zero-lag error is
  ``zero_lag[k] - fir[k + D]``.
* **Against a known truth** (simulation or turntable): RMS and max-abs error of ``zero_lag``,
  ``stripped`` and the (delayed) ``fir``; the drift of the zero-lag error; the measured lag of
  ``zero_lag`` and ``fir``; the residual dither at the dither frequency (needs the raw ``counts``).

and, with or without truth, the overlapping Allan deviation of the output rate with the angle random
walk read off at tau = 1 s.

:func:`format_table` prints the result as a plain text table; :func:`oadev` is the Allan deviation
on its own. Everything is pure NumPy; all angles are in pulses unless a name says otherwise.

Units. Angles: pulses and arcsec (``pulse_arcsec`` arcsec per pulse, 0.466 for the seed's gyro).
Rates: deg/h, which is numerically the same as arcsec/s. Angle random walk: deg/sqrt(h). Every key
of the returned dict ends in its unit (``_pulses``, ``_arcsec``, ``_samples``, ``_ms``, ``_s``,
``_hz``, ``_db``, ``_deg_per_h``, ``_deg_per_sqrt_h``); the few keys without one are counts
(``n_...``), names or notes.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["evaluate", "format_table", "oadev", "default_settle_s", "MIN_EVAL_SAMPLES"]

#: Samples that must remain for the FIR comparison after settling and the ``2 * delay`` samples it
#: loses (``delay`` at each end of the increment error).
MIN_EVAL_SAMPLES = 64

#: Shortest default settling span, s.
MIN_SETTLE_S = 0.25

#: Default half-width of the lag search when ``2 * delay`` is smaller, samples.
DEFAULT_MAX_LAG_SAMPLES = 100

#: Length of one spectrum segment for the residual dither, s (1 Hz resolution).
SPECTRUM_SEGMENT_S = 1.0

#: Half-width of the band searched around a given dither frequency, Hz (the dither loop's range).
DITHER_SEARCH_HZ = 10.0

#: Lowest frequency of the search for the dither peak when no frequency is given, Hz.
DITHER_MIN_HZ = 20.0

#: Window of the drift metric at each end of the settled record, s.
DRIFT_WINDOW_S = 1.0

#: The tau at which the angle random walk is read off, s.
ARW_TAU_S = 1.0

# Samples per block of the loops over a long record (the Allan sums, a pass per tau; the lag
# search's correlations, about 3 x max_lag multiply-adds per sample): a block of each slice and of
# the working buffer stays in the CPU cache and no temporary is allocated per block, so the loops
# run at cache speed, not memory speed.
_OADEV_BLOCK_SAMPLES = 1 << 13
_LAG_BLOCK_SAMPLES = 1 << 12
_FFT_BATCH_VALUES = 1 << 18  # spectrum values per batch of segments: the batch stays in cache


def default_settle_s(fs: float, delay: int) -> float:
    """Default settling span: ``max(0.25 s, 4 * delay / fs)``.

    The FIR needs ``2 * delay`` samples to fill its delay line; the Kalman stripper's gains need a
    few tenths of a second to converge from their initial covariance. The span is skipped at the
    start of every metric.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    delay : int
        FIR group delay, samples.

    Returns
    -------
    float
        Settling span, s.

    Examples
    --------
    >>> default_settle_s(4000.0, 40)
    0.25
    >>> default_settle_s(1000.0, 100)
    0.4
    """
    return max(MIN_SETTLE_S, 4.0 * delay / fs)


# --------------------------------------------------------------------------------------------------
# validation


def _check_finite(name: str, a: np.ndarray) -> None:
    """Raise InputError naming the first non-finite sample (and axis) of ``a``."""
    bad = ~np.isfinite(a)
    if not bad.any():
        return
    if a.ndim == 1:
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name} has a non-finite value ({a[i]}) at sample {i}")
    rows = bad.reshape(a.shape[0], -1).any(axis=1)
    i = int(np.flatnonzero(rows)[0])
    j = int(np.flatnonzero(bad.reshape(a.shape[0], -1)[i])[0])
    raise InputError(f"{name} has a non-finite value ({a.reshape(a.shape[0], -1)[i, j]}) "
                     f"at sample {i}, axis {j}")


def _as_angles(name: str, a: Any, shape: tuple | None = None) -> np.ndarray:
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} is not numeric: {exc}") from None
    if arr.ndim not in (1, 2):
        raise InputError(f"{name} must be 1-D (samples,) or 2-D (samples, axes), "
                         f"got shape {arr.shape}")
    if shape is not None and arr.shape != shape:
        if arr.shape[0] != shape[0]:
            raise InputError(f"{name} has {arr.shape[0]} samples, the output has {shape[0]}")
        raise InputError(f"{name} has shape {arr.shape}, the output has shape {shape}")
    _check_finite(name, arr)
    return arr


def _per_axis(value: Any, n_axes: int, name: str) -> list:
    """Broadcast a scalar or a per-axis sequence to a list of ``n_axes`` values."""
    if value is None or np.ndim(value) == 0:
        return [value] * n_axes
    values = list(value)
    if len(values) != n_axes:
        raise InputError(f"{name} has {len(values)} values for {n_axes} axes")
    return values


def _settings_dither_hz(settings: Any, axis: int) -> float | None:
    if isinstance(settings, dict):
        entry = settings
    elif (isinstance(settings, (list, tuple)) and axis < len(settings)
          and isinstance(settings[axis], dict)):
        entry = settings[axis]
    else:
        return None
    value = entry.get("dither_hz")
    if value is None:
        return None
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) and value > 0 else None


# --------------------------------------------------------------------------------------------------
# the building blocks


def _f(x: float) -> float | None:
    """A JSON-safe float: None for NaN or infinity."""
    x = float(x)
    return x if math.isfinite(x) else None


# Samples per block of the statistics and differences formed a block at a time (small enough
# that each block's temporaries come from the allocator's cache, not from fresh pages).
_STATS_BLOCK_SAMPLES = 1 << 13


class _Blocks:
    """A 1-D record formed a block at a time: ``x[i:j]`` is ``block(i, j)``, a new array.

    The errors the metrics are read from (``stripped - aligned FIR`` and so on) are used this way:
    on a long record each full-length temporary costs a pass over memory and, freshly allocated,
    its page faults, which outweigh the arithmetic. ``size`` is the length.
    """

    def __init__(self, size: int, block):
        self.size = int(size)
        self._block = block

    def __getitem__(self, sl: slice) -> np.ndarray:
        i, j, step = sl.indices(self.size)
        if step != 1:
            raise ValueError("only contiguous slices of a _Blocks")
        return self._block(i, max(i, j))

    def whole(self) -> np.ndarray:
        """The whole record as one array, filled a block at a time (one allocation)."""
        out = np.empty(self.size)
        for i in range(0, self.size, _STATS_BLOCK_SAMPLES):
            j = min(i + _STATS_BLOCK_SAMPLES, self.size)
            out[i:j] = self._block(i, j)
        return out


def _difference(a: np.ndarray, b: np.ndarray) -> _Blocks:
    """``a - b`` (equal lengths), a block at a time."""
    return _Blocks(a.size, lambda i, j: a[i:j] - b[i:j])


def _spread_and_peak(e, stat: str) -> tuple[float, float]:
    """``(std or rms, max |e|)`` of every sample of ``e`` (an array or a :class:`_Blocks`).

    In blocks, with no full-length temporary: the std removes the mean first (two passes, as
    ``np.std``), the rms is ``sqrt(mean(e^2))``; NaN if ``e`` is empty.
    """
    n = e.size
    if n == 0:
        return float("nan"), float("nan")
    step = _STATS_BLOCK_SAMPLES
    mean = 0.0
    if stat == "std":
        mean = sum(float(e[i:i + step].sum()) for i in range(0, n, step)) / n
    total, hi, lo = 0.0, -math.inf, math.inf
    for i in range(0, n, step):
        block = e[i:i + step]
        hi, lo = max(hi, float(block.max())), min(lo, float(block.min()))
        dev = block - mean if stat == "std" else block
        total += float(dev @ dev)
    if math.isnan(hi) or math.isnan(lo):
        return float("nan"), float("nan")
    return math.sqrt(total / n), max(hi, -lo)


def _err_stats(e, prefix: str, stat: str, pulse_arcsec: float) -> dict:
    """``{prefix}_{stat}_pulses`` etc.: std or rms, and max abs, in pulses and arcsec."""
    spread, peak = _spread_and_peak(e, stat)
    return {
        f"{prefix}_{stat}_pulses": spread,
        f"{prefix}_{stat}_arcsec": spread * pulse_arcsec,
        f"{prefix}_max_abs_pulses": peak,
        f"{prefix}_max_abs_arcsec": peak * pulse_arcsec,
    }


def _lag_misfit(signals: dict[str, np.ndarray], ref: np.ndarray, start: int,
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
    the window's edges): two passes over the record in cache-sized blocks (the first for ``u``'s
    mean), about 3 x ``max_lag`` multiply-adds per sample and signal, instead of
    ``2 max_lag + 1`` passes. The increments are small numbers (the reference's rate less its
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

    # first pass: u's mean; second: sums of u, u^2, u x increments at lags l (c), and of
    # increments x increments (g, shared by the signals)
    u_mean = {}
    for name, x in signals.items():
        total = 0.0
        for b0 in range(k0, k1, block):
            b1 = min(b0 + block, k1)
            total += float(np.sum(x[b0:b1] - ref[b0:b1]))
        u_mean[name] = total / count
    c = {name: np.zeros(2 * L) for name in signals}  # c[q]: lag l = L - 1 - q
    u_sq = dict.fromkeys(signals, 0.0)
    u_sum = dict.fromkeys(signals, 0.0)
    g = np.zeros(L)  # g[q]: lag l = L - 1 - q
    for b0 in range(k0, k1, block):
        b1 = min(b0 + block, k1)
        w = b1 - b0
        dt = np.diff(ref[b0 - L:b1 + L]) - rate  # increments k = b0 - L + 1 .. b1 + L - 1
        g += np.correlate(dt[:w + L - 1], dt[L - 1:L - 1 + w], "valid")
        rb = ref[b0:b1]
        for name, x in signals.items():
            u = x[b0:b1] - rb
            u -= u_mean[name]
            c[name] += np.correlate(dt, u, "valid")
            u_sq[name] += float(u @ u)
            u_sum[name] += float(u.sum())
    g_lag = g[::-1]  # g_lag[l], l = 0 .. L - 1: sum over the window of dt[k] dt[k - l]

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
        # sum of (u + D'_s - mean(D'_s))^2, less the part of u's rounded mean (u_sum ~ 0)
        var = (u_sq[name] - u_sum[name] ** 2 / count + 2.0 * cross
               - 2.0 * dp_mean * u_sum[name] + spread) / count
        out[name] = _lag_refine_minimum(var, x, ref, k0, k1, shifts,
                                        u_mean[name] + d_mean, block)
    return shifts, out


def _lag_refine_minimum(var: np.ndarray, x: np.ndarray, ref: np.ndarray, k0: int, k1: int,
                        shifts: np.ndarray, means: np.ndarray, block: int) -> np.ndarray:
    """``var`` with its minimum and the minimum's neighbours recomputed directly: the variance of
    ``x[k] - ref[k - s] - means[i]`` over ``k0 .. k1``, one pass per shift. Moves to a neighbour
    that turns out lower, so the result's minimum is a minimum of the direct variances."""
    var = var.copy()
    done: set[int] = set()
    i = int(np.argmin(var))
    buf = np.empty(block)
    while True:
        for idx in (i - 1, i, i + 1):
            if 0 <= idx < var.size and idx not in done:
                s, total = int(shifts[idx]), 0.0
                for b0 in range(k0, k1, block):
                    b1 = min(b0 + block, k1)
                    e = buf[:b1 - b0]
                    np.subtract(x[b0:b1], ref[b0 - s:b1 - s], out=e)
                    e -= means[idx]
                    total += float(e @ e)
                var[idx] = total / (k1 - k0)
                done.add(idx)
        lo = min((idx for idx in (i - 1, i, i + 1) if 0 <= idx < var.size), key=lambda k: var[k])
        if lo == i:
            return var
        i = lo


def _lag_from_misfit(shifts: np.ndarray, var: np.ndarray) -> tuple[float | None, str | None]:
    """The shift minimising :func:`_lag_misfit`'s variance, refined by a parabola.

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


def _too_short_for_lag(n: int, start: int, max_lag: int) -> str:
    return (f"record too short for the lag search over +-{max_lag} samples: need "
            f"{max(start, max_lag) + 3 * max_lag + 1} samples, have {n}")


def _periodic_hann(length: int) -> np.ndarray:
    return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(length) / length)


def _amplitude_spectrum(x: np.ndarray, fs: float, seg_len: int) -> tuple[np.ndarray, np.ndarray]:
    """Segment-averaged Hann amplitude spectrum: a steady sinusoid of amplitude A peaks at A.

    Non-overlapping segments of ``seg_len`` samples, each linearly detrended, Hann windowed and
    zero-padded 4x (scalloping below 0.1 dB); the power is averaged over all segments. The
    segments are processed a few at a time in one reused buffer, so memory stays bounded and the
    batch stays in cache.
    """
    n_seg = x.size // seg_len
    nfft = 1 << int(math.ceil(math.log2(4 * seg_len)))
    window = _periodic_hann(seg_len)
    t = np.arange(seg_len) - 0.5 * (seg_len - 1)
    tt = float(t @ t) if seg_len > 1 else 1.0
    power = np.zeros(nfft // 2 + 1)
    batch = max(1, min(n_seg, _FFT_BATCH_VALUES // nfft))
    work = np.empty((batch, seg_len))
    for b0 in range(0, n_seg, batch):
        b1 = min(b0 + batch, n_seg)
        raw = x[b0 * seg_len:b1 * seg_len].reshape(b1 - b0, seg_len)
        seg = work[:b1 - b0]
        np.subtract(raw, raw.mean(axis=1, keepdims=True), out=seg)
        seg -= np.outer(seg @ t / tt, t)
        seg *= window
        spec = np.fft.rfft(seg, nfft, axis=1).view(np.float64)  # (re, im) pairs
        power += np.einsum("ij,ij->j", spec, spec).reshape(-1, 2).sum(axis=1)
    amp = np.sqrt(power / n_seg) * 2.0 / window.sum()
    return np.fft.rfftfreq(nfft, 1.0 / fs), amp


def _oadev_m_grid(n_angles: int, m_extra: int | None) -> np.ndarray:
    """Averaging factors 1, 2, 4, .. up to ``(n_angles - 1) // 2``, with ``m_extra`` added.

    Octaves (about 3 per decade, the usual Allan grid): each tau costs a pass over the record, so
    a multi-hour record's Allan curve stays at a few dozen passes.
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
    memory stays bounded: one pass per tau, O(N) per tau, O(N log N) for the default octaves.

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
    theta = np.asarray(angle_pulses, dtype=np.float64)
    if theta.ndim != 1:
        raise InputError(f"oadev needs a 1-D angle record, got shape {theta.shape}")
    n = theta.size
    ms = _oadev_m_grid(n, None) if m is None else np.asarray(m, dtype=np.int64).ravel()
    if ms.size and (ms.min() < 1 or 2 * ms.max() > n - 1):
        raise InputError(f"oadev: m must be in 1..{(n - 1) // 2} for {n} angle samples, got "
                         f"{ms.min()}..{ms.max()}")
    sigma = np.empty(ms.size)
    block = min(_OADEV_BLOCK_SAMPLES, max(n, 1))
    later, earlier = np.empty(block), np.empty(block)
    for i, mi in enumerate(ms.tolist()):
        count = n - 2 * mi
        total = 0.0
        for c0 in range(0, count, block):
            c1 = min(c0 + block, count)
            # (theta[k + 2m] - theta[k + m]) - (theta[k + m] - theta[k]): the two m-sample
            # increments first, so a large angle (a counter's start) does not cancel
            d, e = later[:c1 - c0], earlier[:c1 - c0]
            np.subtract(theta[c0 + 2 * mi:c1 + 2 * mi], theta[c0 + mi:c1 + mi], out=d)
            np.subtract(theta[c0 + mi:c1 + mi], theta[c0:c1], out=e)
            d -= e
            total += float(d @ d)
        tau = mi / fs
        sigma[i] = math.sqrt(total / (2.0 * tau * tau * count)) * pulse_arcsec
    return ms / fs, sigma


# --------------------------------------------------------------------------------------------------
# one axis


def _increment_error(st: np.ndarray, fir: np.ndarray, d: int, s0: int) -> _Blocks:
    """``(stripped[k] - stripped[k - D]) - (fir[k + D] - fir[k])`` for ``k = s0 + D .. n - D``, a
    block at a time (the increments first: small numbers, so nothing large cancels)."""
    k0, stop = s0 + d, st.size - d

    def block(i: int, j: int) -> np.ndarray:
        e = st[k0 + i:k0 + j] - st[k0 - d + i:k0 - d + j]
        e -= fir[k0 + d + i:k0 + d + j] - fir[k0 + i:k0 + j]
        return e

    return _Blocks(max(stop - k0, 0), block)


def _vs_fir(zl, fir, st, d, s0, fs, pa, notes) -> dict:
    n = zl.size
    stop = n - d
    aligned = fir[s0 + d:n]
    out = {"n_samples": int(stop - s0)}
    out.update(_err_stats(_difference(st[s0:stop], aligned), "strip_err", "std", pa))
    out["increment_window_samples"] = int(d)
    out["increment_window_ms"] = 1000.0 * d / fs
    inc = _increment_error(st, fir, d, s0)
    out["increment_n_samples"] = int(inc.size)
    out.update(_err_stats(inc, "increment_err", "std", pa))
    out.update(_err_stats(_difference(zl[s0:stop], aligned), "zero_lag_err", "std", pa))
    if d == 0:
        notes.append("FIR delay 0: the increment error is zero by construction")
    return out


def _vs_truth(zl, fir, st, truth, d, s0, fs, pa, max_lag, notes, curves=None) -> dict:
    n = zl.size
    out: dict[str, Any] = {"n_samples": int(n - s0)}
    e_zl = _difference(zl[s0:], truth[s0:])
    out.update(_err_stats(e_zl, "zero_lag_err", "rms", pa))
    out.update(_err_stats(_difference(st[s0:], truth[s0:]), "stripped_err", "rms", pa))
    out.update(_err_stats(_difference(fir[s0:], truth[s0:]), "fir_err", "rms", pa))

    w = min(int(round(DRIFT_WINDOW_S * fs)), e_zl.size // 2)
    drift = float(np.mean(e_zl[-w:]) - np.mean(e_zl[:w]))
    out["drift_window_s"] = w / fs
    out["zero_lag_drift_pulses"] = drift
    out["zero_lag_drift_arcsec"] = drift * pa
    if w < round(DRIFT_WINDOW_S * fs):
        notes.append(f"drift over windows of {w / fs:.3g} s, not {DRIFT_WINDOW_S:g} s: settled "
                     f"record of only {e_zl.size / fs:.3g} s")

    out["lag_search_samples"] = int(max_lag)
    shifts, misfit = _lag_misfit({"zero_lag": zl, "fir": fir}, truth, s0, max_lag)
    if curves is not None:
        curves["lag"] = {"reference": "truth", "shifts": shifts, "variance_pulses2": misfit}
    for name in ("zero_lag", "fir"):
        if misfit is None:
            lag, why = None, _too_short_for_lag(n, s0, max_lag)
        else:
            lag, why = _lag_from_misfit(shifts, misfit[name])
        out[f"{name}_lag_samples"] = lag
        out[f"{name}_lag_ms"] = None if lag is None else 1000.0 * lag / fs
        if why is not None:
            notes.append(f"{name} lag undefined: {why}")
    return out


def _dither(zl, fir, st, counts, truth, d, s0, fs, pa, dither_hz, source, notes,
            curves=None) -> dict:
    n = zl.size
    if truth is not None:
        ref, stop, reference = truth[s0:], n, "truth"
        outputs = {"zero_lag": zl, "stripped": st, "fir": fir}
    else:
        ref, stop, reference = fir[s0 + d:n], n - d, "aligned_fir"
        outputs = {"zero_lag": zl, "stripped": st}
    errs = {name: _difference(x[s0:stop], ref) for name, x in outputs.items()}
    raw = _difference(counts[s0:stop], ref)
    seg_len = min(raw.size, int(round(SPECTRUM_SEGMENT_S * fs)))
    freqs, a_raw = _amplitude_spectrum(raw, fs, seg_len)
    amplitudes = {"raw": a_raw}
    if curves is not None:
        curves["spectrum"] = {"reference": "truth" if truth is not None else "aligned FIR",
                              "seg_len": seg_len, "freq_hz": freqs,
                              "amplitude_pulses": amplitudes}
    if dither_hz is None:
        band = (freqs >= DITHER_MIN_HZ) & (freqs <= 0.98 * fs / 2)
        source = "spectral_peak"
    else:
        band = np.abs(freqs - dither_hz) <= max(DITHER_SEARCH_HZ, 2.0 * fs / seg_len)
    out: dict[str, Any] = {"reference": reference, "nominal_dither_hz": dither_hz,
                           "dither_hz_source": source, "spectrum_resolution_hz": fs / seg_len}
    if not band.any():
        notes.append(f"residual dither: no spectrum bins near {dither_hz} Hz (fs {fs:g} Hz)")
        return out
    idx = np.flatnonzero(band)
    i = int(idx[np.argmax(a_raw[idx])])
    out["dither_peak_hz"] = float(freqs[i])
    out["raw_dither_amplitude_pulses"] = float(a_raw[i])
    out["raw_dither_amplitude_arcsec"] = float(a_raw[i]) * pa
    for name, e in errs.items():
        amplitudes[name] = _amplitude_spectrum(e, fs, seg_len)[1]
        a = float(amplitudes[name][i])
        out[f"{name}_residual_amplitude_pulses"] = a
        out[f"{name}_residual_amplitude_arcsec"] = a * pa
        db = 20.0 * math.log10(a / a_raw[i]) if a > 0 and a_raw[i] > 0 else float("nan")
        out[f"{name}_residual_dither_db"] = _f(db)
        if not math.isfinite(db):
            notes.append(f"{name} residual dither: undefined (amplitude {a:g} pulses, raw "
                         f"{float(a_raw[i]):g} pulses at {float(freqs[i]):.2f} Hz)")
    return out


def _allan(zl, fir, truth, s0, fs, pa, notes, curves=None) -> dict:
    m1 = int(round(ARW_TAU_S * fs))
    signals = {"zero_lag": zl[s0:], "fir": fir[s0:]}
    if truth is not None:
        signals["zero_lag_err"] = zl[s0:] - truth[s0:]
    n = signals["zero_lag"].size
    ms = _oadev_m_grid(n, m1)
    out: dict[str, Any] = {"tau_s": (ms / fs).tolist()}
    have_arw = m1 in set(ms.tolist())
    sigmas = {}
    if curves is not None:
        curves["allan"] = {"m": ms, "pulse_arcsec": pa, "oadev_deg_per_h": sigmas}
    for name, x in signals.items():
        _, sig = oadev(x, fs, pulse_arcsec=pa, m=ms)
        sigmas[name] = sig
        out[f"{name}_oadev_deg_per_h"] = [float(v) for v in sig]
        if have_arw:
            s1 = float(sig[int(np.flatnonzero(ms == m1)[0])])
            out[f"{name}_arw_deg_per_sqrt_h"] = s1 * math.sqrt(m1 / fs / 3600.0)
        else:
            out[f"{name}_arw_deg_per_sqrt_h"] = None
    out["arw_tau_s"] = m1 / fs if have_arw else None
    if not have_arw:
        notes.append(f"ARW: needs at least {2 * m1 + 2} settled samples for tau = {ARW_TAU_S:g} s, "
                     f"have {n}")
    elif n / fs < 10 * ARW_TAU_S:
        notes.append(f"ARW read from only {n / fs:.3g} s of settled record: few averages at "
                     f"tau = {ARW_TAU_S:g} s")
    return out


# --------------------------------------------------------------------------------------------------
# the public entry points


def evaluate(output: Any, truth: Any = None, fs: float | None = None, *, counts: Any = None,
             pulse_arcsec: float = 0.466, settle_s: float | None = None,
             dither_hz: float | list | None = None, max_lag_samples: int | None = None) -> dict:
    """Quality metrics of a demodulated record, with units in every key.

    Parameters
    ----------
    output : DemodResult or object
        Anything with ``zero_lag``, ``fir``, ``stripped`` (pulses, shape ``(n,)`` or
        ``(n, axes)``), ``delay`` (samples) and ``fs`` (Hz; may be absent if ``fs`` is given);
        ``method`` and ``settings`` (a list with one dict per axis) are used when present.
    truth : array_like, optional
        True angle, pulses, same shape as the output. Enables the ``vs_truth`` group and the
        Allan deviation of the zero-lag error.
    fs : float, optional
        Sample rate, Hz, when ``output`` has none. If both are given they must agree.
    counts : array_like, optional
        The raw counter angle (the demodulator's input), pulses, same shape. Enables the residual
        dither (``dither`` group): against ``truth`` if given, else against the aligned FIR.
    pulse_arcsec : float, optional
        Angle of one pulse, arcsec (default 0.466).
    settle_s : float, optional
        Span skipped at the start of every metric, s; default :func:`default_settle_s`,
        ``max(0.25 s, 4 * delay / fs)`` (the FIR's delay line fills and the stripper converges).
    dither_hz : float or sequence of float, optional
        Dither frequency per axis, Hz. Default: ``output.settings[axis]["dither_hz"]``, else the
        strongest spectral peak above 20 Hz of the raw dither. The amplitude is read at the
        strongest peak within +-10 Hz of the given frequency.
    max_lag_samples : int, optional
        Half-width of the lag search, samples; default ``max(100, 2 * delay)``.

    Returns
    -------
    dict
        JSON-serialisable (floats, ints, strings, lists, None; never NaN). Top level:
        ``method``, ``n_axes``, ``n_samples``, ``duration_s``, ``fs_hz``, ``pulse_arcsec``
        (arcsec per pulse), ``fir_delay_samples``, ``fir_delay_ms``, ``settle_samples``,
        ``settle_s`` and ``axes``: a
        list with one dict per axis (one entry for a 1-D output), each holding ``axis`` (index),
        ``notes`` (list of str: what was omitted and why) and the groups:

        ``vs_fir`` (always), over samples ``settle .. n - delay``:
            ``n_samples``; ``strip_err_std_pulses|arcsec``, ``strip_err_max_abs_pulses|arcsec``
            (``stripped[k] - fir[k + D]``); ``increment_window_samples|ms`` (= D),
            ``increment_n_samples``, ``increment_err_std_pulses|arcsec``,
            ``increment_err_max_abs_pulses|arcsec``
            (``(stripped[k] - stripped[k-D]) - (fir[k+D] - fir[k])``, k from ``settle + D``);
            ``zero_lag_err_std_pulses|arcsec``, ``zero_lag_err_max_abs_pulses|arcsec``
            (``zero_lag[k] - fir[k + D]``).
        ``vs_truth`` (with ``truth``), over samples ``settle .. n``:
            ``n_samples``; ``{zero_lag,stripped,fir}_err_rms_pulses|arcsec`` and
            ``..._err_max_abs_pulses|arcsec`` (the fir as output, i.e. delayed);
            ``drift_window_s``, ``zero_lag_drift_pulses|arcsec`` (mean zero-lag error over the
            last window minus over the first; 1 s windows, or half the settled record if shorter);
            ``lag_search_samples``, ``zero_lag_lag_samples|ms``, ``fir_lag_samples|ms``: the shift
            (positive = late) minimising the RMS of ``x[k] - truth[k - shift]`` after removing its
            mean (so a constant offset is not read as a lag), refined by a parabola; None, with a
            note, when the search's RMS curve is flatter than its minimum (a static record, or a
            pure ramp, where offset and lag cannot be told apart) or the minimum is at the edge.
            A truth periodic within the search range makes the lag ambiguous: use motion that is
            not, e.g. a ramp plus a sine.
        ``dither`` (with ``counts``):
            ``reference`` ("truth" or "aligned_fir"), ``nominal_dither_hz`` (the centre of the
            search, None when searched over the whole spectrum), ``dither_hz_source``
            ("argument", "settings", "spectral_peak"), ``spectrum_resolution_hz``,
            ``dither_peak_hz``, ``raw_dither_amplitude_pulses|arcsec`` (of counts - reference),
            ``{zero_lag,stripped[,fir]}_residual_amplitude_pulses|arcsec`` and
            ``..._residual_dither_db`` = 20 log10(A_err / A_raw) at the peak (negative: below the
            raw dither). Amplitude spectra: 1 s Hann segments, averaged. A residual at the noise
            floor reads as the floor (an upper bound).
        ``allan`` (always):
            ``tau_s`` (list, octave-spaced: ``2**k / fs``, plus exactly 1 s);
            ``zero_lag_oadev_deg_per_h``, ``fir_oadev_deg_per_h`` and, with ``truth``,
            ``zero_lag_err_oadev_deg_per_h`` (lists: overlapping Allan deviation of the rate,
            deg/h = arcsec/s); ``..._arw_deg_per_sqrt_h`` = sigma(1 s) * sqrt(1 s in h)
            = sigma(1 s) / 60; ``arw_tau_s``. None when the settled record is under ~2 s.
            White angle noise sigma_theta (quantisation, stripping error) still adds about
            sqrt(3) sigma_theta / tau at 1 s, so the zero-lag ARW reads above the fir's.

    Raises
    ------
    InputError
        Missing attributes, shapes that do not match (the message gives both), non-finite
        values (the message names the array, first sample and axis), or a record shorter than
        ``settle + 2 * delay + 64`` samples (the message says how many are needed).

    Examples
    --------
    A perfect zero-lag output and an FIR exactly ``delay`` samples late, on a ramp plus a sine:

    >>> import numpy as np
    >>> from rlgdemod.result import DemodResult
    >>> fs, d = 4000.0, 40
    >>> k = np.arange(8000)
    >>> def angle(k):  # pulses
    ...     return 0.5 * k + 200.0 * np.sin(2 * np.pi * 2.0 * k / fs)
    >>> truth = angle(k)
    >>> out = DemodResult(zero_lag=truth.copy(), fir=angle(k - d), stripped=truth + 0.25,
    ...                   gains=np.zeros((k.size, 2)), fs=fs, delay=d)
    >>> m = evaluate(out, truth)
    >>> m["settle_s"], m["fir_delay_ms"]
    (0.25, 10.0)
    >>> ax = m["axes"][0]
    >>> vf = ax["vs_fir"]
    >>> round(vf["strip_err_max_abs_pulses"], 9), vf["increment_err_max_abs_pulses"]
    (0.25, 0.0)
    >>> vt = ax["vs_truth"]
    >>> round(vt["fir_lag_samples"], 3), abs(vt["zero_lag_lag_samples"]) < 1e-3
    (40.0, True)
    >>> print(format_table(m).splitlines()[0])
    rlgdemod evaluate: method kalman, 1 axis, 8000 samples = 2 s at 4000 Hz
    """
    return _evaluate_with_curves(output, truth, fs, counts=counts, pulse_arcsec=pulse_arcsec,
                                 settle_s=settle_s, dither_hz=dither_hz,
                                 max_lag_samples=max_lag_samples)[0]


def _evaluate_with_curves(output: Any, truth: Any = None, fs: float | None = None, *,
                          counts: Any = None, pulse_arcsec: float = 0.466,
                          settle_s: float | None = None, dither_hz: float | list | None = None,
                          max_lag_samples: int | None = None) -> tuple[dict, list[dict]]:
    """:func:`evaluate`, and per axis the curves its numbers were read from.

    For the report, whose figures draw these curves: computed once, not again for the figures.
    Each axis's dict holds ``settle`` and ``max_lag`` (samples) and, when computed: ``lag`` (with a
    truth: ``shifts`` and ``variance_pulses2``, name -> the misfit of :func:`_lag_misfit`),
    ``spectrum`` (with counts: ``freq_hz``, ``seg_len``, ``reference`` and
    ``amplitude_pulses``, name -> the amplitude spectrum) and ``allan`` (``m``, ``pulse_arcsec``
    and ``oadev_deg_per_h``, name -> the Allan deviation on those m).
    """
    for attr in ("zero_lag", "fir", "stripped", "delay"):
        if not hasattr(output, attr):
            raise InputError(f"output has no attribute '{attr}' (expected a DemodResult)")
    zl = _as_angles("zero_lag", output.zero_lag)
    shape = zl.shape
    fir = _as_angles("fir", output.fir, shape)
    st = _as_angles("stripped", output.stripped, shape)
    tr = None if truth is None else _as_angles("truth", truth, shape)
    ct = None if counts is None else _as_angles("counts", counts, shape)

    own_fs = getattr(output, "fs", None)
    if fs is None:
        fs = own_fs
    elif own_fs is not None and not math.isclose(float(fs), float(own_fs), rel_tol=1e-9):
        raise InputError(f"fs = {fs} Hz given, but the output says {own_fs} Hz")
    if fs is None:
        raise InputError("no sample rate: the output has no fs; pass fs (Hz)")
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"fs must be a positive number of Hz, got {fs}")
    delay = output.delay
    if isinstance(delay, (float, np.floating)) and float(delay).is_integer():
        delay = int(delay)
    if not isinstance(delay, (int, np.integer)) or isinstance(delay, bool) or delay < 0:
        raise InputError(f"delay must be a non-negative whole number of samples, got {delay!r}")
    delay = int(delay)
    pa = float(pulse_arcsec)
    if not (math.isfinite(pa) and pa > 0):
        raise InputError(f"pulse_arcsec must be a positive number of arcsec, got {pulse_arcsec}")

    if settle_s is None:
        settle_s = default_settle_s(fs, delay)
    settle_s = float(settle_s)
    if not (math.isfinite(settle_s) and settle_s >= 0):
        raise InputError(f"settle_s must be >= 0 s, got {settle_s}")
    s0 = int(math.ceil(settle_s * fs - 1e-9))
    n = shape[0]
    need = s0 + 2 * delay + MIN_EVAL_SAMPLES
    if n < need:
        raise InputError(f"record too short for the metrics: {n} samples, need at least {need} "
                         f"(settling {s0} + 2 x FIR delay {delay} + {MIN_EVAL_SAMPLES}); a shorter "
                         f"settle_s lowers the need")
    if max_lag_samples is None:
        max_lag = max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay)
    else:
        max_lag = int(max_lag_samples)
        if max_lag < 1:
            raise InputError(f"max_lag_samples must be >= 1, got {max_lag_samples}")

    two_d = zl.ndim == 2
    n_axes = shape[1] if two_d else 1
    settings = getattr(output, "settings", None)
    given = _per_axis(dither_hz, n_axes, "dither_hz")

    def col(a, j):
        return None if a is None else (a[:, j] if two_d else a)

    axes, curves = [], []
    for j in range(n_axes):
        notes: list[str] = []
        axis_curves: dict[str, Any] = {"settle": s0, "max_lag": max_lag}
        zj, fj, sj, tj, cj = col(zl, j), col(fir, j), col(st, j), col(tr, j), col(ct, j)
        entry: dict[str, Any] = {"axis": j}
        entry["vs_fir"] = _vs_fir(zj, fj, sj, delay, s0, fs, pa, notes)
        if tj is not None:
            entry["vs_truth"] = _vs_truth(zj, fj, sj, tj, delay, s0, fs, pa, max_lag, notes,
                                          axis_curves)
        else:
            notes.append("no truth: vs_truth metrics omitted")
        if cj is not None:
            fd, source = given[j], "argument"
            if fd is None:
                fd, source = _settings_dither_hz(settings, j), "settings"
            if fd is not None:
                fd = float(fd)
                if not (math.isfinite(fd) and fd > 0):
                    raise InputError(f"dither_hz must be a positive number of Hz, got {fd}")
            entry["dither"] = _dither(zj, fj, sj, cj, tj, delay, s0, fs, pa, fd, source, notes,
                                      axis_curves)
        else:
            notes.append("no raw counts: residual dither omitted")
        entry["allan"] = _allan(zj, fj, tj, s0, fs, pa, notes, axis_curves)
        entry["notes"] = notes
        axes.append(entry)
        curves.append(axis_curves)

    metrics = {
        "method": str(getattr(output, "method", "unknown")),
        "n_axes": int(n_axes),
        "n_samples": int(n),
        "duration_s": n / fs,
        "fs_hz": fs,
        "pulse_arcsec": pa,
        "fir_delay_samples": delay,
        "fir_delay_ms": 1000.0 * delay / fs,
        "settle_samples": s0,
        "settle_s": s0 / fs,
        "axes": axes,
    }
    return metrics, curves


_UNITS = (  # key suffix -> unit shown, longest first
    ("_deg_per_sqrt_h", "deg/sqrt(h)"),
    ("_deg_per_h", "deg/h"),
    ("_pulses", "pulses"),
    ("_arcsec", "arcsec"),
    ("_samples", "samples"),
    ("_ms", "ms"),
    ("_hz", "Hz"),
    ("_db", "dB"),
    ("_s", "s"),
)

_GROUPS = (
    ("vs_fir", "against the time-aligned FIR (fir[k + delay])"),
    ("vs_truth", "against the truth"),
    ("dither", "residual dither"),
    ("allan", "Allan deviation of the rate"),
)


def _split_unit(key: str) -> tuple[str, str]:
    if key == "n_samples" or key.endswith("_n_samples"):
        return key, "count"
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return key[: -len(suffix)], unit
    return key, ""


def _cell(v: Any) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.4g}"
    return str(v)


def format_table(metrics: dict) -> str:
    """A plain text table of :func:`evaluate`'s metrics, one row per scalar, one column per axis.

    Lists (the Allan deviation curve) are left out; they are data for a plot. Every row carries its
    unit; "n/a" marks a metric that could not be computed (the notes at the end say why).

    Parameters
    ----------
    metrics : dict
        The result of :func:`evaluate`.

    Returns
    -------
    str
        The table, lines separated by newlines, no trailing newline.

    Examples
    --------
    >>> m = {"method": "fir", "n_axes": 1, "n_samples": 4000, "duration_s": 1.0, "fs_hz": 4000.0,
    ...      "pulse_arcsec": 0.466, "fir_delay_samples": 40, "fir_delay_ms": 10.0,
    ...      "settle_samples": 1000, "settle_s": 0.25,
    ...      "axes": [{"axis": 0, "vs_fir": {"strip_err_std_pulses": 0.5}, "notes": ["a note"]}]}
    >>> print(format_table(m))
    rlgdemod evaluate: method fir, 1 axis, 4000 samples = 1 s at 4000 Hz
    FIR delay 40 samples = 10 ms; settling 0.25 s = 1000 samples skipped; 0.466 arcsec/pulse
    <BLANKLINE>
    metric         unit    axis 0
    -------------  ------  ------
    against the time-aligned FIR (fir[k + delay])
    strip_err_std  pulses  0.5
    <BLANKLINE>
    notes:
      axis 0: a note
    """
    axes = metrics.get("axes", [])
    n_axes = len(axes)
    head = [
        f"rlgdemod evaluate: method {metrics.get('method', '?')}, {n_axes} "
        f"{'axis' if n_axes == 1 else 'axes'}, {_cell(metrics.get('n_samples'))} samples = "
        f"{_cell(metrics.get('duration_s'))} s at {_cell(metrics.get('fs_hz'))} Hz",
        f"FIR delay {_cell(metrics.get('fir_delay_samples'))} samples = "
        f"{_cell(metrics.get('fir_delay_ms'))} ms; settling {_cell(metrics.get('settle_s'))} s = "
        f"{_cell(metrics.get('settle_samples'))} samples skipped; "
        f"{_cell(metrics.get('pulse_arcsec'))} arcsec/pulse",
    ]
    rows: list[tuple[str, ...] | str] = []
    for group, title in _GROUPS:
        keys: list[str] = []
        for ax in axes:
            for key, value in ax.get(group, {}).items():
                if not isinstance(value, (list, tuple, dict)) and key not in keys:
                    keys.append(key)
        if not keys:
            continue
        rows.append(title)
        for key in keys:
            label, unit = _split_unit(key)
            cells = [_cell(ax.get(group, {}).get(key)) if key in ax.get(group, {}) else "-"
                     for ax in axes]
            rows.append((label, unit, *cells))
    header = ("metric", "unit", *[f"axis {ax.get('axis', i)}" for i, ax in enumerate(axes)])
    table = [r for r in rows if isinstance(r, tuple)]
    widths = [max(len(str(r[c])) for r in [header, *table]) for c in range(len(header))]

    def line(r):
        return "  ".join(str(c).ljust(w) for c, w in zip(r, widths)).rstrip()

    out = [*head, "", line(header), line(tuple("-" * w for w in widths))]
    out += [r if isinstance(r, str) else line(r) for r in rows]
    notes = [(ax.get("axis", i), note) for i, ax in enumerate(axes) for note in ax.get("notes", [])]
    if notes:
        out += ["", "notes:"] + [f"  axis {a}: {note}" for a, note in notes]
    return "\n".join(out)
