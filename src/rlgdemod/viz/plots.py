"""The seed paper's figures (2-6) and more, computed on any demodulated record.

Every figure comes in two steps, so that what is drawn can be checked against the numbers:

* ``figure_data_<name>(a)`` computes, at full resolution, everything the figure shows (a dict of
  arrays and numbers, angles in pulses) from one axis of a record, an :class:`AxisData`;
* ``plot_<name>(data)`` draws that dict on a new :class:`matplotlib.figure.Figure` and returns it.

:func:`make_figure` does both. Figures use matplotlib's object API only (no ``pyplot`` state, no
backend choice: the command line chooses Agg). Long series are drawn through :func:`envelope`, a
min/max envelope per pixel column, so a one-hour record draws as fast as a one-second one and no
peak is lost; the data dicts keep every sample, and every number is computed from every sample.

The figures (``FIGURES``), for one axis:

==================  ===========================================================================
``raw``             Fig. 2: the raw counter angle and the dither amount (counts - stripped)
``gains``           Fig. 3: the stripper's gains w1, w2 as they track
``strip_error``     Fig. 4: the stripping error against the time-aligned FIR, +-1 pulse band
``increment_error`` Fig. 5: the D-sample (10 ms) cumulative increment error
``tracking``        Fig. 6: zero-latency output against the FIR, (a) whole, (b) 0.1 s detail
                    during the fastest rotation, (c) the error in that detail
``spectrum``        amplitude spectrum of the dither before (counts) and after demodulation
``allan``           overlapping Allan deviation of the rate
``lag``             the lag found by alignment (RMS misfit against the shift)
``truth_error``     with a truth: the error of each output against it
==================  ===========================================================================

and, overlaying several methods (:func:`make_compare_figure`, ``COMPARE_FIGURES``): ``cmp_detail``,
``cmp_error``, ``cmp_spectrum``, ``cmp_allan``, ``cmp_lag``, ``cmp_gains``.

The numbers follow :func:`rlgdemod.metrics.evaluation.evaluate` exactly (same settling span, same aligned
FIR, same spectrum, Allan deviation and lag search), so each figure can be checked against its
metrics table: e.g. ``figure_data_strip_error(a)["err"].std()`` is the table's ``strip_err_std``.

Examples
--------
>>> import numpy as np
>>> from rlgdemod import demodulate
>>> from rlgdemod.viz.plots import axis_data, figure_data_strip_error, make_figure
>>> k = np.arange(8000)
>>> counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
>>> out = demodulate(counts, fs=4000.0)
>>> a = axis_data(counts, out)
>>> d = figure_data_strip_error(a)
>>> d["t_s"].size == d["err"].size == 8000 - a.settle - a.delay
True
>>> fig, data = make_figure("strip_error", a)
>>> fig.axes[0].get_ylabel()
'stripping error, pulses'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import (ARW_TAU_S, DEFAULT_MAX_LAG_SAMPLES, SPECTRUM_SEGMENT_S, _amplitude_spectrum,
                       _difference, _increment_error, _lag_from_misfit, _lag_misfit,
                       _oadev_m_grid, _spread_and_peak, default_settle_s, oadev)

try:
    from matplotlib.figure import Figure
    from matplotlib.ticker import FuncFormatter
except ImportError as exc:  # pragma: no cover - exercised by a test with matplotlib hidden
    raise ImportError('the report needs matplotlib: pip install "rlgdemod[plot]"') from exc

__all__ = ["AxisData", "axis_data", "envelope", "make_figure", "make_compare_figure", "FIGURES",
           "COMPARE_FIGURES", "DECIMATE_ABOVE", "ENVELOPE_BUCKETS", "DETAIL_S"]

#: Series longer than this are drawn through a min/max envelope, points.
DECIMATE_ABOVE = 20_000

#: Buckets (about one per pixel column of a figure's axes) of the min/max envelope.
ENVELOPE_BUCKETS = 1_000

#: Length of the detail window of Fig. 6 (b), (c), s.
DETAIL_S = 0.1

#: The band drawn around the stripping and zero-lag errors (Fig. 4, 6c), pulses.
PULSE_BAND = 1.0

#: The band drawn around the increment error (Fig. 5), pulses (the paper's +-2).
INCREMENT_BAND = 2.0

WIDTH_IN, DPI = 9.0, 110
_C_ZL, _C_FIR, _C_ST, _C_RAW, _C_LATE, _C_TRUTH = "C0", "C1", "C2", "0.35", "0.55", "k"


# --------------------------------------------------------------------------------------------------
# the data of one axis


@dataclass
class AxisData:
    """One gyro axis of a demodulated record: what every figure is computed from.

    Attributes
    ----------
    counts : ndarray
        The demodulator's input, unwrapped counts, pulses (float64).
    zero_lag, fir, stripped : ndarray
        The result's outputs, pulses.
    gains : ndarray, shape (n, 2)
        The stripper's gains w1, w2.
    truth : ndarray or None
        The true angle, pulses.
    fs : float
        Sample rate, Hz.
    delay : int
        The FIR's delay D, samples.
    settle : int
        Samples skipped at the start of every metric (as :func:`rlgdemod.metrics.evaluation.evaluate`).
    pulse_arcsec : float
        Angle of one pulse, arcsec.
    max_lag : int
        Half-width of the lag search, samples.
    axis : int
        The axis index.
    method : str
        The method that produced the result.
    dither_hz : float or None
        The nominal dither frequency from the settings, Hz.
    curves : dict or None
        The curves :func:`rlgdemod.metrics.evaluation.evaluate` read this axis's metrics from (lag misfit,
        spectra, Allan deviation), when the report computed them: the figures draw these instead
        of computing them again. Used only when their settling span and lag search are this
        axis's.
    """

    counts: np.ndarray
    zero_lag: np.ndarray
    fir: np.ndarray
    stripped: np.ndarray
    gains: np.ndarray
    truth: np.ndarray | None
    fs: float
    delay: int
    settle: int
    pulse_arcsec: float
    max_lag: int
    axis: int = 0
    method: str = "kalman"
    dither_hz: float | None = None
    curves: dict | None = field(default=None, repr=False)
    _times: np.ndarray | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def n(self) -> int:
        return int(self.zero_lag.size)

    def t(self, start: int = 0, stop: int | None = None) -> np.ndarray:
        """Sample times of samples ``start .. stop``, s: a read-only view of one array of all the
        sample times, computed once per axis (each figure needs some)."""
        if self._times is None or self._times.size != self.n:
            self._times = np.arange(self.n, dtype=np.float64) / self.fs
            self._times.flags.writeable = False
        return self._times[start:stop]

    @property
    def aligned_fir(self) -> np.ndarray:
        """``fir[k + D]`` for ``k = 0 .. n - D``: the exact low-passed angle of sample ``k``."""
        return self.fir[self.delay:]


def _column(a, axis: int, n_axes: int, name: str) -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if n_axes == 1 and arr.ndim == 1:
        return arr
    if arr.ndim == 2 and arr.shape[1] == n_axes:
        return arr[:, axis]
    if n_axes == 1 and arr.ndim == 2 and arr.shape[1] == 1:
        return arr[:, 0]
    raise InputError(f"{name} has shape {arr.shape}, expected ({arr.shape[0]},) or "
                     f"({arr.shape[0]}, {n_axes}) like the result")


def axis_data(counts, result, truth=None, axis: int = 0, *, pulse_arcsec: float = 0.466,
              settle_s: float | None = None, max_lag_samples: int | None = None,
              metrics: dict | None = None, curves: dict | None = None) -> AxisData:
    """One axis of a record, ready for the figures.

    Parameters
    ----------
    counts : array_like
        The unwrapped counts the result was computed from (pulses), shape like ``result.zero_lag``.
    result : DemodResult
        The demodulation.
    truth : array_like, optional
        The true angle, pulses, same shape.
    axis : int
        Which axis (column).
    pulse_arcsec : float
        Angle of one pulse, arcsec.
    settle_s, max_lag_samples : optional
        As :func:`rlgdemod.metrics.evaluation.evaluate` (default: its defaults).
    metrics : dict, optional
        :func:`rlgdemod.metrics.evaluation.evaluate`'s result for this record: its settling span, pulse
        size and lag search are used, so the figures show what the table measured.
    curves : dict, optional
        This axis's curves from the evaluation that gave ``metrics`` (the report's
        ``rlgdemod.metrics.evaluation._evaluate_with_curves``): the figures draw them instead of computing
        them again (see :class:`AxisData`).
    """
    n_axes = result.n_axes if hasattr(result, "n_axes") else (
        1 if np.ndim(result.zero_lag) == 1 else np.shape(result.zero_lag)[1])
    if not 0 <= axis < n_axes:
        raise InputError(f"axis {axis} out of range: the result has {n_axes} axes")
    zl = _column(result.zero_lag, axis, n_axes, "zero_lag")
    n = zl.size
    cols = {name: _column(getattr(result, name), axis, n_axes, name)
            for name in ("fir", "stripped")}
    ct = _column(counts, axis, n_axes, "counts")
    tr = None if truth is None else _column(truth, axis, n_axes, "truth")
    for name, arr in (("counts", ct), ("truth", tr), *cols.items()):
        if arr is not None and arr.size != n:
            raise InputError(f"{name} has {arr.size} samples, the result has {n}")
    g = np.asarray(result.gains, dtype=np.float64)
    gains = (g if g.ndim == 2 else g[:, axis, :]) if g.size else np.zeros((n, 2))
    fs, delay = float(result.fs), int(result.delay)
    if metrics is not None:
        pulse_arcsec = float(metrics.get("pulse_arcsec", pulse_arcsec))
        settle = int(metrics["settle_samples"])
        vt = metrics["axes"][axis].get("vs_truth", {})
        max_lag = int(vt.get("lag_search_samples") or max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay))
    else:
        s = default_settle_s(fs, delay) if settle_s is None else float(settle_s)
        settle = int(math.ceil(s * fs - 1e-9))
        max_lag = (max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay) if max_lag_samples is None
                   else int(max_lag_samples))
    settings = getattr(result, "settings", None) or []
    entry = settings[axis] if axis < len(settings) and isinstance(settings[axis], dict) else {}
    dither_hz = entry.get("dither_hz")
    return AxisData(counts=ct, zero_lag=zl, fir=cols["fir"], stripped=cols["stripped"],
                    gains=gains, truth=tr, fs=fs, delay=delay, settle=settle,
                    pulse_arcsec=float(pulse_arcsec), max_lag=max_lag, axis=axis,
                    method=str(getattr(result, "method", "unknown")),
                    dither_hz=None if dither_hz is None else float(dither_hz), curves=curves)


def _shared(a: AxisData, kind: str) -> dict | None:
    """The evaluation's curve ``kind`` for this axis, if it used this axis's settling span and lag
    search (else the figure computes its own)."""
    c = a.curves
    if not c or kind not in c or c.get("settle") != a.settle or c.get("max_lag") != a.max_lag:
        return None
    return c[kind]


# --------------------------------------------------------------------------------------------------
# drawing helpers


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


def _line(ax, x, y, *args, **kwargs):
    xd, yd = envelope(x, y)
    return ax.plot(xd, yd, *args, **kwargs)


def _figure(rows: int = 1, height: float = 3.4, **grid) -> tuple[Figure, Any]:
    fig = Figure(figsize=(WIDTH_IN, height), dpi=DPI, layout="constrained")
    axes = fig.subplots(rows, 1, squeeze=False, **grid)[:, 0]
    return fig, axes


def _arcsec_axis(ax, pa: float, label: str = "arcsec"):
    """A right-hand axis in arcsec for a left axis in pulses."""
    sec = ax.secondary_yaxis("right", functions=(lambda p: p * pa, lambda s: s / pa))
    sec.set_ylabel(label)
    return sec


def _plain_ticks(ax):
    """Whole-pulse tick labels with thousands separators (no "1e6" offset above the axis)."""
    ax.yaxis.set_major_formatter(FuncFormatter(
        lambda v, _: f"{v:,.0f}" if abs(v) >= 1000 else f"{v:g}"))


def _degree_axis(ax, pa: float):
    sec = ax.secondary_yaxis("right", functions=(lambda p: p * pa / 3600.0,
                                                 lambda d: d * 3600.0 / pa))
    sec.set_ylabel("deg")
    return sec


def _angle_axis(ax, pa: float, span_pulses: float):
    """arcsec on the right for small angles, degrees for large ones (over 1 deg)."""
    return (_degree_axis if span_pulses * pa > 3600.0 else _arcsec_axis)(ax, pa)


def _settle_mark(ax, t_s: float):
    ax.axvline(t_s, color="0.5", lw=0.8, ls=":")
    ax.text(t_s, 0.02, " settled: metrics from here", transform=ax.get_xaxis_transform(),
            ha="left", va="bottom", fontsize=8, color="0.35")


def _band(ax, half: float, label: str | None = None):
    ax.axhspan(-half, half, color="C2", alpha=0.12, lw=0, label=label)
    for v in (-half, half):
        ax.axhline(v, color="C2", lw=0.8, ls="--")


def _stat_box(ax, text: str, loc: str = "upper right"):
    x, ha = (0.99, "right") if "right" in loc else (0.01, "left")
    y, va = (0.97, "top") if "upper" in loc else (0.03, "bottom")
    ax.text(x, y, text, transform=ax.transAxes, ha=ha, va=va, fontsize=8.5,
            bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.7", alpha=0.9))


def _sym_ylim(ax, peak: float, floor: float, headroom: float = 1.75):
    """Limits symmetric about 0 covering +-``peak`` (the largest |value| drawn, already computed
    with the figure's statistics), with room above for the legend."""
    m = max(peak if np.isfinite(peak) else 0.0, floor)
    ax.set_ylim(-1.15 * m, headroom * m)


def _legend(ax, **kw):
    kw.setdefault("loc", "upper left")
    kw.setdefault("fontsize", 8.5)
    kw.setdefault("ncols", 2)
    return ax.legend(**kw)


def _tag(data: dict) -> str:
    return f" (axis {data['axis']})" if data.get("axis") else ""


def _fmt(v: float | None, unit: str = "", digits: int = 3) -> str:
    if v is None or not np.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}{(' ' + unit) if unit else ''}"


# --------------------------------------------------------------------------------------------------
# Fig. 2: raw angle and dither amount


def figure_data_raw(a: AxisData) -> dict:
    """Fig. 2: ``counts`` (raw angle) and the dither amount ``counts - stripped``, pulses."""
    dither = a.counts - a.stripped
    st = dither[a.settle:]
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "t_s": a.t(), "raw": a.counts,
            "dither": dither, "settle_s": a.settle / a.fs,
            "dither_peak_pulses": max(float(st.max()), -float(st.min())) if st.size
            else float("nan")}


def plot_raw(d: dict) -> Figure:
    fig, (ax1, ax2) = _figure(2, 5.0, sharex=True)
    pa = d["pulse_arcsec"]
    _line(ax1, d["t_s"], d["raw"], color=_C_RAW, lw=0.7, label="raw counter angle")
    ax1.set_ylabel("raw angle, pulses")
    _plain_ticks(ax1)
    span = float(np.ptp(d["raw"])) if d["raw"].size else 0.0
    _angle_axis(ax1, pa, span)
    ax1.legend(loc="upper left", fontsize=8.5)
    ax1.set_title(f"Fig. 2: gyro raw output angle and dither amount{_tag(d)}")
    _line(ax2, d["t_s"], d["dither"], color="C3", lw=0.5,
          label="dither amount (counts - stripped)")
    ax2.set_ylabel("dither, pulses")
    _arcsec_axis(ax2, pa)
    _settle_mark(ax2, d["settle_s"])
    ax2.set_xlabel("time, s")
    ax2.legend(loc="upper left", fontsize=8.5)
    _stat_box(ax2, f"settled peak |dither| {_fmt(d['dither_peak_pulses'], 'pulses', 4)}")
    return fig


# --------------------------------------------------------------------------------------------------
# Fig. 3: gains


#: Names of a method's two gains when they are not the paper's w1, w2.
GAIN_NAMES = {"notch": ("c", "rho"),
              "kalman-iq": ("dither phasor I, pulses", "dither phasor Q, pulses")}


def has_gains(a: AxisData) -> bool:
    """Whether the method reports gains (fir and integer-period give NaN: nothing to draw)."""
    return bool(np.isfinite(a.gains).any())


def figure_data_gains(a: AxisData) -> dict:
    """Fig. 3: the stripper's two gains over the whole record (dimensionless): w1, w2 on the
    reference y(k), y(k-1) (notch: its lattice's c and rho). ``w1``, ``w2`` hold them whatever
    their names (``names``)."""
    last = _last_finite_row(a.gains)
    return {"axis": a.axis, "t_s": a.t(), "w1": a.gains[:, 0], "w2": a.gains[:, 1],
            "names": GAIN_NAMES.get(a.method, ("w1", "w2")), "method": a.method,
            "settle_s": a.settle / a.fs, "w1_final": float(last[0]), "w2_final": float(last[1])}


def _finite_range(y: np.ndarray) -> tuple[float, float] | None:
    """(min, max) of the finite values of ``y``, None if there are none (two passes and no copy
    when every value is finite, the usual case)."""
    if y.size == 0:
        return None
    lo, hi = float(y.min()), float(y.max())
    if not (math.isfinite(lo) and math.isfinite(hi)):  # NaN or infinities: the slow way
        y = y[np.isfinite(y)]
        if y.size == 0:
            return None
        lo, hi = float(y.min()), float(y.max())
    return lo, hi


def _last_finite_row(g: np.ndarray) -> np.ndarray:
    """The last row of ``g`` (n, 2) with both values finite (NaN if none), read from the end in
    blocks: usually the very last row, without a pass over the record."""
    step = 1 << 12
    for stop in range(g.shape[0], 0, -step):
        rows = g[max(stop - step, 0):stop]
        ok = np.flatnonzero(np.isfinite(rows).all(axis=1))
        if ok.size:
            return rows[ok[-1]]
    return np.full(2, np.nan)


def _settled_ylim(ax, t, y, settle_s: float):
    """Limits covering the settled part of ``y`` (``t`` ascending); says so when the start goes
    beyond them."""
    i0 = int(np.searchsorted(t, settle_s))
    settled = _finite_range(y[i0:])
    if settled is None:
        return
    lo, hi = settled
    pad = max(0.25 * (hi - lo), 1e-3 * max(abs(lo), abs(hi)), 1e-9)
    ax.set_ylim(lo - pad, hi + 2.2 * pad)
    start = _finite_range(y[:i0])  # the whole record's range: the start's with the settled one
    y_lo, y_hi = (lo, hi) if start is None else (min(lo, start[0]), max(hi, start[1]))
    if y_lo < lo - pad or y_hi > hi + 2.2 * pad:
        ax.text(0.01, 0.02, f"initial transient clipped (from {y_lo:.3g} to {y_hi:.3g})",
                transform=ax.transAxes, fontsize=8, color="0.3", ha="left", va="bottom",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))


def plot_gains(d: dict) -> Figure:
    fig, axes = _figure(2, 4.8, sharex=True)
    for ax, key, name, color in zip(axes, ("w1", "w2"), d["names"], ("C0", "C3")):
        _line(ax, d["t_s"], d[key], color=color, lw=1.0,
              label=f"{name} (final {d[key + '_final']:.5g})")
        _settled_ylim(ax, d["t_s"], d[key], d["settle_s"])
        ax.axvline(d["settle_s"], color="0.5", lw=0.8, ls=":")
        ax.set_ylabel(name if "pulses" in name else f"{name} (dimensionless)")
        ax.grid(alpha=0.3)
        _legend(ax, loc="upper right")
    axes[0].text(d["settle_s"], 0.98, " settled", transform=axes[0].get_xaxis_transform(),
                 ha="left", va="top", fontsize=8, color="0.35")
    axes[1].set_xlabel("time, s")
    n1, n2 = d["names"]
    what = "on y(k), y(k-1)" if d["names"] == ("w1", "w2") else f"(method {d['method']})"
    axes[0].set_title(f"Fig. 3: dither stripping gains {n1}, {n2} {what}{_tag(d)}")
    return fig


# --------------------------------------------------------------------------------------------------
# Fig. 4: stripping error


def figure_data_strip_error(a: AxisData) -> dict:
    """Fig. 4: ``stripped[k] - fir[k + D]`` over the settled samples ``settle .. n - D``."""
    s0, stop = a.settle, a.n - a.delay
    err = a.stripped[s0:stop] - a.aligned_fir[s0:]
    std, peak = _spread_and_peak(err, "std")  # as the metrics table, over every sample
    within = np.count_nonzero((err >= -PULSE_BAND) & (err <= PULSE_BAND)) / err.size
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay,
            "t_s": a.t(s0, stop), "err": err, "std_pulses": std, "max_abs_pulses": peak,
            "within_band": within, "band_pulses": PULSE_BAND}


def _error_in_band(d: dict, *, band_label: str, color: str, label: str, ylabel: str, title: str,
                   stats: str) -> Figure:
    """An error over time against its +- band (Figs. 4 and 5), pulses with arcsec on the right."""
    fig, (ax,) = _figure(1, 3.4)
    _band(ax, d["band_pulses"], band_label)
    _line(ax, d["t_s"], d["err"], color=color, lw=0.5, label=label)
    ax.set_xlabel("time, s")
    ax.set_ylabel(ylabel)
    _arcsec_axis(ax, d["pulse_arcsec"])
    _sym_ylim(ax, d["max_abs_pulses"], 1.2 * d["band_pulses"])
    _legend(ax)
    ax.set_title(title)
    _stat_box(ax, stats)
    return fig


def plot_strip_error(d: dict) -> Figure:
    pa = d["pulse_arcsec"]
    return _error_in_band(
        d, band_label=f"+-{d['band_pulses']:g} pulse", color="C0", label="stripped - FIR(k + D)",
        ylabel="stripping error, pulses",
        title=f"Fig. 4: dither stripping error against the FIR shifted {d['delay']} samples "
              f"forward{_tag(d)}",
        stats=f"std {d['std_pulses']:.3g} pulses = {d['std_pulses'] * pa:.3g} arcsec\n"
              f"max |e| {d['max_abs_pulses']:.3g} pulses\n"
              f"{100 * d['within_band']:.1f} % within +-{d['band_pulses']:g} pulse")


# --------------------------------------------------------------------------------------------------
# Fig. 5: increment error


def figure_data_increment_error(a: AxisData) -> dict:
    """Fig. 5: ``(stripped[k] - stripped[k-D]) - (fir[k+D] - fir[k])``, k = settle + D .. n - D."""
    d, s0, n = a.delay, a.settle, a.n
    k0, stop = s0 + d, n - d
    inc = _increment_error(a.stripped, a.fir, d, s0).whole()  # the metrics' own error
    std, peak = _spread_and_peak(inc, "std")
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "window_samples": d,
            "window_ms": 1000.0 * d / a.fs, "t_s": a.t(k0, stop), "err": inc,
            "std_pulses": std, "max_abs_pulses": peak, "band_pulses": INCREMENT_BAND}


def plot_increment_error(d: dict) -> Figure:
    return _error_in_band(
        d, band_label=f"+-{d['band_pulses']:g} pulses", color="C4",
        label="stripped increment - FIR increment", ylabel="increment error, pulses",
        title=f"Fig. 5: {d['window_ms']:g} ms ({d['window_samples']} samples) cumulative "
              f"angle increment error{_tag(d)}",
        stats=f"std {d['std_pulses']:.3g} pulses\nmax |e| {d['max_abs_pulses']:.3g} pulses "
              f"= {d['max_abs_pulses'] * d['pulse_arcsec']:.3g} arcsec")


# --------------------------------------------------------------------------------------------------
# Fig. 6: zero-latency output against the FIR


def detail_window(a: AxisData, seconds: float = DETAIL_S) -> tuple[int, int]:
    """Samples ``(start, stop)`` of the settled ``seconds`` with the fastest rotation.

    The rate is read from the aligned FIR; the window lies within ``settle .. n - D``.
    """
    s0, stop = a.settle, a.n - a.delay
    w = max(2, min(int(round(seconds * a.fs)), stop - s0))
    n_diff = stop - s0 - 1
    if n_diff < w:
        return s0, s0 + w
    # c[k] = sum of |aligned[s0 + j + 1] - aligned[s0 + j]| for j < k, in one array
    aligned = a.aligned_fir
    c = np.empty(n_diff + 1)
    c[0] = 0.0
    np.subtract(aligned[s0 + 1:stop], aligned[s0:stop - 1], out=c[1:])
    np.abs(c[1:], out=c[1:])
    np.cumsum(c[1:], out=c[1:])
    # the window of w samples (w - 1 differences) with the largest sum, the first if tied
    n_win, step = n_diff - w + 2, 1 << 16
    best, i = -math.inf, 0
    for b in range(0, n_win, step):
        sums = c[b + w - 1:min(b + step, n_win) + w - 1] - c[b:min(b + step, n_win)]
        j = int(np.argmax(sums))
        if sums[j] > best:
            best, i = float(sums[j]), b + j
    if not best > 0:
        i = (stop - s0 - w) // 2
    return s0 + i, s0 + i + w


def figure_data_tracking(a: AxisData) -> dict:
    """Fig. 6: zero-lag output and time-aligned FIR; a detail window; the error in it."""
    s0, stop = a.settle, a.n - a.delay
    i0, i1 = detail_window(a)
    aligned = a.aligned_fir
    err_std, err_peak = _spread_and_peak(_difference(a.zero_lag[s0:stop], aligned[s0:]), "std")
    derr = a.zero_lag[i0:i1] - aligned[i0:i1]
    rate = np.diff(aligned[i0:i1]) * a.fs
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay, "method": a.method,
            "t_s": a.t(), "zero_lag": a.zero_lag, "t_aligned_s": a.t(0, stop),
            "fir_aligned": aligned, "settle_s": s0 / a.fs,
            "detail_start": i0, "detail_stop": i1, "t_detail_s": a.t(i0, i1),
            "zero_lag_detail": a.zero_lag[i0:i1], "fir_aligned_detail": aligned[i0:i1],
            "counts_detail": a.counts[i0:i1],
            "fir_output_detail": a.fir[i0:i1], "err_detail": derr,
            "detail_rate_deg_s": float(np.mean(np.abs(rate))) * a.pulse_arcsec / 3600.0
            if rate.size else 0.0,
            "err_std_pulses": err_std, "err_max_abs_pulses": err_peak,
            "detail_err_std_pulses": float(np.std(derr)),
            "detail_err_max_abs_pulses": float(np.max(np.abs(derr))), "band_pulses": PULSE_BAND}


def plot_tracking(d: dict) -> Figure:
    fig = Figure(figsize=(WIDTH_IN, 8.2), dpi=DPI, layout="constrained")
    ax_a, ax_b, ax_c = fig.subplots(3, 1, height_ratios=[1.0, 1.1, 0.9])
    pa = d["pulse_arcsec"]
    zl_label = "zero-latency output" if d["method"] != "fir" else "output (method fir)"
    _line(ax_a, d["t_s"], d["zero_lag"], color=_C_ZL, lw=1.2, label=zl_label)
    _line(ax_a, d["t_aligned_s"], d["fir_aligned"], color=_C_FIR, lw=1.0, ls="--",
          label=f"FIR, time-aligned (shifted {d['delay']} samples forward)")
    t0, t1 = d["t_detail_s"][0], d["t_detail_s"][-1]
    ax_a.axvspan(t0, t1, color="C3", alpha=0.15, lw=0, label="detail (b), (c)")
    ax_a.set_ylabel("angle, pulses")
    _settled_ylim(ax_a, d["t_s"], d["zero_lag"], d["settle_s"])
    _plain_ticks(ax_a)
    _angle_axis(ax_a, pa, float(np.ptp(d["zero_lag"])) if d["zero_lag"].size else 0.0)
    ax_a.set_xlabel("time, s")
    ax_a.set_title(f"Fig. 6 (a): zero-latency output and FIR, whole record{_tag(d)}")
    _legend(ax_a, ncols=1)

    td = d["t_detail_s"]
    dither_span = float(np.ptp(d["counts_detail"] - d["fir_aligned_detail"]))
    if dither_span > 0.03 * float(np.ptp(d["fir_output_detail"])):  # visible at this scale
        ax_b.plot(td, d["counts_detail"], color=_C_RAW, lw=0.6, alpha=0.6, label="raw counts")
    ax_b.plot(td, d["zero_lag_detail"], color=_C_ZL, lw=1.6, label=zl_label)
    ax_b.plot(td, d["fir_aligned_detail"], color=_C_FIR, lw=1.2, ls="--",
              label="FIR, time-aligned")
    ax_b.plot(td, d["fir_output_detail"], color=_C_LATE, lw=1.0, ls=":",
              label=f"FIR as output ({d['delay']} samples late)")
    ax_b.set_ylabel("angle, pulses")
    span = float(np.ptp(np.concatenate([d["counts_detail"], d["fir_output_detail"]])))
    _angle_axis(ax_b, pa, span)
    _plain_ticks(ax_b)
    lo, hi = ax_b.get_ylim()
    ax_b.set_ylim(lo, hi + 0.35 * (hi - lo))
    ax_b.set_xlabel("time, s")
    ax_b.set_title(f"Fig. 6 (b): detail, {1000 * (td[-1] - td[0] + (td[1] - td[0])):.0f} ms "
                   f"at the fastest rotation ({d['detail_rate_deg_s']:.3g} deg/s mean)")
    _legend(ax_b)

    _band(ax_c, d["band_pulses"], f"+-{d['band_pulses']:g} pulse")
    ax_c.plot(td, d["err_detail"], color=_C_ZL, lw=1.0, marker=".", ms=2.5,
              label="zero-latency output - FIR(k + D)")
    ax_c.set_ylabel("error, pulses")
    _arcsec_axis(ax_c, pa)
    _sym_ylim(ax_c, d["detail_err_max_abs_pulses"], 1.2 * d["band_pulses"], headroom=2.0)
    ax_c.set_xlabel("time, s")
    ax_c.set_title("Fig. 6 (c): error in the detail")
    _stat_box(ax_c, f"detail: std {d['detail_err_std_pulses']:.3g}, max |e| "
                    f"{d['detail_err_max_abs_pulses']:.3g} pulses\nwhole settled record: std "
                    f"{d['err_std_pulses']:.3g} pulses = {d['err_std_pulses'] * pa:.3g} arcsec")
    _legend(ax_c)
    return fig


# --------------------------------------------------------------------------------------------------
# spectrum


def _reference(a: AxisData) -> tuple[np.ndarray, int, str]:
    """The residual-dither reference over ``settle .. stop``: truth, else the aligned FIR."""
    if a.truth is not None:
        return a.truth[a.settle:], a.n, "truth"
    return a.aligned_fir[a.settle:], a.n - a.delay, "aligned FIR"


def figure_data_spectrum(a: AxisData, dither_peak_hz: float | None = None) -> dict:
    """Amplitude spectra (1 s Hann segments, averaged) of the dither before and after.

    ``raw`` is ``counts - ref``, and ``zero_lag``, ``stripped`` (and with a truth ``fir``) are
    each output minus ``ref``, with ``ref`` the truth, else the time-aligned FIR, over the settled
    samples: the spectra :func:`rlgdemod.metrics.evaluation.evaluate` reads the residual dither from.
    ``peak_index`` is the bin at ``dither_peak_hz`` (default: the strongest raw bin within +-10 Hz
    of the nominal dither, else above 20 Hz).
    """
    ref, stop, ref_name = _reference(a)
    s0 = a.settle
    sources = {"raw": a.counts, "zero_lag": a.zero_lag, "stripped": a.stripped}
    if a.truth is not None:
        sources["fir"] = a.fir
    seg = min(stop - s0, int(round(SPECTRUM_SEGMENT_S * a.fs)))
    shared = _shared(a, "spectrum")
    if (shared is not None and shared["seg_len"] == seg and shared["reference"] == ref_name
            and set(sources) <= set(shared["amplitude_pulses"])):
        freqs = shared["freq_hz"]
        amps = {name: shared["amplitude_pulses"][name] for name in sources}
    else:
        amps = {}
        for name, x in sources.items():
            freqs, amps[name] = _amplitude_spectrum(_difference(x[s0:stop], ref), a.fs, seg)
    if dither_peak_hz is not None:
        i = int(np.argmin(np.abs(freqs - dither_peak_hz)))
    else:
        if a.dither_hz is not None:
            band = np.abs(freqs - a.dither_hz) <= max(10.0, 2.0 * a.fs / seg)
        else:
            band = (freqs >= 20.0) & (freqs <= 0.98 * a.fs / 2)
        idx = np.flatnonzero(band) if band.any() else np.arange(1, freqs.size)
        i = int(idx[np.argmax(amps["raw"][idx])])
    raw_peak = float(amps["raw"][i])
    db = {name: (20.0 * math.log10(amps[name][i] / raw_peak)
                 if amps[name][i] > 0 and raw_peak > 0 else float("nan"))
          for name in amps if name != "raw"}
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "reference": ref_name,
            "freq_hz": freqs, "amplitude_pulses": amps, "peak_index": i,
            "peak_hz": float(freqs[i]), "resolution_hz": a.fs / seg,
            "peak_amplitude_pulses": {name: float(v[i]) for name, v in amps.items()},
            "suppression_db": db}


_SPEC_STYLE = {"raw": ("counts - ref (before)", _C_RAW, 1.0),
               "fir": ("FIR output - ref", _C_FIR, 0.8),
               "stripped": ("stripped - ref", _C_ST, 0.8),
               "zero_lag": ("zero-latency - ref", _C_ZL, 1.0)}


def plot_spectrum(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    f = d["freq_hz"]
    keep = f > 0
    for name in ("raw", "fir", "stripped", "zero_lag"):
        if name not in d["amplitude_pulses"]:
            continue
        label, color, lw = _SPEC_STYLE[name]
        amp = d["amplitude_pulses"][name]
        if name != "raw":
            label += f" ({_fmt(d['suppression_db'][name], 'dB', 4)} at the dither)"
        floor = np.maximum(amp[keep], 1e-12)
        ax.plot(f[keep], floor, color=color, lw=lw, label=label)
    ax.set_yscale("log")
    ax.axvline(d["peak_hz"], color="C3", lw=0.8, ls=":")
    ax.text(d["peak_hz"], 0.98, f" dither {d['peak_hz']:.1f} Hz",
            transform=ax.get_xaxis_transform(), ha="left", va="top", fontsize=8, color="C3")
    ax.set_xlim(0, f[-1])
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel("amplitude, pulses")
    _arcsec_axis(ax, d["pulse_arcsec"])
    ref = d["reference"]
    ax.set_title(f"Spectrum before and after: dither suppression (ref = {ref}){_tag(d)}")
    fig.legend(loc="outside lower center", fontsize=8.5, ncols=2)
    ax.grid(alpha=0.3, which="major")
    return fig


# --------------------------------------------------------------------------------------------------
# Allan deviation


def figure_data_allan(a: AxisData) -> dict:
    """Overlapping Allan deviation of the rate (deg/h) of the settled outputs; ARW at 1 s.

    ``zero_lag`` and ``fir``, and with a truth ``zero_lag_err`` (zero-lag minus truth), on the
    same taus as :func:`rlgdemod.metrics.evaluation.evaluate` (octaves, plus exactly 1 s).
    """
    s0 = a.settle
    names = ["zero_lag", "fir"] + (["zero_lag_err"] if a.truth is not None else [])
    m1 = int(round(ARW_TAU_S * a.fs))
    ms = _oadev_m_grid(a.n - s0, m1)
    shared = _shared(a, "allan")
    if (shared is None or shared["pulse_arcsec"] != a.pulse_arcsec
            or not np.array_equal(shared["m"], ms) or set(shared["oadev_deg_per_h"]) != set(names)):
        shared = None
    out = {"axis": a.axis, "tau_s": ms / a.fs, "oadev_deg_per_h": {}, "arw_deg_per_sqrt_h": {}}
    for name in names:
        if shared is not None:
            s = shared["oadev_deg_per_h"][name]
        else:
            x = a.zero_lag[s0:] - a.truth[s0:] if name == "zero_lag_err" else getattr(a, name)[s0:]
            _, s = oadev(x, a.fs, pulse_arcsec=a.pulse_arcsec, m=ms)
        out["oadev_deg_per_h"][name] = s
        hit = np.flatnonzero(ms == m1)
        out["arw_deg_per_sqrt_h"][name] = (float(s[hit[0]]) * math.sqrt(m1 / a.fs / 3600.0)
                                           if hit.size else None)
    return out


_ALLAN_STYLE = {"zero_lag": ("zero-latency output", _C_ZL, "-"),
                "fir": ("FIR output", _C_FIR, "--"),
                "zero_lag_err": ("zero-latency error (vs truth)", "C3", "-")}


def plot_allan(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    tau = d["tau_s"]
    for name, s in d["oadev_deg_per_h"].items():
        label, color, ls = _ALLAN_STYLE[name]
        arw = d["arw_deg_per_sqrt_h"][name]
        if arw is not None:
            label += f", ARW {arw:.3g} deg/sqrt(h)"
        ok = s > 0
        ax.loglog(tau[ok], s[ok], color=color, ls=ls, lw=1.2, marker=".", ms=3, label=label)
    ax.axvline(ARW_TAU_S, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("averaging time tau, s")
    ax.set_ylabel("Allan deviation of the rate, deg/h")
    ax.set_title(f"Allan deviation of the rate{_tag(d)}")
    ax.grid(alpha=0.3, which="both")
    if tau.size:
        ax.legend(loc="best", fontsize=8.5)
    else:
        ax.text(0.5, 0.5, "record too short for the Allan deviation", transform=ax.transAxes,
                ha="center")
    return fig


# --------------------------------------------------------------------------------------------------
# lag


def lag_curve(x: np.ndarray, ref: np.ndarray, start: int,
              max_lag: int) -> tuple[np.ndarray, np.ndarray | None, float | None]:
    """The misfit of ``x[k] - ref[k - s]`` for shifts ``s = -max_lag .. max_lag`` and its minimum.

    :func:`rlgdemod.metrics.evaluation.evaluate`'s lag search itself: the mean of the difference is removed
    (a constant offset is not a lag), the same samples of ``x`` are used for every shift, and the
    integer minimum of the variance is refined by a parabola. Returns ``(shifts, rms_pulses,
    lag)``; ``rms_pulses`` is None when the record is too short, ``lag`` None when it is undefined.
    """
    shifts, var = _lag_misfit({"x": x}, ref, start, max_lag)
    if var is None:
        return shifts, None, None
    return shifts, np.sqrt(var["x"]), _lag_from_misfit(shifts, var["x"])[0]


def figure_data_lag(a: AxisData) -> dict:
    """The lag found by alignment, samples: zero-lag and FIR against the truth (else the
    time-aligned FIR, ``fir[k + D]``), with the misfit curve over the search."""
    if a.truth is not None:
        ref, n, ref_name = a.truth, a.n, "truth"
    else:
        ref, n, ref_name = a.aligned_fir, a.n - a.delay, "time-aligned FIR"
    shared = _shared(a, "lag")
    if shared is not None and shared["reference"] == ref_name:
        shifts, var = shared["shifts"], shared["variance_pulses2"]
    else:  # both outputs in one lag search: they share its passes over the reference
        shifts, var = _lag_misfit({"zero_lag": a.zero_lag[:n], "fir": a.fir[:n]}, ref, a.settle,
                                  a.max_lag)
    out = {"axis": a.axis, "reference": ref_name, "fs": a.fs, "delay": a.delay, "curves": {},
           "lag_samples": {}, "shifts": shifts}
    for name in ("zero_lag", "fir"):
        if var is None:
            out["lag_samples"][name] = None
            continue
        out["curves"][name] = np.sqrt(var[name])
        out["lag_samples"][name] = _lag_from_misfit(shifts, var[name])[0]
    return out


def plot_lag(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.6)
    styles = {"zero_lag": ("zero-latency output", _C_ZL, "-"), "fir": ("FIR output", _C_FIR, "--")}
    fs = d["fs"]
    for name, rms in d["curves"].items():
        label, color, ls = styles[name]
        lag = d["lag_samples"][name]
        label += (f": lag {lag:+.3f} samples = {1000 * lag / fs:+.4f} ms" if lag is not None
                  else ": lag undefined")
        ax.semilogy(d["shifts"], np.maximum(rms, 1e-9), color=color, ls=ls, lw=1.2, label=label)
        if lag is not None:
            ax.axvline(lag, color=color, lw=0.8, ls=":")
    ax.set_xlabel(f"shift against the {d['reference']}, samples (positive = late)")
    ax.set_ylabel("RMS misfit (mean removed), pulses")
    sec = ax.secondary_xaxis("top", functions=(lambda s: 1000 * s / fs, lambda ms: ms * fs / 1000))
    sec.set_xlabel("shift, ms")
    ax.set_title(f"Lag found by alignment (FIR delay {d['delay']} samples = "
                 f"{1000 * d['delay'] / fs:g} ms){_tag(d)}")
    ax.grid(alpha=0.3, which="both")
    if d["curves"]:
        ax.legend(loc="lower left", fontsize=8.5)
    else:
        ax.text(0.5, 0.5, "record too short for the lag search", transform=ax.transAxes,
                ha="center")
    return fig


# --------------------------------------------------------------------------------------------------
# error against truth


def figure_data_truth_error(a: AxisData) -> dict:
    """With a truth: ``zero_lag``, ``stripped`` and ``fir`` (as output, i.e. late) minus the truth
    over the settled samples ``settle .. n``."""
    if a.truth is None:
        raise InputError("the error against truth needs a truth")
    s0 = a.settle
    tr = a.truth[s0:]
    errs = {"zero_lag": a.zero_lag[s0:] - tr, "stripped": a.stripped[s0:] - tr,
            "fir": a.fir[s0:] - tr}
    stats = {k: _spread_and_peak(e, "rms") for k, e in errs.items()}  # as the metrics table
    return {"axis": a.axis, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay, "t_s": a.t(s0),
            "err": errs,
            "rms_pulses": {k: v[0] for k, v in stats.items()},
            "max_abs_pulses": {k: v[1] for k, v in stats.items()}}


def plot_truth_error(d: dict) -> Figure:
    fig, (ax1, ax2) = _figure(2, 5.2, sharex=True)
    pa = d["pulse_arcsec"]
    rms, mx = d["rms_pulses"], d["max_abs_pulses"]
    _line(ax1, d["t_s"], d["err"]["stripped"], color=_C_ST, lw=0.5,
          label=f"stripped - truth (RMS {rms['stripped']:.3g} pulses)")
    _line(ax1, d["t_s"], d["err"]["zero_lag"], color=_C_ZL, lw=0.6,
          label=f"zero-latency - truth (RMS {rms['zero_lag']:.3g} pulses)")
    ax1.set_ylabel("error, pulses")
    _arcsec_axis(ax1, pa)
    _sym_ylim(ax1, max(mx["zero_lag"], mx["stripped"]), 1.0)
    _legend(ax1, ncols=1)
    ax1.set_title(f"Error against the truth{_tag(d)}")
    _stat_box(ax1, f"zero-latency max |e| {mx['zero_lag']:.3g} pulses = "
                   f"{mx['zero_lag'] * pa:.3g} arcsec")
    _line(ax2, d["t_s"], d["err"]["fir"], color=_C_FIR, lw=0.8,
          label=f"FIR output - truth ({d['delay']} samples late; RMS {rms['fir']:.4g} pulses)")
    ax2.set_ylabel("error, pulses")
    _angle_axis(ax2, pa, 2 * mx["fir"])
    ax2.set_xlabel("time, s")
    ax2.legend(loc="best", fontsize=8.5)
    return fig


#: name -> (title, data function, plot function, needs truth), in report order.
FIGURES = {
    "raw": ("Fig. 2: raw angle and dither amount", figure_data_raw, plot_raw, False),
    "gains": ("Fig. 3: stripping gains", figure_data_gains, plot_gains, False),
    "strip_error": ("Fig. 4: stripping error", figure_data_strip_error, plot_strip_error, False),
    "increment_error": ("Fig. 5: cumulative increment error", figure_data_increment_error,
                        plot_increment_error, False),
    "tracking": ("Fig. 6: zero-latency output against the FIR", figure_data_tracking,
                 plot_tracking, False),
    "spectrum": ("Spectrum before and after", figure_data_spectrum, plot_spectrum, False),
    "allan": ("Allan deviation of the rate", figure_data_allan, plot_allan, False),
    "lag": ("Lag found by alignment", figure_data_lag, plot_lag, False),
    "truth_error": ("Error against the truth", figure_data_truth_error, plot_truth_error, True),
}


def make_figure(name: str, a: AxisData, **kwargs) -> tuple[Figure, dict]:
    """Compute and draw one figure of :data:`FIGURES`; returns ``(figure, data)``."""
    if name not in FIGURES:
        raise InputError(f"unknown figure {name!r}; valid: {', '.join(FIGURES)}")
    _, data_fn, plot_fn, _ = FIGURES[name]
    data = data_fn(a, **kwargs)
    return plot_fn(data), data


# --------------------------------------------------------------------------------------------------
# several methods overlaid (one axis)


def _method_colors(names) -> dict:
    return {name: f"C{i % 10}" for i, name in enumerate(names)}


def compare_data_detail(axes: dict[str, AxisData]) -> dict:
    """Each method's zero-lag output in the detail window of the first method's record."""
    first = next(iter(axes.values()))
    i0, i1 = detail_window(first)
    out = {"axis": first.axis, "pulse_arcsec": first.pulse_arcsec, "delay": first.delay,
           "fs": first.fs, "t_detail_s": first.t(i0, i1), "detail_start": i0, "detail_stop": i1,
           "fir_aligned_detail": first.aligned_fir[i0:i1],
           "truth_detail": None if first.truth is None else first.truth[i0:i1],
           "zero_lag_detail": {name: a.zero_lag[i0:i1] for name, a in axes.items()}}
    return out


def plot_compare_detail(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 4.0)
    td = d["t_detail_s"]
    colors = _method_colors(d["zero_lag_detail"])
    if d["truth_detail"] is not None:
        ax.plot(td, d["truth_detail"], color=_C_TRUTH, lw=2.4, alpha=0.3, label="truth")
    ax.plot(td, d["fir_aligned_detail"], color="0.3", lw=1.0, ls="--",
            label=f"FIR, time-aligned (shifted {d['delay']} samples)")
    for name, y in d["zero_lag_detail"].items():
        ax.plot(td, y, color=colors[name], lw=1.2, label=name)
    ax.set_xlabel("time, s")
    ax.set_ylabel("angle, pulses")
    allv = np.concatenate([d["fir_aligned_detail"], *d["zero_lag_detail"].values()])
    _angle_axis(ax, d["pulse_arcsec"], float(np.ptp(allv)))
    _plain_ticks(ax)
    ax.set_title(f"Zero-latency outputs against the FIR in a {1000 * DETAIL_S:.0f} ms detail "
                 f"at the fastest rotation (cf. Fig. 6 b){_tag(d)}")
    fig.legend(loc="outside lower center", fontsize=8.5, ncols=3)
    return fig


def compare_data_error(axes: dict[str, AxisData]) -> dict:
    """Each method's zero-lag error over the settled record: against the truth when there is one
    (samples ``settle .. n``), else against its own time-aligned FIR (``settle .. n - D``)."""
    first = next(iter(axes.values()))
    errs, ts, stats = {}, {}, {}
    for name, a in axes.items():
        if a.truth is not None:
            e, t = a.zero_lag[a.settle:] - a.truth[a.settle:], a.t(a.settle)
            spread, peak = _spread_and_peak(e, "rms")
            stats[name] = {"rms_pulses": spread}
        else:
            stop = a.n - a.delay
            e, t = a.zero_lag[a.settle:stop] - a.aligned_fir[a.settle:], a.t(a.settle, stop)
            spread, peak = _spread_and_peak(e, "std")
            stats[name] = {"std_pulses": spread}
        stats[name]["max_abs_pulses"] = peak
        errs[name], ts[name] = e, t
    i0, i1 = detail_window(first)
    return {"axis": first.axis, "pulse_arcsec": first.pulse_arcsec,
            "reference": "truth" if first.truth is not None else "time-aligned FIR",
            "t_s": ts, "err": errs, "stats": stats, "t_detail": (i0 / first.fs, i1 / first.fs)}


def plot_compare_error(d: dict) -> Figure:
    fig, (ax1, ax2) = _figure(2, 6.0)
    colors = _method_colors(d["err"])
    peaks = [s["max_abs_pulses"] for s in d["stats"].values()]
    symlog = max(peaks) > 20 * max(min(peaks), 1.0)
    order = sorted(d["err"], key=lambda k: -d["stats"][k]["max_abs_pulses"])  # big ones behind
    t0, t1 = d["t_detail"]
    for ax, detail in ((ax1, False), (ax2, True)):
        for name in order:
            s = d["stats"][name]
            spread = (f"RMS {s['rms_pulses']:.3g}" if "rms_pulses" in s
                      else f"std {s['std_pulses']:.3g}")
            t, e = d["t_s"][name], d["err"][name]
            if detail:
                i0, i1 = np.searchsorted(t, (t0, t1))  # t ascending: the detail's samples
                ax.plot(t[i0:i1], e[i0:i1], color=colors[name], lw=1.0, label=name)
            else:
                _line(ax, t, e, color=colors[name], lw=0.6,
                      label=f"{name}: {spread}, max |e| {s['max_abs_pulses']:.3g} pulses")
        ax.set_ylabel("error, pulses")
        if symlog:
            ax.set_yscale("symlog", linthresh=1.0)
            ax.set_ylabel("error, pulses (log beyond +-1)")
        else:
            _arcsec_axis(ax, d["pulse_arcsec"])
        ax.set_xlabel("time, s")
    ax1.axvspan(t0, t1, color="C3", alpha=0.12, lw=0)
    ax1.set_title(f"Zero-latency error of each method against the {d['reference']}{_tag(d)}")
    fig.legend(handles=ax1.get_legend_handles_labels()[0], loc="outside lower center",
               fontsize=8.5, ncols=2)
    ax2.set_title(f"the same in the {1000 * (t1 - t0):.0f} ms detail (shaded above)")
    return fig


def compare_data_spectrum(axes: dict[str, AxisData]) -> dict:
    """Raw dither spectrum (first method's reference) and each method's zero-lag residual."""
    per = {name: figure_data_spectrum(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    return {"axis": first["axis"], "pulse_arcsec": first["pulse_arcsec"],
            "reference": first["reference"], "freq_hz": first["freq_hz"],
            "raw": first["amplitude_pulses"]["raw"], "peak_hz": first["peak_hz"],
            "zero_lag": {name: p["amplitude_pulses"]["zero_lag"] for name, p in per.items()},
            "suppression_db": {name: p["suppression_db"]["zero_lag"] for name, p in per.items()}}


def plot_compare_spectrum(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    f = d["freq_hz"]
    keep = f > 0
    ax.plot(f[keep], np.maximum(d["raw"][keep], 1e-12), color=_C_RAW, lw=1.0,
            label="counts - ref (before)")
    colors = _method_colors(d["zero_lag"])
    for name, amp in d["zero_lag"].items():
        ax.plot(f[keep], np.maximum(amp[keep], 1e-12), color=colors[name], lw=0.8,
                label=f"{name} ({_fmt(d['suppression_db'][name], 'dB', 4)} at the dither)")
    ax.set_yscale("log")
    ax.axvline(d["peak_hz"], color="C3", lw=0.8, ls=":")
    ax.set_xlim(0, f[-1])
    ax.set_xlabel("frequency, Hz")
    ax.set_ylabel("amplitude, pulses")
    _arcsec_axis(ax, d["pulse_arcsec"])
    ax.set_title(f"Spectrum of zero-latency output - ref (ref = {d['reference']}){_tag(d)}")
    fig.legend(loc="outside lower center", fontsize=8.5, ncols=2)
    ax.grid(alpha=0.3)
    return fig


def compare_data_allan(axes: dict[str, AxisData]) -> dict:
    """Allan deviation per method: of the zero-lag error with a truth, else of the zero-lag rate."""
    per = {name: figure_data_allan(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    key = "zero_lag_err" if "zero_lag_err" in first["oadev_deg_per_h"] else "zero_lag"
    return {"axis": first["axis"], "signal": key, "tau_s": {n: p["tau_s"] for n, p in per.items()},
            "oadev_deg_per_h": {n: p["oadev_deg_per_h"][key] for n, p in per.items()},
            "arw_deg_per_sqrt_h": {n: p["arw_deg_per_sqrt_h"][key] for n, p in per.items()}}


def plot_compare_allan(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    colors = _method_colors(d["oadev_deg_per_h"])
    for name, s in d["oadev_deg_per_h"].items():
        tau = d["tau_s"][name]
        ok = s > 0
        arw = d["arw_deg_per_sqrt_h"][name]
        label = name + (f", ARW {arw:.3g} deg/sqrt(h)" if arw is not None else "")
        ax.loglog(tau[ok], s[ok], color=colors[name], lw=1.2, marker=".", ms=3, label=label)
    what = ("zero-latency error (vs truth)" if d["signal"] == "zero_lag_err"
            else "zero-latency output")
    ax.set_xlabel("averaging time tau, s")
    ax.set_ylabel("Allan deviation of the rate, deg/h")
    ax.set_title(f"Allan deviation of the rate of the {what}{_tag(d)}")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8.5)
    return fig


def compare_data_lag(axes: dict[str, AxisData]) -> dict:
    """Each method's zero-lag misfit curve and lag against the truth (else its aligned FIR)."""
    per = {name: figure_data_lag(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    return {"axis": first["axis"], "reference": first["reference"], "fs": first["fs"],
            "delay": first["delay"], "shifts": first["shifts"],
            "curves": {n: p["curves"].get("zero_lag") for n, p in per.items()},
            "lag_samples": {n: p["lag_samples"]["zero_lag"] for n, p in per.items()}}


def plot_compare_lag(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.6)
    fs = d["fs"]
    colors = _method_colors(d["curves"])
    for name, rms in d["curves"].items():
        if rms is None:
            continue
        lag = d["lag_samples"][name]
        label = name + (f": lag {lag:+.3f} samples = {1000 * lag / fs:+.4f} ms" if lag is not None
                        else ": lag undefined")
        ax.semilogy(d["shifts"], np.maximum(rms, 1e-9), color=colors[name], lw=1.2, label=label)
        if lag is not None:
            ax.axvline(lag, color=colors[name], lw=0.8, ls=":")
    ax.set_xlabel(f"shift against the {d['reference']}, samples (positive = late)")
    ax.set_ylabel("RMS misfit (mean removed), pulses")
    sec = ax.secondary_xaxis("top", functions=(lambda s: 1000 * s / fs, lambda ms: ms * fs / 1000))
    sec.set_xlabel("shift, ms")
    ax.set_title(f"Lag of each method's output, found by alignment{_tag(d)}")
    ax.grid(alpha=0.3, which="both")
    if any(rms is not None for rms in d["curves"].values()):
        ax.legend(loc="lower left", fontsize=8.5)
    else:
        ax.text(0.5, 0.5, "record too short for the lag search", transform=ax.transAxes,
                ha="center")
    return fig


def compare_data_gains(axes: dict[str, AxisData]) -> dict:
    """The two gains of the methods that report any (finite, not all zero): w1, w2 (notch: c,
    rho, see ``names``)."""
    first = next(iter(axes.values()))
    keep = {name: a for name, a in axes.items()
            if has_gains(a) and np.any(np.nan_to_num(a.gains) != 0)}
    return {"axis": first.axis, "t_s": first.t(), "settle_s": first.settle / first.fs,
            "names": {n: GAIN_NAMES.get(a.method, ("w1", "w2")) for n, a in keep.items()},
            "w1": {n: a.gains[:, 0] for n, a in keep.items()},
            "w2": {n: a.gains[:, 1] for n, a in keep.items()}}


def plot_compare_gains(d: dict) -> Figure:
    fig, axes = _figure(2, 4.8, sharex=True)
    colors = _method_colors(d["w1"])
    for i, (ax, w) in enumerate(zip(axes, ("w1", "w2"))):
        for name, y in d[w].items():
            _line(ax, d["t_s"], y, color=colors[name], lw=1.0,
                  label=f"{name}: {d['names'][name][i]}")
        i0 = int(np.searchsorted(d["t_s"], d["settle_s"]))
        ranges = [r for r in (_finite_range(y[i0:]) for y in d[w].values()) if r is not None]
        if ranges:
            lo, hi = min(r[0] for r in ranges), max(r[1] for r in ranges)
            pad = max(0.25 * (hi - lo), 1e-3 * max(abs(lo), abs(hi)), 1e-9)
            ax.set_ylim(lo - pad, hi + 2.2 * pad)
        ax.axvline(d["settle_s"], color="0.5", lw=0.8, ls=":")
        names = sorted({v[i] for v in d["names"].values()})
        ax.set_ylabel(f"{' / '.join(names)} (dimensionless)")
        ax.grid(alpha=0.3)
        _legend(ax, loc="upper right")
    axes[1].set_xlabel("time, s")
    axes[0].set_title(f"Stripping gains on the settled range (cf. Fig. 3){_tag(d)}")
    return fig


#: name -> (title, data function, plot function), in report order.
COMPARE_FIGURES = {
    "cmp_detail": ("Outputs against the FIR, detail", compare_data_detail, plot_compare_detail),
    "cmp_error": ("Zero-latency error of each method", compare_data_error, plot_compare_error),
    "cmp_spectrum": ("Residual dither spectrum", compare_data_spectrum, plot_compare_spectrum),
    "cmp_allan": ("Allan deviation", compare_data_allan, plot_compare_allan),
    "cmp_lag": ("Lag found by alignment", compare_data_lag, plot_compare_lag),
    "cmp_gains": ("Stripping gains", compare_data_gains, plot_compare_gains),
}


def make_compare_figure(name: str, axes: dict[str, AxisData]) -> tuple[Figure | None, dict]:
    """Compute and draw one figure of :data:`COMPARE_FIGURES` overlaying the methods in ``axes``
    (name -> :class:`AxisData` of the same axis); the figure is None when there is nothing to draw
    (``cmp_gains`` with no method reporting gains)."""
    if name not in COMPARE_FIGURES:
        raise InputError(f"unknown figure {name!r}; valid: {', '.join(COMPARE_FIGURES)}")
    if not axes:
        raise InputError("no methods to compare")
    _, data_fn, plot_fn = COMPARE_FIGURES[name]
    data = data_fn(axes)
    if name == "cmp_gains" and not data["w1"]:
        return None, data
    return plot_fn(data), data


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (Agg, whatever the backend)."""
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return buf.getvalue()

