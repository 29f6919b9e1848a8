"""The metrics of :func:`rlgdemod.metrics.evaluate` as a plain text table (:func:`format_table`),
and the pieces the HTML report lays out the same way: the groups (:data:`METRIC_GROUPS`), a key's
label and unit (:func:`split_unit`), a value's cell (:func:`format_cell`); and the cell of an
accuracy table, an error's RMS and max (:func:`format_error`: bench/accuracy_table.py and the
prototypes beside it).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rlgdemod.metrics.kernels import spread_and_peak

__all__ = ["format_table", "format_cell", "format_error", "split_unit", "METRIC_GROUPS"]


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


METRIC_GROUPS = (
    ("vs_fir", "against the time-aligned FIR (fir[k + delay])"),
    ("vs_truth", "against the truth"),
    ("dither", "residual dither"),
    ("allan", "Allan deviation of the rate"),
)


def split_unit(key: str) -> tuple[str, str]:
    if key == "n_samples" or key.endswith("_n_samples"):
        return key, "count"
    for suffix, unit in _UNITS:
        if key.endswith(suffix):
            return key[: -len(suffix)], unit
    return key, ""


def format_cell(v: Any) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.4g}"
    return str(v)


def format_error(error, rms_digits: int = 3, max_digits: int = 2) -> str:
    """``"RMS / max"`` of an error, pulses: ``max`` of its absolute value; one figure per gyro for
    a 2-D ``error`` (samples x gyros), the RMS figures first. NaN if it is empty.

    Examples
    --------
    >>> format_error(np.array([0.1, -0.3, 0.2]))
    '0.216 / 0.30'
    >>> format_error(np.array([[0.1, 1.0], [-0.1, -2.0]]))
    '0.100 1.581 / 0.10 2.00'
    """
    e = np.asarray(error, dtype=np.float64)
    columns = [e] if e.ndim < 2 else [np.ascontiguousarray(c) for c in e.reshape(len(e), -1).T]
    stats = [spread_and_peak(c.ravel(), "rms") for c in columns]
    return (" ".join(f"{rms:.{rms_digits}f}" for rms, _ in stats) + " / "
            + " ".join(f"{peak:.{max_digits}f}" for _, peak in stats))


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
        f"{'axis' if n_axes == 1 else 'axes'}, {format_cell(metrics.get('n_samples'))} samples = "
        f"{format_cell(metrics.get('duration_s'))} s at {format_cell(metrics.get('fs_hz'))} Hz",
        f"FIR delay {format_cell(metrics.get('fir_delay_samples'))} samples = "
        f"{format_cell(metrics.get('fir_delay_ms'))} ms; settling {format_cell(metrics.get('settle_s'))} s = "
        f"{format_cell(metrics.get('settle_samples'))} samples skipped; "
        f"{format_cell(metrics.get('pulse_arcsec'))} arcsec/pulse",
    ]
    rows: list[tuple[str, ...] | str] = []
    for group, title in METRIC_GROUPS:
        keys: list[str] = []
        for ax in axes:
            for key, value in ax.get(group, {}).items():
                if not isinstance(value, (list, tuple, dict)) and key not in keys:
                    keys.append(key)
        if not keys:
            continue
        rows.append(title)
        for key in keys:
            label, unit = split_unit(key)
            cells = [format_cell(ax.get(group, {}).get(key)) if key in ax.get(group, {}) else "-"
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
