"""The report's HTML, built from plain dicts: the page with its style, and its tables (metrics,
record, settings, summary), each value escaped; the metrics table's cells carry ``data-key``,
``data-axis`` and the full-precision ``data-value``.
"""

from __future__ import annotations

import datetime as _dt
import html
from typing import Any

import numpy as np

from rlgdemod import __version__
from rlgdemod.metrics.table import METRIC_GROUPS, format_cell, split_unit

__all__ = ["html_page", "metrics_section", "metrics_table", "record_table", "settings_table",
           "summary_html", "kv_table", "escape", "cell_text", "data_value", "setting_text",
           "flatten", "METRICS_NAME", "CSS"]


METRICS_NAME = "metrics.json"


CSS = """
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


def escape(x: Any) -> str:
    return html.escape(str(x), quote=True)


def cell_text(v: Any) -> str:
    """A value as the table shows it (4 significant digits, as the text table)."""
    return format_cell(v)


def data_value(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v)).lower()
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def metrics_table(columns: list[tuple[str, dict]], table_id: str) -> str:
    """One row per scalar metric, one column per (label, axis entry); cells carry their key."""
    head = "".join(f"<th>{escape(label)}</th>" for label, _ in columns)
    rows = []
    for group, title in METRIC_GROUPS:
        keys: list[str] = []
        for _, ax in columns:
            for key, value in ax.get(group, {}).items():
                if not isinstance(value, (list, tuple, dict)) and key not in keys:
                    keys.append(key)
        if not keys:
            continue
        rows.append(f'<tr class="group"><th colspan="{2 + len(columns)}">{escape(title)}</th></tr>')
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
                cells.append(f'<td class="{cls}" data-key="{escape(group + "." + key)}" '
                             f'data-axis="{escape(ax.get("axis", 0))}" '
                             f'data-value="{escape(data_value(v))}">{escape(cell_text(v))}</td>')
            rows.append(f'<tr><td title="{escape(key)}">{escape(label)}</td>'
                        f'<td class="unit">{escape(unit)}</td>{"".join(cells)}</tr>')
    return (f'<div class="wide"><table class="metrics" id="{escape(table_id)}"><thead><tr>'
            f"<th>metric</th><th>unit</th>{head}</tr></thead><tbody>{''.join(rows)}</tbody>"
            f"</table></div>")


_RECORD_KEYS = (("method", ""), ("n_axes", "count"), ("n_samples", "count"), ("duration_s", "s"),
                ("fs_hz", "Hz"), ("pulse_arcsec", "arcsec per pulse"),
                ("fir_delay_samples", "samples"), ("fir_delay_ms", "ms"),
                ("settle_samples", "samples"), ("settle_s", "s"))


def record_table(columns: list[tuple[str, dict]]) -> str:
    head = "".join(f"<th>{escape(label)}</th>" for label, _ in columns)
    rows = []
    for key, unit in _RECORD_KEYS:
        cells = "".join(f'<td class="num" data-key="{escape(key)}" data-value="'
                        f'{escape(data_value(m.get(key)))}">{escape(cell_text(m.get(key)))}</td>'
                        for _, m in columns)
        rows.append(f'<tr><td>{escape(key)}</td><td class="unit">{escape(unit)}</td>{cells}</tr>')
    return (f'<table class="record"><thead><tr><th>record</th><th>unit</th>{head}</tr></thead>'
            f"<tbody>{''.join(rows)}</tbody></table>")


def flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def settings_table(columns: list[tuple[str, dict]]) -> str:
    flat = [(label, flatten(s)) for label, s in columns]
    keys: list[str] = []
    for _, s in flat:
        keys += [k for k in s if k not in keys]
    head = "".join(f"<th>{escape(label)}</th>" for label, _ in flat)
    rows = []
    for key in keys:
        cells = "".join(f'<td class="num">{escape(setting_text(s.get(key, "-")))}</td>'
                        for _, s in flat)
        rows.append(f"<tr><td>{escape(key)}</td>{cells}</tr>")
    return (f'<div class="wide"><table class="settings"><thead><tr><th>setting (unit in the '
            f"name)</th>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table></div>")


def setting_text(v: Any) -> str:
    if v is None:
        return "none"
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.6g}"
    if isinstance(v, (list, tuple)):
        return ", ".join(setting_text(x) for x in v)
    return str(v)


def kv_table(d: dict, klass: str = "settings") -> str:
    rows = "".join(f"<tr><td>{escape(k)}</td><td>{escape(setting_text(v))}</td></tr>"
                   for k, v in flatten(d).items())
    return f'<table class="{klass}"><tbody>{rows}</tbody></table>'


def html_page(title: str, subtitle: str, nav: list[tuple[str, str]], body: list[str]) -> str:
    now = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    links = "".join(f'<a href="#{escape(a)}">{escape(t)}</a>' for a, t in nav)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{escape(title)}</title><style>{CSS}</style></head>\n<body>\n"
            f"<header><h1>{escape(title)}</h1><p class=\"sub\">{subtitle}</p></header>\n"
            f"<nav>{links}</nav>\n" + "\n".join(body) +
            f"\n<footer>Written by rlgdemod {escape(__version__)} on {escape(now)}. Angles in pulses "
            f"(arcsec on the right-hand axes); figures drawn from every sample, long series "
            f"through a min/max envelope per pixel column; every number computed from every "
            f"sample. "
            f"The metrics are also in {METRICS_NAME} beside this file.</footer>\n"
            f"</body></html>\n")


def summary_html(summary: list[tuple[str, list[tuple[str, str]]]], head: str = "") -> str:
    labels = [label for label, _ in summary]
    names = [name for name, _ in summary[0][1]] if summary else []
    rows = []
    for i, name in enumerate(names):
        cells = "".join(f"<td class=\"num\">{escape(rows_[i][1]) if i < len(rows_) else ''}</td>"
                        for _, rows_ in summary)
        rows.append(f"<tr><td>{escape(name)}</td>{cells}</tr>")
    hcells = "".join(f"<th>{escape(lbl)}</th>" for lbl in labels)
    return (f'<section id="summary"><h2>Summary</h2>{head}<div class="wide"><table class="summary">'
            f"<thead><tr><th>figure of merit</th>{hcells}</tr></thead><tbody>{''.join(rows)}"
            f"</tbody></table></div></section>")


def metrics_section(records: list[tuple[str, dict]],
                     tables: list[tuple[str, list[tuple[str, dict]]]], gyro_labels=None) -> str:
    parts = ['<section id="metrics"><h2>Metrics</h2>',
             "<p>From <code>rlgdemod.metrics.evaluation.evaluate</code>; the key names carry their units. "
             "“Aligned FIR” is fir[k + delay], the FIR's exact low-passed angle of sample "
             "k.</p>"]
    parts.append(record_table([(label or "value", m) for label, m in records]))
    for i, (label, cols) in enumerate(tables):
        if label:
            parts.append(f"<h3>{escape(label)}</h3>")
        parts.append(metrics_table(cols, "metrics-table" if i == 0 else f"metrics-table-{i}"))
    notes = []
    for label, m in records:
        for j, ax in enumerate(m.get("axes", [])):
            for note in ax.get("notes", []):
                who = (gyro_labels[j] if gyro_labels and j < len(gyro_labels)
                       else f"gyro {ax.get('axis', j)}")
                notes.append(f"<li>{escape((label + ', ') if label else '')}{escape(who)}: "
                             f"{escape(note)}</li>")
    if notes:
        parts.append(f'<h3>Notes</h3><ul class="notes">{"".join(notes)}</ul>')
    parts.append("</section>")
    return "\n".join(parts)
