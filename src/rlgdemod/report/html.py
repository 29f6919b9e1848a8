"""A self-contained HTML report of a demodulated record: the paper's figures, metrics, settings.

:func:`write_report` writes ``report.html`` (every figure embedded as a PNG data URI, so the folder
can be mailed as it is) and ``metrics.json`` into a folder, for one record (one or several gyros,
with or without a truth); :func:`write_compare_report` does the same overlaying several methods'
results on the same counts. Needs matplotlib (``pip install "rlgdemod[plot]"``); only its
object API is used, so no backend needs choosing.

The report holds, per gyro, the figures of :mod:`rlgdemod.viz.figures` (the seed paper's Fig. 2-6, the
spectrum before and after, the Allan deviation, the lag found by alignment and, with a truth, the
error against it); the metrics table of :func:`rlgdemod.metrics.evaluation.evaluate` (each value cell carries
``data-key``, ``data-axis`` and the full-precision ``data-value``); its notes; and every setting
used (``result.settings`` per gyro, then the report's own).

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
import json
from concurrent.futures import as_completed
from pathlib import Path
from typing import Any

import numpy as np

from rlgdemod.core.counter import CounterUnwrapper
from rlgdemod.errors import InputError
from rlgdemod.io.output_names import gyro_label
from rlgdemod.metrics.evaluation import evaluate_with_curves
from rlgdemod.metrics.kernels import is_blocks
from rlgdemod.metrics.passes import Passes
from rlgdemod.report.captions import compare_caption, figure_caption, subtitle, summary_rows
from rlgdemod.report.page import (METRICS_NAME, escape, html_page, kv_table, metrics_section,
                                  settings_table, summary_html)
from rlgdemod.viz import figure_data
from rlgdemod.viz.drawing import DRAW_APART_FROM_SAMPLES, Drawer

__all__ = ["write_report", "write_compare_report", "MISSING_MATPLOTLIB"]

#: The message when matplotlib is missing.
MISSING_MATPLOTLIB = 'the report needs matplotlib: pip install "rlgdemod[plot]"'

REPORT_NAME = "report.html"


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
    """Counts unwrapped per gyro where the settings name a counter width (no-op if already)."""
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
    """The metrics, and per gyro the curves they were read from (the figures draw those)."""
    return evaluate_with_curves(result, truth, counts=counts,
                                 pulse_arcsec=0.466 if pulse_arcsec is None else pulse_arcsec,
                                 settle_s=settle_s, gaps=getattr(result, "gaps", None))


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


def _png_html(png: bytes, size: tuple[int, int], fig_id: str, title: str, caption: str) -> str:
    """A figure's PNG (its width and height in pixels) as an embedded image with its caption."""
    w, h = size
    data = base64.b64encode(png).decode("ascii")
    return (f'<figure id="{escape(fig_id)}-figure"><img id="{escape(fig_id)}" '
            f'src="data:image/png;base64,{data}" width="{w}" height="{h}" alt="{escape(title)}">'
            f"<figcaption><b>{escape(title)}.</b> {caption}</figcaption></figure>")


def _figure_html(fig, fig_id: str, title: str, caption: str) -> str:
    figures = _figures()
    return _png_html(figures.figure_png(fig), figures.pixel_size(fig), fig_id, title, caption)


def _drawn_html(drawn, fig_id: str, title: str, caption: str) -> str:
    """:func:`_figure_html` of a figure drawn by a :class:`~rlgdemod.viz.drawing.Drawer`."""
    return _png_html(*drawn.result(), fig_id, title, caption)


# --------------------------------------------------------------------------------------------------
# one record


def _gyro_heading(j: int, n_gyros: int, gyro_names) -> tuple[str, str, str]:
    """A gyro's label ("gyro x", as the input names it), its section's id and heading."""
    name = None if gyro_names is None else str(gyro_names[j])
    label = gyro_label(name, j, n_gyros)
    heading = f"{label[0].upper()}{label[1:]}: figures" if label != "gyro" else "Figures"
    return label, f"gyro-{j}", heading


def _arw_notes(metrics: dict, allan: dict, label: str, j: int) -> None:
    """A turning record's Allan-derived ARW flagged in the metrics' notes (the table shows it)."""
    if not allan.get("turning"):
        return
    note = (f"zero_lag_arw_deg_per_sqrt_h and fir_arw_deg_per_sqrt_h are not angle random "
            f"walks: {label} turns (its 1 s rates vary by {allan['rate_std_1s_deg_per_h']:.4g} "
            f"deg/h, std), so its rate's Allan deviation is the motion; read the ARW of a "
            f"record at rest")
    notes = metrics["axes"][j].setdefault("notes", [])
    if note not in notes:
        notes.append(note)


def write_report(out_dir, counts, result, truth=None, *, metrics: dict | None = None,
                 title: str | None = None, extra_settings: dict | None = None,
                 pulse_arcsec: float | None = None, settle_s: float | None = None,
                 gyro_names=None, drawer: Drawer | None = None) -> Path:
    """Write ``report.html`` (self-contained) and ``metrics.json`` for one demodulated record.

    Parameters
    ----------
    out_dir : str or Path
        The folder, created if needed; files in it of the same names are replaced.
    counts : array_like
        The result's input: unwrapped counts, pulses, shape ``(n,)`` or ``(n, gyros)``. (Counts of
        a wrapping counter are unwrapped here when ``result.settings`` names ``counter_bits``.)
        Or a record on disk, read a block at a time (:func:`rlgdemod.report.stored.report_from_source`:
        counts, result and truth as :class:`~rlgdemod.metrics.kernels.Blocks`), in bounded memory.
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
    gyro_names : list of str, optional
        How the input names the gyros (:func:`rlgdemod.io.output_names.gyro_names`: ``x`` for
        ``counts_x``): the headings and titles say "gyro x"; default by index.
    drawer : rlgdemod.viz.drawing.Drawer, optional
        Draws the figures (the caller's, left open): a caller that knows the record is long
        starts it before demodulating, so that its processes import matplotlib meanwhile.
        Default: one made here, drawing apart from :data:`DRAW_APART_FROM_SAMPLES` samples.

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
    if is_blocks(counts):  # a record on disk (rlgdemod.report.stored): float64, unwrapped
        c, t = counts, truth
    else:
        c, t = _shape_check(counts, result, truth)
        c = _as_float(_unwrapped(c, result))
    # a long record's figures are drawn in child processes (rlgdemod.viz.drawing), started here
    # (or by the caller, earlier) so that they import matplotlib while the metrics are computed
    if drawer is not None:
        return _write_report(drawer, figures, out_dir, c, t, result, metrics, title,
                             extra_settings, pulse_arcsec, settle_s, gyro_names)
    with Drawer(apart=c.shape[0] >= DRAW_APART_FROM_SAMPLES) as own:
        return _write_report(own, figures, out_dir, c, t, result, metrics, title,
                             extra_settings, pulse_arcsec, settle_s, gyro_names)


def _write_report(drawer, figures, out_dir, c, t, result, metrics, title, extra_settings,
                  pulse_arcsec, settle_s, gyro_names) -> Path:
    curves = None
    if metrics is None:
        metrics, curves = _evaluate(result, t, c, pulse_arcsec, settle_s)
    pa = float(metrics.get("pulse_arcsec", 0.466 if pulse_arcsec is None else pulse_arcsec))
    out = _prepare_dir(out_dir)
    n_gyros = int(metrics["n_axes"])  # the metrics' key
    title = title or f"rlgdemod report: method {metrics['method']}"

    sections, nav, summary = [], [("summary", "Summary")], []
    labels = []
    # every figure's data computed on two threads, each figure drawn here as its data comes
    with Passes() as passes:
        pending = [_figure_data(passes, figures, figure_data.gyro_data(
            c, result, t, j, metrics=metrics, curves=None if curves is None else curves[j],
            gyro_names=gyro_names), metrics["axes"][j], t is not None) for j in range(n_gyros)]
        for j, (a, jobs) in enumerate(pending):
            ax_m = metrics["axes"][j]
            label, sec_id, heading = _gyro_heading(j, n_gyros, gyro_names)
            labels.append(label)
            nav.append((sec_id, heading))
            figs, lag = {}, None
            for name, job in jobs:
                if job is None:
                    figs[name] = (f'<p class="skipped" id="fig-{j}-gains-none"><b>'
                                  f'{escape(figures.FIGURES[name][0])}:</b> method '
                                  f"{escape(a.method)} strips no dither and reports no gains.</p>")
            named = {job: name for name, job in jobs if job is not None}
            drawn = {}
            for job in as_completed(named):  # drawn as their data come, placed in order
                name, data = named[job], job.result()
                drawn[name] = (drawer.submit(name, data), data)
            for name, (figure, data) in drawn.items():
                fig_title = figures.FIGURES[name][0]
                if name == "lag":
                    lag = data
                if name == "allan":
                    _arw_notes(metrics, data, label, j)
                if name == "gains" and data.get("kind") == "phasor":
                    fig_title = f"Fig. 3 ({a.method}): the dither's envelope and phase"
                figs[name] = _drawn_html(figure, f"fig-{j}-{name}", fig_title + (
                    f" ({label})" if label != "gyro" else ""), figure_caption(name, data, ax_m, pa))
            sections.append("\n".join([f'<section id="{sec_id}" class="gyro"><h2>'
                                       f"{escape(heading)}</h2>", *(figs[name] for name, _ in jobs),
                                       "</section>"]))
            summary.append((label, summary_rows(label, ax_m, lag) + _guard_rows(
                result.settings[j] if j < len(result.settings or []) else {})))

    body = [summary_html(summary), *sections]
    nav += [("metrics", "Metrics"), ("settings", "Settings")]
    cols = [(labels[j] if j < len(labels) else f"gyro {j}", ax)
            for j, ax in enumerate(metrics["axes"])]
    body.append(metrics_section([("", metrics)], [("", cols)], gyro_labels=labels))
    body.append(_settings_section([(labels[j] if j < len(labels) else f"gyro {j}", s)
                                   for j, s in enumerate(result.settings or [])],
                                  metrics, extra_settings))
    page = html_page(title, subtitle(metrics, t is not None), nav, body)
    return _write(out, page, metrics)


def _figure_data(passes: Passes, figures, a, ax_m: dict, with_truth: bool) -> tuple:
    """``(a, [(figure name, its data's pending result, or None: no gains to draw)])`` for one
    gyro's figures, each figure's data submitted to ``passes``."""
    jobs = []
    for name, (_, data_fn, _, needs_truth) in figures.FIGURES.items():
        if needs_truth and not with_truth:
            continue
        if name == "gains" and not figure_data.has_gains(a):
            jobs.append((name, None))
            continue
        kwargs = {}
        if name == "spectrum" and ax_m.get("dither", {}).get("dither_peak_hz") is not None:
            kwargs["dither_peak_hz"] = ax_m["dither"]["dither_peak_hz"]
        jobs.append((name, passes.submit(data_fn, a, **kwargs)))
    return a, jobs


def _guard_rows(settings: dict) -> list[tuple[str, str]]:
    """The read-error guard's counts for the summary table (none when it did not run)."""
    g = settings.get("read_error_guard", {}) if isinstance(settings, dict) else {}
    if "rejected" not in g:
        return []
    if not g.get("enabled", True):
        return [("samples rejected (read-error guard)", "guard off"),
                ("missing samples bridged", f"{g['bridged']}")]
    return [("samples rejected (read-error guard)",
             f"{g['rejected']}: {g['read_errors']} read errors, {g['jumps']} jumps followed, "
             f"{g['released']} released"),
            ("missing samples bridged", f"{g['bridged']}")]


def _settings_section(columns: list[tuple[str, dict]], metrics: dict, extra: dict | None,
                      per_method: list[tuple[str, list[tuple[str, dict]]]] | None = None) -> str:
    parts = ['<section id="settings"><h2>Settings</h2>']
    if per_method:
        for label, cols in per_method:
            parts.append(f"<h3>{escape(label)}</h3>")
            parts.append(settings_table(cols) if cols else "<p>no settings recorded</p>")
    else:
        parts.append("<h3>Demodulator (every setting used, per gyro)</h3>")
        parts.append(settings_table(columns) if columns else "<p>no settings recorded</p>")
    ev = {"settle_s": metrics.get("settle_s"), "settle_samples": metrics.get("settle_samples"),
          "pulse_arcsec": metrics.get("pulse_arcsec"),
          "fir_delay_samples": metrics.get("fir_delay_samples")}
    parts.append("<h3>Evaluation and report</h3>")
    rep = {**ev, "detail_window_s": figure_data.DETAIL_S,
           "drawing": f"series over {figure_data.DECIMATE_ABOVE} points drawn as a min/max "
                      f"envelope of {figure_data.ENVELOPE_BUCKETS} buckets (for drawing only)",
           **(extra or {})}
    parts.append(kv_table(rep))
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
                         settle_s: float | None = None, gyro_names=None) -> Path:
    """Write ``report.html`` and ``metrics.json`` overlaying several methods on the same counts.

    Parameters
    ----------
    out_dir : str or Path
        The folder, created if needed.
    counts : array_like
        The unwrapped counts all results were computed from, pulses, ``(n,)`` or ``(n, gyros)``.
    results : dict of str to DemodResult
        Method name -> its result (any objects with DemodResult's attributes), each the shape of
        ``counts``; the order is kept (the first gives the detail window).
    truth : array_like, optional
        The true angle, pulses.
    metrics : dict of str to dict, optional
        Method name -> :func:`rlgdemod.metrics.evaluation.evaluate`'s result (computed when absent).
    title, extra_settings, pulse_arcsec, settle_s, gyro_names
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
    n_gyros = int(m0["n_axes"])  # the metrics' key
    names = list(results)
    title = title or f"rlgdemod comparison: {', '.join(names)}"

    sections, nav = [], [("summary", "Summary")]
    summary = []
    labels = []
    for j in range(n_gyros):
        axes = {name: figure_data.gyro_data(c, r, t, j, metrics=metrics[name],
                                            curves=curves[name][j] if name in curves else None,
                                            gyro_names=gyro_names)
                for name, r in results.items()}
        glabel, sec_id, heading = _gyro_heading(j, n_gyros, gyro_names)
        labels.append(glabel)
        nav.append((sec_id, heading))
        parts = [f'<section id="{sec_id}" class="gyro"><h2>{escape(heading)}</h2>']
        lag = None
        for fname, (fig_title, _, _) in figures.COMPARE_FIGURES.items():
            fig, data = figures.make_compare_figure(fname, axes)
            if fname == "cmp_lag":
                lag = data
            if fig is None:
                continue
            parts.append(_figure_html(fig, f"fig-{j}-{fname}", fig_title + (
                f" ({glabel})" if glabel != "gyro" else ""), compare_caption(fname, data)))
        parts.append("</section>")
        sections.append("\n".join(parts))
        for name in names:
            lag_one = {"reference": lag["reference"],
                       "lag_samples": {"zero_lag": lag["lag_samples"][name]}}
            label = name if glabel == "gyro" else f"{name}, {glabel}"
            summary.append((label, summary_rows(label, metrics[name]["axes"][j], lag_one)))

    body = [summary_html(summary), *sections]
    nav += [("metrics", "Metrics"), ("settings", "Settings")]
    tables = [(labels[j] if labels[j] != "gyro" else "",
               [(name, metrics[name]["axes"][j]) for name in names]) for j in range(n_gyros)]
    body.append(metrics_section([(name, metrics[name]) for name in names], tables,
                                gyro_labels=labels))
    per_method = [(name, [(labels[j] if j < len(labels) else f"gyro {j}", s)
                          for j, s in enumerate(results[name].settings or [])])
                  for name in names]
    body.append(_settings_section([], m0, extra_settings, per_method=per_method))
    page = html_page(title, subtitle(m0, t is not None, methods=", ".join(names)), nav, body)
    return _write(out, page, metrics)


