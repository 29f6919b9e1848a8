"""A self-contained HTML report of a demodulated record: the paper's figures, metrics, settings.

:func:`write_report` writes ``report.html`` (every figure embedded as a PNG data URI, so the folder
can be mailed as it is) and ``metrics.json`` into a folder, for one record (one or several axes,
with or without a truth); :func:`write_compare_report` does the same overlaying several methods'
results on the same counts. Needs matplotlib (``pip install "rlgdemod[plot]"``); only its
object API is used, so no backend needs choosing.

The report holds, per axis, the figures of :mod:`rlgdemod.viz.figures` (the seed paper's Fig. 2-6, the
spectrum before and after, the Allan deviation, the lag found by alignment and, with a truth, the
error against it); the metrics table of :func:`rlgdemod.metrics.evaluation.evaluate` (each value cell carries
``data-key``, ``data-axis`` and the full-precision ``data-value``); its notes; and every setting
used (``result.settings`` per axis, then the report's own).

Examples
--------
>>> import tempfile, numpy as np
>>> from rlgdemod import demodulate
>>> from rlgdemod.report.html import write_report
>>> k = np.arange(8000)
>>> counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
>>> path = write_report(tempfile.mkdtemp(), counts, demodulate(counts, fs=4000.0))
>>> path.name, "Fig. 4" in path.read_text()
('report.html', True)
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from rlgdemod import __version__
from rlgdemod.core.counter import CounterUnwrapper
from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import evaluate_with_curves
from rlgdemod.metrics.table import METRIC_GROUPS, format_cell, split_unit
from rlgdemod.viz import figure_data

__all__ = ["write_report", "write_compare_report", "MISSING_MATPLOTLIB"]

#: The message when matplotlib is missing.
MISSING_MATPLOTLIB = 'the report needs matplotlib: pip install "rlgdemod[plot]"'

REPORT_NAME = "report.html"
METRICS_NAME = "metrics.json"


def _figures():
    """:mod:`rlgdemod.viz.figures`, imported when a figure is drawn: it needs matplotlib, the plot
    extra, and the rest of the report's code does not."""
    try:
        from rlgdemod.viz import figures
    except ImportError:
        raise InputError(MISSING_MATPLOTLIB) from None
    return figures


# --------------------------------------------------------------------------------------------------
# inputs


def _shape_check(counts, result, truth) -> tuple[np.ndarray, np.ndarray | None]:
    shape = np.shape(result.zero_lag)
    c = np.asarray(counts)
    if c.shape != shape:
        if c.size == int(np.prod(shape)) and c.shape[:1] == shape[:1]:
            c = c.reshape(shape)
        else:
            raise InputError(f"counts have shape {c.shape}, the result {shape}")
    if c.dtype.kind not in "iuf":
        raise InputError(f"counts must be numbers, got dtype {c.dtype}")
    t = None
    if truth is not None:
        t = np.asarray(truth, dtype=np.float64)
        if t.shape != shape:
            if t.size == int(np.prod(shape)) and t.shape[:1] == shape[:1]:
                t = t.reshape(shape)
            else:
                raise InputError(f"truth has shape {t.shape}, the result {shape}")
    return c, t


def _unwrapped(counts: np.ndarray, result) -> np.ndarray:
    """Counts unwrapped per axis where the settings name a counter width (no-op if already)."""
    settings = getattr(result, "settings", None) or []
    out = np.asarray(counts, dtype=np.int64) if counts.dtype.kind in "iu" else counts
    cols = [out] if out.ndim == 1 else [out[:, j] for j in range(out.shape[1])]
    fixed = []
    for j, col in enumerate(cols):
        bits = settings[j].get("counter_bits") if j < len(settings) and isinstance(
            settings[j], dict) else None
        if bits and col.dtype.kind in "iu" and int(bits) < 64:
            col = CounterUnwrapper(int(bits)).process(col)
        fixed.append(col)
    return fixed[0] if out.ndim == 1 else np.stack(fixed, axis=1)


def _as_float(counts: np.ndarray) -> np.ndarray:
    """The counts as float64 once, for the metrics and the figures alike (each would convert)."""
    return np.asarray(counts, dtype=np.float64)


def _evaluate(result, truth, counts, pulse_arcsec, settle_s) -> tuple[dict, list[dict]]:
    """The metrics, and per axis the curves they were read from (the figures draw those)."""
    return evaluate_with_curves(result, truth, counts=counts,
                                 pulse_arcsec=0.466 if pulse_arcsec is None else pulse_arcsec,
                                 settle_s=settle_s)


def check_out_dir(out_dir) -> Path:
    """The report's folder as a Path; InputError when it is an existing file (checked before any
    work by the command line, and again when the folder is made)."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: exists and is not a folder (the report's folder)")
    return out


def _prepare_dir(out_dir) -> Path:
    out = check_out_dir(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{out}: cannot create the folder ({exc.strerror or exc})") from None
    return out


# --------------------------------------------------------------------------------------------------
# HTML pieces

_CSS = """
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1d1d1f;
       max-width: 1040px; margin: 0 auto; padding: 1.2em 1.5em 3em; }
h1 { font-size: 1.6em; margin: 0.2em 0; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { margin-top: 1.6em; }
.sub { color: #555; margin: 0; }
nav { margin: 1em 0; padding: 0.6em 0.9em; background: #f5f5f7; border-radius: 6px; }
nav a { margin-right: 1.1em; white-space: nowrap; }
figure { margin: 1.4em 0 2em; }
figure img { display: block; width: 100%; max-width: 990px; height: auto; border: 1px solid #ddd; }
figcaption { color: #333; margin-top: 0.4em; font-size: 0.93em; }
.wide { overflow-x: auto; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.9em; }
table.summary td.num { white-space: nowrap; }
th, td { border: 1px solid #ccc; padding: 0.22em 0.6em; text-align: left; vertical-align: top; }
th { background: #f0f0f3; }
td.num { text-align: right; font-variant-numeric: tabular-nums; font-family: ui-monospace,
         "SFMono-Regular", Menlo, Consolas, monospace; }
tr.group th { background: #e4e8f0; text-align: left; }
.unit { color: #666; }
.notes li { color: #7a4b00; }
footer { margin-top: 3em; color: #777; font-size: 0.85em; }
"""

_SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) { ok++; }
  }
  var b = document.body.dataset;
  b.imagesLoaded = ok;
  b.imagesTotal = imgs.length;
  b.metricsTables = document.querySelectorAll('table.metrics').length;
  b.metricsCells = document.querySelectorAll('table.metrics td[data-key]').length;
  b.ready = 'yes';
});
"""


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _num(v: Any) -> str:
    """A value as the table shows it (4 significant digits, as the text table)."""
    return format_cell(v)


def _data_value(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def _img(fig, fig_id: str, alt: str) -> str:
    figures = _figures()
    png = figures.figure_png(fig)
    w, h = (int(round(v)) for v in fig.get_size_inches() * figures.DPI)
    data = base64.b64encode(png).decode("ascii")
    return (f'<img id="{_e(fig_id)}" src="data:image/png;base64,{data}" width="{w}" height="{h}" '
            f'alt="{_e(alt)}">')


def _figure_html(fig, fig_id: str, title: str, caption: str) -> str:
    return (f'<figure id="{_e(fig_id)}-figure">{_img(fig, fig_id, title)}'
            f"<figcaption><b>{_e(title)}.</b> {caption}</figcaption></figure>")


def _metrics_table(columns: list[tuple[str, dict]], table_id: str) -> str:
    """One row per scalar metric, one column per (label, axis entry); cells carry their key."""
    head = "".join(f"<th>{_e(label)}</th>" for label, _ in columns)
    rows = []
    for group, title in METRIC_GROUPS:
        keys: list[str] = []
        for _, ax in columns:
            for key, value in ax.get(group, {}).items():
                if not isinstance(value, (list, tuple, dict)) and key not in keys:
                    keys.append(key)
        if not keys:
            continue
        rows.append(f'<tr class="group"><th colspan="{2 + len(columns)}">{_e(title)}</th></tr>')
        for key in keys:
            label, unit = split_unit(key)
            cells = []
            for _, ax in columns:
                g = ax.get(group, {})
                if key not in g:
                    cells.append('<td class="num">-</td>')
                    continue
                v = g[key]
                cls = "num" if isinstance(v, (int, float, np.integer, np.floating)) or v is None \
                    else "txt"
                cells.append(f'<td class="{cls}" data-key="{_e(group + "." + key)}" '
                             f'data-axis="{_e(ax.get("axis", 0))}" '
                             f'data-value="{_e(_data_value(v))}">{_e(_num(v))}</td>')
            rows.append(f'<tr><td title="{_e(key)}">{_e(label)}</td>'
                        f'<td class="unit">{_e(unit)}</td>{"".join(cells)}</tr>')
    return (f'<div class="wide"><table class="metrics" id="{_e(table_id)}"><thead><tr>'
            f"<th>metric</th><th>unit</th>{head}</tr></thead><tbody>{''.join(rows)}</tbody>"
            f"</table></div>")


_RECORD_KEYS = (("method", ""), ("n_axes", "count"), ("n_samples", "count"), ("duration_s", "s"),
                ("fs_hz", "Hz"), ("pulse_arcsec", "arcsec per pulse"),
                ("fir_delay_samples", "samples"), ("fir_delay_ms", "ms"),
                ("settle_samples", "samples"), ("settle_s", "s"))


def _record_table(columns: list[tuple[str, dict]]) -> str:
    head = "".join(f"<th>{_e(label)}</th>" for label, _ in columns)
    rows = []
    for key, unit in _RECORD_KEYS:
        cells = "".join(f'<td class="num" data-key="{_e(key)}" data-value="'
                        f'{_e(_data_value(m.get(key)))}">{_e(_num(m.get(key)))}</td>'
                        for _, m in columns)
        rows.append(f'<tr><td>{_e(key)}</td><td class="unit">{_e(unit)}</td>{cells}</tr>')
    return (f'<table class="record"><thead><tr><th>record</th><th>unit</th>{head}</tr></thead>'
            f"<tbody>{''.join(rows)}</tbody></table>")


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _settings_table(columns: list[tuple[str, dict]]) -> str:
    flat = [(label, _flatten(s)) for label, s in columns]
    keys: list[str] = []
    for _, s in flat:
        keys += [k for k in s if k not in keys]
    head = "".join(f"<th>{_e(label)}</th>" for label, _ in flat)
    rows = []
    for key in keys:
        cells = "".join(f'<td class="num">{_e(_setting_text(s.get(key, "-")))}</td>'
                        for _, s in flat)
        rows.append(f"<tr><td>{_e(key)}</td>{cells}</tr>")
    return (f'<div class="wide"><table class="settings"><thead><tr><th>setting (unit in the '
            f"name)</th>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table></div>")


def _setting_text(v: Any) -> str:
    if v is None:
        return "none"
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.6g}"
    if isinstance(v, (list, tuple)):
        return ", ".join(_setting_text(x) for x in v)
    return str(v)


def _kv_table(d: dict, klass: str = "settings") -> str:
    rows = "".join(f"<tr><td>{_e(k)}</td><td>{_e(_setting_text(v))}</td></tr>"
                   for k, v in _flatten(d).items())
    return f'<table class="{klass}"><tbody>{rows}</tbody></table>'


def _page(title: str, subtitle: str, nav: list[tuple[str, str]], body: list[str]) -> str:
    now = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    links = "".join(f'<a href="#{_e(a)}">{_e(t)}</a>' for a, t in nav)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{_e(title)}</title><style>{_CSS}</style></head>\n<body>\n"
            f"<header><h1>{_e(title)}</h1><p class=\"sub\">{subtitle}</p></header>\n"
            f"<nav>{links}</nav>\n" + "\n".join(body) +
            f"\n<footer>Written by rlgdemod {_e(__version__)} on {_e(now)}. Angles in pulses "
            f"(arcsec on the right-hand axes); figures drawn from every sample, long series "
            f"through a min/max envelope per pixel column; every number computed from every "
            f"sample. "
            f"The metrics are also in {METRICS_NAME} beside this file.</footer>\n"
            f"<script>{_SCRIPT}</script>\n</body></html>\n")


def _subtitle(m: dict, has_truth: bool, methods: str | None = None) -> str:
    n_axes = m["n_axes"]
    parts = [f"method {methods or m['method']}", f"{n_axes} {'axis' if n_axes == 1 else 'axes'}",
             f"{m['n_samples']} samples = {_num(m['duration_s'])} s at {_num(m['fs_hz'])} Hz",
             f"FIR delay {m['fir_delay_samples']} samples = {_num(m['fir_delay_ms'])} ms",
             f"settling {_num(m['settle_s'])} s skipped by the metrics",
             f"{_num(m['pulse_arcsec'])} arcsec per pulse",
             "with truth" if has_truth else "no truth: judged against the time-aligned FIR"]
    return _e(" · ".join(parts))


def _f(v, unit="", digits=4) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}" + (f" {unit}" if unit else "")


# --------------------------------------------------------------------------------------------------
# one record


def _captions(name: str, d: dict, ax_m: dict, pa: float) -> str:
    """The caption of figure ``name``, quoting its data (the numbers the table also shows)."""
    if name == "raw":
        return (f"The counter angle as read (top) and the dither amount counts − stripped, the "
                f"stripper's zero-latency estimate of the dither (bottom; settled peak "
                f"{_f(d['dither_peak_pulses'], 'pulses')} = "
                f"{_f(d['dither_peak_pulses'] * pa, 'arcsec')}). Paper: ±500 pulses of dither.")
    if name == "gains":
        n1, n2 = d["names"]
        if (n1, n2) != ("w1", "w2"):
            return (f"The method {d['method']}'s two coefficients {n1}, {n2}: final "
                    f"{n1} = {d['w1_final']:.5g}, {n2} = {d['w2_final']:.5g}; the dotted line is "
                    f"where the metrics start.")
        return (f"The stripper's gains on the band-passed reference y(k), y(k−1): final "
                f"w1 = {d['w1_final']:.5g}, w2 = {d['w2_final']:.5g}. They track the dither's "
                f"amplitude and phase; the dotted line is where the metrics start.")
    if name == "strip_error":
        return (f"stripped[k] − fir[k + {d['delay']}]: the stripping error against the FIR "
                f"shifted {d['delay']} samples forward (its exact low-passed angle). Std "
                f"{_f(d['std_pulses'], 'pulses')} = {_f(d['std_pulses'] * pa, 'arcsec')}, max |e| "
                f"{_f(d['max_abs_pulses'], 'pulses')}; {100 * d['within_band']:.1f} % of samples "
                f"within ±1 pulse (table: strip_err). Paper: within ±1 pulse.")
    if name == "increment_error":
        return (f"The {d['window_ms']:g} ms ({d['window_samples']}-sample) cumulative angle "
                f"increment of the stripped output minus that of the aligned FIR: std "
                f"{_f(d['std_pulses'], 'pulses')}, max |e| {_f(d['max_abs_pulses'], 'pulses')} = "
                f"{_f(d['max_abs_pulses'] * pa, 'arcsec')} (table: increment_err). Paper: within "
                f"±2 pulses.")
    if name == "tracking":
        i0, i1 = d["detail_start"], d["detail_stop"]
        return (f"(a) The zero-latency output and the time-aligned FIR over the whole record; "
                f"(b) the {i1 - i0}-sample detail (samples {i0}..{i1 - 1}) with the fastest "
                f"rotation ({d['detail_rate_deg_s']:.3g} deg/s), with the FIR as it comes out, "
                f"{d['delay']} samples late; (c) the zero-latency error in that detail (std "
                f"{_f(d['detail_err_std_pulses'], 'pulses')}). Whole settled record: std "
                f"{_f(d['err_std_pulses'], 'pulses')}, max |e| "
                f"{_f(d['err_max_abs_pulses'], 'pulses')} (table: zero_lag_err).")
    if name == "spectrum":
        sup = d["suppression_db"]
        parts = ", ".join(f"{k.replace('_', '-')} {_f(v, 'dB')}" for k, v in sup.items())
        return (f"Amplitude spectra (1 s Hann segments, averaged; {d['resolution_hz']:g} Hz "
                f"resolution) of the counts and of each output minus the {d['reference']}. At the "
                f"dither, {d['peak_hz']:.2f} Hz, the raw dither is "
                f"{_f(d['peak_amplitude_pulses']['raw'], 'pulses')}; suppressed by {parts} "
                f"(table: residual dither). A residual at the noise floor reads as the floor.")
    if name == "allan":
        arw = d["arw_deg_per_sqrt_h"]
        parts = ", ".join(f"{k.replace('_', '-')} {_f(v, 'deg/sqrt(h)')}" for k, v in arw.items())
        return (f"Overlapping Allan deviation of the rate of the settled outputs (deg/h = arcsec/s)"
                f". Angle random walk read at τ = 1 s: {parts}. On a moving record the outputs' "
                f"curves show the motion; the error's curve (with a truth) shows the noise.")
    if name == "lag":
        lags = d["lag_samples"]
        fs = d["fs"]
        parts = "; ".join(
            f"{k.replace('_', '-')} {lags[k]:+.3f} samples = {1000 * lags[k] / fs:+.4f} ms"
            if lags[k] is not None else f"{k.replace('_', '-')} undefined" for k in lags)
        return (f"RMS misfit (mean removed, so an offset is not a lag) of each output against the "
                f"{d['reference']} shifted by s samples; the minimum, refined by a parabola, is "
                f"the lag found: {parts}. The FIR's nominal delay is {d['delay']} samples.")
    if name == "truth_error":
        r, mx = d["rms_pulses"], d["max_abs_pulses"]
        return (f"Each output minus the truth over the settled record. Zero-latency: RMS "
                f"{_f(r['zero_lag'], 'pulses')} = {_f(r['zero_lag'] * pa, 'arcsec')}, max |e| "
                f"{_f(mx['zero_lag'], 'pulses')}; stripped: RMS {_f(r['stripped'], 'pulses')}; the "
                f"FIR as output ({d['delay']} samples late): RMS {_f(r['fir'], 'pulses')}, max |e| "
                f"{_f(mx['fir'], 'pulses')} (table: against the truth).")
    return ""


def _lag_text(v) -> str:
    return "undefined" if v is None else f"{v:+.3f} samples"


def _summary_rows(label: str, ax_m: dict, lag: dict) -> list[tuple[str, str]]:
    vf, vt, di = ax_m.get("vs_fir", {}), ax_m.get("vs_truth", {}), ax_m.get("dither", {})
    rows = [
        ("stripping error vs aligned FIR, std", _f(vf.get("strip_err_std_pulses"), "pulses") +
         f" = {_f(vf.get('strip_err_std_arcsec'), 'arcsec')}"),
        ("stripping error vs aligned FIR, max |e|",
         _f(vf.get("strip_err_max_abs_pulses"), "pulses")),
        (f"{_f(vf.get('increment_window_ms'))} ms increment error, max |e|",
         _f(vf.get("increment_err_max_abs_pulses"), "pulses")),
        ("zero-latency output vs aligned FIR, std",
         _f(vf.get("zero_lag_err_std_pulses"), "pulses")),
    ]
    if vt:
        rows += [("zero-latency error vs truth, RMS",
                  _f(vt.get("zero_lag_err_rms_pulses"), "pulses") +
                  f" = {_f(vt.get('zero_lag_err_rms_arcsec'), 'arcsec')}"),
                 ("zero-latency error vs truth, max |e|",
                  _f(vt.get("zero_lag_err_max_abs_pulses"), "pulses"))]
    zl = lag["lag_samples"].get("zero_lag")
    fl = lag["lag_samples"].get("fir")
    text = f"{_lag_text(zl)}" if "fir" not in lag["lag_samples"] else (
        f"zero-latency {_lag_text(zl)}, FIR {_lag_text(fl)}")
    rows.append((f"lag found by alignment with the {lag['reference']}", text))
    if di.get("zero_lag_residual_dither_db") is not None:
        rows.append(("dither suppression at the dither peak (zero-latency)",
                     _f(di.get("zero_lag_residual_dither_db"), "dB") +
                     f" at {_f(di.get('dither_peak_hz'), 'Hz')}"))
    return rows


def write_report(out_dir, counts, result, truth=None, *, metrics: dict | None = None,
                 title: str | None = None, extra_settings: dict | None = None,
                 pulse_arcsec: float | None = None, settle_s: float | None = None) -> Path:
    """Write ``report.html`` (self-contained) and ``metrics.json`` for one demodulated record.

    Parameters
    ----------
    out_dir : str or Path
        The folder, created if needed; files in it of the same names are replaced.
    counts : array_like
        The result's input: unwrapped counts, pulses, shape ``(n,)`` or ``(n, axes)``. (Counts of
        a wrapping counter are unwrapped here when ``result.settings`` names ``counter_bits``.)
    result : DemodResult
        The demodulation of ``counts``.
    truth : array_like, optional
        The true angle, pulses, same shape: adds the error against it and the lag against it.
    metrics : dict, optional
        :func:`rlgdemod.metrics.evaluation.evaluate`'s result for this record (computed here when absent,
        with ``counts``, ``truth``, ``pulse_arcsec`` and ``settle_s``).
    title : str, optional
        The page's title.
    extra_settings : dict, optional
        More settings to list (input file, format, ...), shown with the result's.
    pulse_arcsec : float, optional
        Angle of one pulse, arcsec (default: the metrics', else 0.466).
    settle_s : float, optional
        Span skipped by the metrics, s (default: :func:`rlgdemod.metrics.evaluation.default_settle_s`).

    Returns
    -------
    Path
        The path of ``report.html``.

    Raises
    ------
    InputError
        matplotlib missing (the message says how to install it), shapes that do not match, a
        record too short for the metrics, or a folder that cannot be written.
    """
    figures = _figures()
    c, t = _shape_check(counts, result, truth)
    c = _as_float(_unwrapped(c, result))
    curves = None
    if metrics is None:
        metrics, curves = _evaluate(result, t, c, pulse_arcsec, settle_s)
    pa = float(metrics.get("pulse_arcsec", 0.466 if pulse_arcsec is None else pulse_arcsec))
    out = _prepare_dir(out_dir)
    n_axes = int(metrics["n_axes"])
    title = title or f"rlgdemod report: method {metrics['method']}"

    sections, nav, summary = [], [("summary", "Summary")], []
    for j in range(n_axes):
        a = figure_data.axis_data(c, result, t, j, metrics=metrics,
                            curves=None if curves is None else curves[j])
        ax_m = metrics["axes"][j]
        sec_id = f"axis-{j}"
        nav.append((sec_id, f"Axis {j} figures" if n_axes > 1 else "Figures"))
        parts = [f'<section id="{sec_id}" class="axis"><h2>'
                 f'{"Axis " + str(j) + ": figures" if n_axes > 1 else "Figures"}</h2>']
        lag = None
        for name, (fig_title, _, _, needs_truth) in figures.FIGURES.items():
            if needs_truth and t is None:
                continue
            if name == "gains" and not figure_data.has_gains(a):
                parts.append(f'<p class="skipped" id="fig-{j}-gains-none"><b>{_e(fig_title)}:</b> '
                             f"method {_e(a.method)} strips no dither and reports no gains.</p>")
                continue
            kwargs = {}
            if name == "spectrum" and ax_m.get("dither", {}).get("dither_peak_hz") is not None:
                kwargs["dither_peak_hz"] = ax_m["dither"]["dither_peak_hz"]
            fig, data = figures.make_figure(name, a, **kwargs)
            if name == "lag":
                lag = data
            parts.append(_figure_html(fig, f"fig-{j}-{name}", fig_title + (
                f" (axis {j})" if n_axes > 1 else ""), _captions(name, data, ax_m, pa)))
        parts.append("</section>")
        sections.append("\n".join(parts))
        summary.append((f"axis {j}", _summary_rows(f"axis {j}", ax_m, lag)))

    body = [_summary_html(summary), *sections]
    nav += [("metrics", "Metrics"), ("settings", "Settings")]
    cols = [(f"axis {ax.get('axis', j)}", ax) for j, ax in enumerate(metrics["axes"])]
    body.append(_metrics_section([("", metrics)], [("", cols)]))
    body.append(_settings_section([(f"axis {j}", s) for j, s in enumerate(result.settings or [])],
                                  metrics, extra_settings))
    page = _page(title, _subtitle(metrics, t is not None), nav, body)
    return _write(out, page, metrics)


def _summary_html(summary: list[tuple[str, list[tuple[str, str]]]], head: str = "") -> str:
    labels = [label for label, _ in summary]
    names = [name for name, _ in summary[0][1]] if summary else []
    rows = []
    for i, name in enumerate(names):
        cells = "".join(f"<td class=\"num\">{_e(rows_[i][1]) if i < len(rows_) else ''}</td>"
                        for _, rows_ in summary)
        rows.append(f"<tr><td>{_e(name)}</td>{cells}</tr>")
    hcells = "".join(f"<th>{_e(lbl)}</th>" for lbl in labels)
    return (f'<section id="summary"><h2>Summary</h2>{head}<div class="wide"><table class="summary">'
            f"<thead><tr><th>figure of merit</th>{hcells}</tr></thead><tbody>{''.join(rows)}"
            f"</tbody></table></div></section>")


def _metrics_section(records: list[tuple[str, dict]],
                     tables: list[tuple[str, list[tuple[str, dict]]]]) -> str:
    parts = ['<section id="metrics"><h2>Metrics</h2>',
             "<p>From <code>rlgdemod.metrics.evaluation.evaluate</code>; the key names carry their units. "
             "“Aligned FIR” is fir[k + delay], the FIR's exact low-passed angle of sample "
             "k.</p>"]
    parts.append(_record_table([(label or "value", m) for label, m in records]))
    for i, (label, cols) in enumerate(tables):
        if label:
            parts.append(f"<h3>{_e(label)}</h3>")
        parts.append(_metrics_table(cols, "metrics-table" if i == 0 else f"metrics-table-{i}"))
    notes = []
    for label, m in records:
        for j, ax in enumerate(m.get("axes", [])):
            for note in ax.get("notes", []):
                notes.append(f"<li>{_e((label + ', ') if label else '')}axis "
                             f"{_e(ax.get('axis', j))}: {_e(note)}</li>")
    if notes:
        parts.append(f'<h3>Notes</h3><ul class="notes">{"".join(notes)}</ul>')
    parts.append("</section>")
    return "\n".join(parts)


def _settings_section(columns: list[tuple[str, dict]], metrics: dict, extra: dict | None,
                      per_method: list[tuple[str, list[tuple[str, dict]]]] | None = None) -> str:
    parts = ['<section id="settings"><h2>Settings</h2>']
    if per_method:
        for label, cols in per_method:
            parts.append(f"<h3>{_e(label)}</h3>")
            parts.append(_settings_table(cols) if cols else "<p>no settings recorded</p>")
    else:
        parts.append("<h3>Demodulator (every setting used, per axis)</h3>")
        parts.append(_settings_table(columns) if columns else "<p>no settings recorded</p>")
    ev = {"settle_s": metrics.get("settle_s"), "settle_samples": metrics.get("settle_samples"),
          "pulse_arcsec": metrics.get("pulse_arcsec"),
          "fir_delay_samples": metrics.get("fir_delay_samples")}
    parts.append("<h3>Evaluation and report</h3>")
    rep = {**ev, "detail_window_s": figure_data.DETAIL_S,
           "drawing": f"series over {figure_data.DECIMATE_ABOVE} points drawn as a min/max "
                      f"envelope of {figure_data.ENVELOPE_BUCKETS} buckets (for drawing only)",
           **(extra or {})}
    parts.append(_kv_table(rep))
    parts.append("</section>")
    return "\n".join(parts)


def _write(out: Path, page: str, metrics: Any) -> Path:
    path = out / REPORT_NAME
    try:
        path.write_text(page, encoding="utf-8")
        (out / METRICS_NAME).write_text(json.dumps(metrics, indent=2, allow_nan=False) + "\n",
                                        encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{out}: cannot write the report ({exc.strerror or exc})") from None
    return path


# --------------------------------------------------------------------------------------------------
# several methods


def write_compare_report(out_dir, counts, results: dict, truth=None, *,
                         metrics: dict | None = None, title: str | None = None,
                         extra_settings: dict | None = None, pulse_arcsec: float | None = None,
                         settle_s: float | None = None) -> Path:
    """Write ``report.html`` and ``metrics.json`` overlaying several methods on the same counts.

    Parameters
    ----------
    out_dir : str or Path
        The folder, created if needed.
    counts : array_like
        The unwrapped counts all results were computed from, pulses, ``(n,)`` or ``(n, axes)``.
    results : dict of str to DemodResult
        Method name -> its result (any objects with DemodResult's attributes), each the shape of
        ``counts``; the order is kept (the first gives the detail window).
    truth : array_like, optional
        The true angle, pulses.
    metrics : dict of str to dict, optional
        Method name -> :func:`rlgdemod.metrics.evaluation.evaluate`'s result (computed when absent).
    title, extra_settings, pulse_arcsec, settle_s
        As :func:`write_report`.

    Returns
    -------
    Path
        The path of ``report.html``.

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> from rlgdemod import demodulate
    >>> k = np.arange(8000)
    >>> counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    >>> res = {m: demodulate(counts, fs=4000.0, method=m) for m in ("kalman", "fir")}
    >>> path = write_compare_report(tempfile.mkdtemp(), counts, res)
    >>> "kalman" in path.read_text() and "fir" in path.read_text()
    True
    """
    figures = _figures()
    if not results:
        raise InputError("no results to compare")
    first = next(iter(results.values()))
    c, t = _shape_check(counts, first, truth)
    for name, r in results.items():
        if np.shape(r.zero_lag) != np.shape(first.zero_lag):
            raise InputError(f"result {name!r} has shape {np.shape(r.zero_lag)}, the first "
                             f"{np.shape(first.zero_lag)}")
    c = _as_float(_unwrapped(c, first))
    metrics = dict(metrics or {})
    curves: dict[str, list[dict]] = {}
    for name, r in results.items():
        if name not in metrics:
            metrics[name], curves[name] = _evaluate(r, t, c, pulse_arcsec, settle_s)
    m0 = metrics[next(iter(results))]
    out = _prepare_dir(out_dir)
    n_axes = int(m0["n_axes"])
    names = list(results)
    title = title or f"rlgdemod comparison: {', '.join(names)}"

    sections, nav = [], [("summary", "Summary")]
    summary = []
    for j in range(n_axes):
        axes = {name: figure_data.axis_data(c, r, t, j, metrics=metrics[name],
                                      curves=curves[name][j] if name in curves else None)
                for name, r in results.items()}
        sec_id = f"axis-{j}"
        nav.append((sec_id, f"Axis {j} figures" if n_axes > 1 else "Figures"))
        parts = [f'<section id="{sec_id}" class="axis"><h2>'
                 f'{"Axis " + str(j) + ": figures" if n_axes > 1 else "Figures"}</h2>']
        lag = None
        for fname, (fig_title, _, _) in figures.COMPARE_FIGURES.items():
            fig, data = figures.make_compare_figure(fname, axes)
            if fname == "cmp_lag":
                lag = data
            if fig is None:
                continue
            parts.append(_figure_html(fig, f"fig-{j}-{fname}", fig_title + (
                f" (axis {j})" if n_axes > 1 else ""), _compare_caption(fname, data)))
        parts.append("</section>")
        sections.append("\n".join(parts))
        for name in names:
            lag_one = {"reference": lag["reference"],
                       "lag_samples": {"zero_lag": lag["lag_samples"][name]}}
            label = name if n_axes == 1 else f"{name}, axis {j}"
            summary.append((label, _summary_rows(label, metrics[name]["axes"][j], lag_one)))

    body = [_summary_html(summary), *sections]
    nav += [("metrics", "Metrics"), ("settings", "Settings")]
    tables = [(f"axis {j}" if n_axes > 1 else "",
               [(name, metrics[name]["axes"][j]) for name in names]) for j in range(n_axes)]
    body.append(_metrics_section([(name, metrics[name]) for name in names], tables))
    per_method = [(name, [(f"axis {j}", s) for j, s in enumerate(results[name].settings or [])])
                  for name in names]
    body.append(_settings_section([], m0, extra_settings, per_method=per_method))
    page = _page(title, _subtitle(m0, t is not None, methods=", ".join(names)), nav, body)
    return _write(out, page, metrics)


def _compare_caption(name: str, d: dict) -> str:
    if name == "cmp_detail":
        ms = 1000.0 * (d["detail_stop"] - d["detail_start"]) / d["fs"]
        return (f"Each method's zero-latency output in the {ms:.0f} ms window of fastest rotation "
                f"(samples {d['detail_start']}..{d['detail_stop'] - 1}), with the time-aligned FIR"
                f"{' and the truth' if d['truth_detail'] is not None else ''}.")
    if name == "cmp_error":
        parts = "; ".join(
            f"{k}: {'RMS' if 'rms_pulses' in s else 'std'} "
            f"{_f(s.get('rms_pulses', s.get('std_pulses')), 'pulses')}, max |e| "
            f"{_f(s['max_abs_pulses'], 'pulses')}" for k, s in d["stats"].items())
        return (f"Each method's zero-latency output minus the {d['reference']} over the settled "
                f"record (top) and in the detail window (bottom): {parts}.")
    if name == "cmp_spectrum":
        parts = ", ".join(f"{k} {_f(v, 'dB')}" for k, v in d["suppression_db"].items())
        return (f"Amplitude spectra of the counts and of each zero-latency output minus the "
                f"{d['reference']}; at the dither ({d['peak_hz']:.2f} Hz): {parts}.")
    if name == "cmp_allan":
        parts = ", ".join(f"{k} {_f(v, 'deg/sqrt(h)')}" for k, v in d["arw_deg_per_sqrt_h"].items())
        return f"Overlapping Allan deviation of the rate, deg/h. ARW at τ = 1 s: {parts}."
    if name == "cmp_lag":
        parts = ", ".join(f"{k} {_lag_text(v)}" for k, v in d["lag_samples"].items())
        return (f"RMS misfit of each zero-latency output against the {d['reference']} shifted by s "
                f"samples; lag found: {parts}.")
    if name == "cmp_gains":
        return "The stripping gains w1 (solid), w2 (dashed) of the methods that report them."
    return ""
