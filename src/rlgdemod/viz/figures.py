"""The seed paper's figures (2-6) and more, drawn with matplotlib from :mod:`rlgdemod.viz.figure_data`.

Every figure comes in two steps, so that what is drawn can be checked against the numbers:

* ``figure_data_<name>(a)`` (:mod:`rlgdemod.viz.figure_data`, NumPy only) computes
  everything the figure shows (a dict of arrays and numbers, angles in pulses; numbers from every
  sample, long series thinned for drawing) from one gyro of a record, an :class:`~rlgdemod.viz.figure_data.GyroData`;
* ``plot_<name>(data)`` (here) draws that dict on a new :class:`matplotlib.figure.Figure` and
  returns it.

:func:`make_figure` does both. Figures use matplotlib's object API only (no ``pyplot`` state, no
backend choice: the command line chooses Agg). Long series come thinned to
a min/max envelope per pixel column (:mod:`rlgdemod.viz.thinning`), so a day-long record draws as
fast as a one-second one and no peak is lost; every number is computed from every sample.

The figures (``FIGURES``), for one gyro:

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

Why this module is long (about 740 lines): it is one thing, the matplotlib half of every figure,
one short ``plot_<name>`` per ``figure_data_<name>`` drawn with one set of private axis helpers,
colours and styles. Split (the comparison figures apart, say), those helpers would have to become
a drawing API of their own, with no caller but the figures.

Examples
--------
>>> import numpy as np
>>> from rlgdemod import demodulate
>>> from rlgdemod.viz.figure_data import gyro_data
>>> k = np.arange(8000)
>>> counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
>>> out = demodulate(counts, fs=4000.0)
>>> a = gyro_data(counts, out)
>>> fig, data = make_figure("strip_error", a)
>>> fig.axes[0].get_ylabel()
'stripping error, pulses'
"""

from __future__ import annotations

import io
import warnings
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import ARW_TAU_S
from rlgdemod.viz.figure_data import (DETAIL_S, GyroData, compare_data_allan, compare_data_detail,
                                      compare_data_error, compare_data_gains, compare_data_lag,
                                      compare_data_spectrum, envelope, figure_data_allan,
                                      figure_data_gains, figure_data_increment_error, figure_data_lag,
                                      figure_data_raw, figure_data_spectrum, figure_data_strip_error,
                                      figure_data_tracking, figure_data_truth_error, finite_range)

try:
    from matplotlib import rc_context, rcParams
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import FuncFormatter
except ImportError as exc:  # pragma: no cover - exercised by a test with matplotlib hidden
    raise ImportError('the report needs matplotlib: pip install "rlgdemod[plot]"') from exc

__all__ = ["make_figure", "make_compare_figure", "plot_comparison_errors", "save_figure", "figure_png",
           "FIGURES", "COMPARE_FIGURES"]


WIDTH_IN, DPI = 9.0, 110
_C_ZL, _C_FIR, _C_ST, _C_RAW, _C_LATE, _C_TRUTH = "C0", "C1", "C2", "0.35", "0.55", "k"


# --------------------------------------------------------------------------------------------------
# the data of one gyro


# --------------------------------------------------------------------------------------------------
# drawing helpers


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
    """The gyro a figure shows, as the input names it: " (gyro x)", or "" for a lone gyro."""
    return f" ({data['gyro_label']})" if data.get("gyro_label") else ""


def _fmt(v: float | None, unit: str = "", digits: int = 3) -> str:
    if v is None or not np.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}{(' ' + unit) if unit else ''}"


# --------------------------------------------------------------------------------------------------
# Fig. 2: raw angle and dither amount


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
    _line(ax2, d.get("t_dither_s", d["t_s"]), d["dither"], color="C3", lw=0.5,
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


def _settled_ylim(ax, t, y, settle_s: float):
    """Limits covering the settled part of ``y`` (``t`` ascending); says so when the start goes
    beyond them."""
    i0 = int(np.searchsorted(t, settle_s))
    settled = finite_range(y[i0:])
    if settled is None:
        return
    lo, hi = settled
    pad = max(0.25 * (hi - lo), 1e-3 * max(abs(lo), abs(hi)), 1e-9)
    ax.set_ylim(lo - pad, hi + 2.2 * pad)
    start = finite_range(y[:i0])  # the whole record's range: the start's with the settled one
    y_lo, y_hi = (lo, hi) if start is None else (min(lo, start[0]), max(hi, start[1]))
    if y_lo < lo - pad or y_hi > hi + 2.2 * pad:
        ax.text(0.01, 0.02, f"initial transient clipped (from {y_lo:.3g} to {y_hi:.3g})",
                transform=ax.transAxes, fontsize=8, color="0.3", ha="left", va="bottom",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))


def plot_phasor(d: dict) -> Figure:
    """kalman-iq's Fig. 3: its dither phasor as the dither's envelope (pulses) and phase against
    a carrier at the nominal dither frequency (degrees; a slope is a frequency offset)."""
    fig, axes = _figure(2, 4.8, sharex=True)
    t = d["t_s"]
    env, phase = d["envelope_pulses"], d["phase_deg"]
    _line(axes[0], t, env, color="C0", lw=1.0,
          label=f"envelope |phasor| (final {d['envelope_final_pulses']:.4g} pulses)")
    _settled_ylim(axes[0], t, env, d["settle_s"])
    axes[0].set_ylabel("dither envelope, pulses")
    if phase is not None:
        off = d["frequency_offset_hz"]
        label = f"phase against {d['carrier_hz']:.2f} Hz" + (
            f" (slope: {off:+.3g} Hz)" if off is not None else "")
        t_phase = d.get("t_phase_s", t)
        _line(axes[1], t_phase, phase, color="C3", lw=1.0, label=label)
        _settled_ylim(axes[1], t_phase, phase, d["settle_s"])
    else:
        axes[1].text(0.5, 0.5, "no nominal dither frequency in the settings: no phase",
                     transform=axes[1].transAxes, ha="center", va="center", fontsize=9)
    axes[1].set_ylabel("dither phase, deg")
    for ax in axes:
        ax.axvline(d["settle_s"], color="0.5", lw=0.8, ls=":")
        ax.grid(alpha=0.3)
        if ax.get_lines():
            _legend(ax, loc="upper right")
    axes[1].set_xlabel("time, s")
    axes[0].set_title(f"Fig. 3 ({d['method']}): the dither's envelope and phase, from its "
                      f"phasor{_tag(d)}")
    return fig


def plot_gains(d: dict) -> Figure:
    if d.get("kind") == "phasor":
        return plot_phasor(d)
    fig, axes = _figure(2, 4.8, sharex=True)
    for ax, key, name, color in zip(axes, ("w1", "w2"), d["names"], ("C0", "C3")):
        t = d.get(f"t_{key}_s", d["t_s"])
        _line(ax, t, d[key], color=color, lw=1.0, label=f"{name} (final {d[key + '_final']:.5g})")
        _settled_ylim(ax, t, d[key], d["settle_s"])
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


_ALLAN_STYLE = {"zero_lag": ("zero-latency output", _C_ZL, "-"),
                "fir": ("FIR output", _C_FIR, "--"),
                "zero_lag_err": ("zero-latency error (vs truth)", "C3", "-")}


def plot_allan(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    tau = d["tau_s"]
    for name, s in d["oadev_deg_per_h"].items():
        label, color, ls = _ALLAN_STYLE[name]
        arw = d["arw_deg_per_sqrt_h"][name]
        if name in d.get("arw_withheld", ()):  # a turning record's: the motion, not an ARW
            label += ": the motion (the record turns), no ARW"
        elif arw is not None:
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


def _lag_figure(d: dict, styles: dict, title: str) -> Figure:
    """The misfit curves ``d["curves"]`` (name -> RMS misfit over ``d["shifts"]``, or None) on a
    log scale, each styled ``styles[name] = (label, colour, line style)`` and its lag marked: the
    drawing of :func:`plot_lag` and :func:`plot_compare_lag`."""
    fig, (ax,) = _figure(1, 3.6)
    fs = d["fs"]
    drawn = False
    for name, rms in d["curves"].items():
        if rms is None:
            continue
        label, color, ls = styles[name]
        lag = d["lag_samples"][name]
        label += (f": lag {lag:+.3f} samples = {1000 * lag / fs:+.4f} ms" if lag is not None
                  else ": lag undefined")
        ax.semilogy(d["shifts"], np.maximum(rms, 1e-9), color=color, ls=ls, lw=1.2, label=label)
        if lag is not None:
            ax.axvline(lag, color=color, lw=0.8, ls=":")
        drawn = True
    ax.set_xlabel(f"shift against the {d['reference']}, samples (positive = late)")
    ax.set_ylabel("RMS misfit (mean removed), pulses")
    sec = ax.secondary_xaxis("top", functions=(lambda s: 1000 * s / fs, lambda ms: ms * fs / 1000))
    sec.set_xlabel("shift, ms")
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    if drawn:
        ax.legend(loc="lower left", fontsize=8.5)
    else:
        ax.text(0.5, 0.5, "record too short for the lag search", transform=ax.transAxes,
                ha="center")
    return fig


def plot_lag(d: dict) -> Figure:
    styles = {"zero_lag": ("zero-latency output", _C_ZL, "-"), "fir": ("FIR output", _C_FIR, "--")}
    return _lag_figure(d, styles, f"Lag found by alignment (FIR delay {d['delay']} samples = "
                                  f"{1000 * d['delay'] / d['fs']:g} ms){_tag(d)}")


# --------------------------------------------------------------------------------------------------
# error against truth


def plot_truth_error(d: dict) -> Figure:
    fig, (ax1, ax2) = _figure(2, 5.2, sharex=True)
    pa = d["pulse_arcsec"]
    rms, mx = d["rms_pulses"], d["max_abs_pulses"]
    _line(ax1, d["t_s"]["stripped"], d["err"]["stripped"], color=_C_ST, lw=0.5,
          label=f"stripped - truth (RMS {rms['stripped']:.3g} pulses)")
    _line(ax1, d["t_s"]["zero_lag"], d["err"]["zero_lag"], color=_C_ZL, lw=0.6,
          label=f"zero-latency - truth (RMS {rms['zero_lag']:.3g} pulses)")
    ax1.set_ylabel("error, pulses")
    _arcsec_axis(ax1, pa)
    _sym_ylim(ax1, max(mx["zero_lag"], mx["stripped"]), 1.0)
    _legend(ax1, ncols=1)
    ax1.set_title(f"Error against the truth{_tag(d)}")
    _stat_box(ax1, f"zero-latency max |e| {mx['zero_lag']:.3g} pulses = "
                   f"{mx['zero_lag'] * pa:.3g} arcsec")
    _line(ax2, d["t_s"]["fir"], d["err"]["fir"], color=_C_FIR, lw=0.8,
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


def make_figure(name: str, a: GyroData, **kwargs) -> tuple[Figure, dict]:
    """Compute and draw one figure of :data:`FIGURES`; returns ``(figure, data)``."""
    if name not in FIGURES:
        raise InputError(f"unknown figure {name!r}; valid: {', '.join(FIGURES)}")
    _, data_fn, plot_fn, _ = FIGURES[name]
    data = data_fn(a, **kwargs)
    return plot_fn(data), data


# --------------------------------------------------------------------------------------------------
# several methods overlaid (one gyro)


def _method_colors(names) -> dict:
    return {name: f"C{i % 10}" for i, name in enumerate(names)}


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


def plot_compare_allan(d: dict) -> Figure:
    fig, (ax,) = _figure(1, 3.8)
    colors = _method_colors(d["oadev_deg_per_h"])
    for name, s in d["oadev_deg_per_h"].items():
        tau = d["tau_s"][name]
        ok = s > 0
        arw = d["arw_deg_per_sqrt_h"][name]
        label = name + (": the motion (the record turns), no ARW"
                        if name in d.get("arw_withheld", ()) else
                        f", ARW {arw:.3g} deg/sqrt(h)" if arw is not None else "")
        ax.loglog(tau[ok], s[ok], color=colors[name], lw=1.2, marker=".", ms=3, label=label)
    what = ("zero-latency error (vs truth)" if d["signal"] == "zero_lag_err"
            else "zero-latency output")
    ax.set_xlabel("averaging time tau, s")
    ax.set_ylabel("Allan deviation of the rate, deg/h")
    ax.set_title(f"Allan deviation of the rate of the {what}{_tag(d)}")
    ax.grid(alpha=0.3, which="both")
    ax.legend(loc="best", fontsize=8.5)
    return fig


def plot_compare_lag(d: dict) -> Figure:
    colors = _method_colors(d["curves"])
    styles = {name: (name, colors[name], "-") for name in d["curves"]}
    return _lag_figure(d, styles, f"Lag of each method's output, found by alignment{_tag(d)}")


def plot_compare_gains(d: dict) -> Figure:
    fig, axes = _figure(2, 4.8, sharex=True)
    colors = _method_colors(d["w1"])
    for i, (ax, w) in enumerate(zip(axes, ("w1", "w2"))):
        for name, y in d[w].items():
            _line(ax, d["t_s"], y, color=colors[name], lw=1.0,
                  label=f"{name}: {d['names'][name][i]}")
        i0 = int(np.searchsorted(d["t_s"], d["settle_s"]))
        ranges = [r for r in (finite_range(y[i0:]) for y in d[w].values()) if r is not None]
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


def make_compare_figure(name: str, axes: dict[str, GyroData]) -> tuple[Figure | None, dict]:
    """Compute and draw one figure of :data:`COMPARE_FIGURES` overlaying the methods in ``axes``
    (name -> :class:`GyroData` of the same gyro); the figure is None when there is nothing to draw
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


def plot_comparison_errors(table) -> Figure:
    """Each method's zero-lag error over time, one panel a row of a
    :class:`~rlgdemod.metrics.comparison.Comparison` (``rlgdemod compare --plot``)."""
    n = len(table.errors)
    if n == 0:
        raise InputError("nothing to plot: the comparison has no rows")
    fs = table.meta["fs_hz"]
    fig = Figure(figsize=(9.0, 1.0 + 1.3 * n), layout="constrained")
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for ax, (label, err) in zip(axes, table.errors.items()):
        t = np.arange(err.size) / fs
        ax.plot(t, err, lw=0.6)
        row = next(r for r in table.rows if r["method"] == label)
        ax.set_ylabel("pulses")
        ax.set_title(f"{label}: RMS {row['err_rms_pulses']:.3g} pulses, lag "
                     f"{'n/a' if row['lag_samples'] is None else format(row['lag_samples'], '.3g')}"
                     f" samples", fontsize=9, loc="left")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("time, s")
    fig.suptitle(f"zero-lag error against the {table.reference.replace('_', ' ')}")
    return fig


def save_figure(fig: Figure, path) -> None:
    """Write ``fig`` to ``path`` (.png, .pdf, .svg...); InputError naming the path if it cannot."""
    try:
        fig.savefig(path)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: cannot write the plot ({e})") from None


def pixel_size(fig: Figure) -> tuple[int, int]:
    """(width, height) in pixels of ``fig`` as :func:`figure_png` renders it."""
    w, h = (int(round(v)) for v in fig.get_size_inches() * DPI)
    return w, h


def style() -> dict:
    """matplotlib's settings (rcParams) as this process has them, but the backend: what a drawing
    process (rlgdemod.viz.drawing) takes on, so that its figures are the ones drawn here."""
    return {k: v for k, v in rcParams.items() if k != "backend"}


def set_style(params: dict) -> None:
    """Take on :func:`style`'s settings of another process."""
    with warnings.catch_warnings():  # a deprecated setting, set where it was set
        warnings.simplefilter("ignore")
        rcParams.update(params)


def figure_png(fig: Figure) -> bytes:
    """The figure as PNG bytes (Agg, whatever the backend).

    Laid out once, then drawn once: ``savefig`` with a layout engine draws the whole figure
    twice (once unrendered, for the layout); here the engine runs on its own (it measures only
    the labels) and is switched off for the one drawing that renders, then put back: 11 % less
    drawing CPU on a report's nine figures. The bytes are ``savefig``'s (a test compares them).
    """
    buf = io.BytesIO()
    engine, dpi = fig.get_layout_engine(), fig.dpi
    FigureCanvasAgg(fig)  # the renderer the layout measures with: the PNG's own
    try:
        fig.set_dpi(DPI)
        if engine is not None:
            engine.execute(fig)
            with rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
                fig.set_layout_engine(None)  # None: no engine at all (the rc says so here)
        fig.savefig(buf, format="png", dpi=DPI)
    finally:
        fig.set_dpi(dpi)
        if engine is not None:
            fig.set_layout_engine(engine)
    return buf.getvalue()

