"""What a demodulated output's columns and arrays are called, in which unit, and with how many
digits: the names the CSV header, the JSON sidecar, the ``.npz`` and the ``.mat`` share.

A gyro is named as the input names it: the CSV column ``counts_x`` is gyro ``x`` (its outputs
``zero_lag_x_pulses``, ``fir_x_pulses``...), a lone ``counts`` column is the one unnamed gyro
(``zero_lag_pulses``), another column name is the gyro's name as it is (``gyro_a`` gives
``zero_lag_gyro_a_pulses``); an array's columns, which have no names, are gyros ``0``, ``1``...

Examples
--------
>>> gyro_names(["counts_x", "counts_y"], 2)
['x', 'y']
>>> gyro_names(["counts"], 3)
['0', '1', '2']
>>> [c.name for c in csv_columns(["x", "y"], ("time", "zero_lag"), "kalman-iq")]
['time_s', 'zero_lag_x_pulses', 'zero_lag_y_pulses']
>>> [c.name for c in csv_columns([""], ("gains",), "kalman-iq")]
['phasor_i_pulses', 'phasor_q_pulses']
>>> time_decimals(4000.0), time_decimals(8000.0), time_decimals(3000.0)
(5, 6, 7)
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from rlgdemod.errors import InputError
from rlgdemod.methods import registry as _methods
from rlgdemod.result import gain_names as method_gain_names

__all__ = ["OutputColumn", "QUANTITIES", "DEFAULT_CSV_QUANTITIES", "PULSE_DECIMALS", "gyro_names",
           "gyro_label", "csv_columns", "parse_csv_quantities", "time_decimals", "UNITS",
           "DESCRIPTIONS", "sidecar_path"]

#: What an output holds, in the order of a CSV's columns: each sample's time, and per gyro the
#: zero-lag angle, the FIR (the angle ``delay`` samples late), the stripped angle, the method's two
#: gains, the counts read (unwrapped) and the read-error guard's rejections.
QUANTITIES = ("time", "zero_lag", "fir", "stripped", "gains", "counts", "rejected")

#: The CSV's columns unless ``--csv-columns`` says otherwise: the time and the zero-lag angle, the
#: output itself (every quantity is in the ``.npz`` and the ``.mat``). All of them at 0.001 pulse
#: make a CSV five times its input's size.
DEFAULT_CSV_QUANTITIES = ("time", "zero_lag")

#: Decimals of an angle in pulses: 0.001 pulse, a hundredth of the best zero-lag error (0.1 pulse
#: RMS) and a thousandth of the counter's quantum.
PULSE_DECIMALS = 3

#: Each quantity's unit (the gains' is the method's: ``gain_unit``).
UNITS = {"time": "s", "zero_lag": "pulses", "fir": "pulses", "stripped": "pulses",
         "counts": "pulses", "rejected": ""}

#: One line on each quantity, for the sidecar.
DESCRIPTIONS = {
    "time": "the sample's time since the record's first sample (sample number / fs)",
    "zero_lag": "the demodulated angle at this sample, zero latency",
    "fir": "the linear-phase FIR low-pass of the counts: the angle delay_samples earlier",
    "stripped": "the counts minus the method's dither estimate",
    "counts": "the counter as read, unwrapped",
    "rejected": "1 where the read-error guard held this sample's count (the output is predicted)",
}


@dataclass(frozen=True)
class OutputColumn:
    """One column of a CSV output: its ``name``, what it holds (``quantity``; for a gain, which
    one: ``gain``), whose (``gyro``: its index and ``gyro_name``), its ``unit`` and the ``printf``
    format it is written with."""

    name: str
    quantity: str
    gyro: int | None
    gyro_name: str | None
    unit: str
    fmt: str
    gain: str | None = None

    def sidecar(self) -> dict:
        """The column as the JSON sidecar describes it."""
        out = {"name": self.name, "quantity": self.quantity, "unit": self.unit}
        if self.gyro is not None:
            out.update(gyro=self.gyro, gyro_name=self.gyro_name)
        if self.gain is not None:
            out["gain"] = self.gain
        out["description"] = DESCRIPTIONS.get(self.quantity, "the method's gain " + str(self.gain))
        return out


def _clean(name: str) -> str:
    """A name usable in a CSV header, a MATLAB field and a Python identifier: letters, digits, _."""
    return re.sub(r"[^0-9A-Za-z_]+", "_", name.strip()).strip("_")


def gyro_names(columns, n_gyros: int) -> list[str]:
    """The gyros' names from the input's column names (``columns``, one per gyro read; anything
    else, e.g. an array's name, is not one per gyro): ``counts_x`` -> ``x``, ``counts`` alone ->
    ``""`` (the one unnamed gyro), another name as it is; ``0``, ``1``... when the columns do not
    name each gyro distinctly."""
    columns = [str(c) for c in (columns or [])]
    indices = [str(i) for i in range(n_gyros)]
    if len(columns) != n_gyros:
        return [""] if n_gyros == 1 else indices
    names = []
    for c in columns:
        low = c.strip()
        if low.lower() == "counts":
            names.append("")
        elif low.lower().startswith("counts_"):
            names.append(_clean(low[len("counts_"):]))
        else:
            names.append(_clean(low))
    if n_gyros == 1:
        return names
    if "" in names or len(set(names)) != n_gyros:
        return indices
    return names


def gyro_label(name: str | None, index: int, n_gyros: int) -> str:
    """How a report or a message names a gyro: ``gyro x``, ``gyro 0``, or ``gyro`` alone.

    >>> gyro_label("x", 0, 3), gyro_label("", 0, 1), gyro_label(None, 2, 3)
    ('gyro x', 'gyro', 'gyro 2')
    """
    if name is None:
        name = "" if n_gyros == 1 else str(index)
    return f"gyro {name}" if name else "gyro"


def _join(*parts: str) -> str:
    return "_".join(p for p in parts if p)


def time_decimals(fs: float, offset_s: float = 0.0) -> int:
    """Decimals of a time in seconds that give each sample's time ``k / fs`` exactly when the
    sampling period is a short decimal (4 kHz: 5, 0.00025 s), else (or on a grid offset from
    ``k / fs`` by ``offset_s``: a clock that started between samples) to 1/1000 of a sample."""
    for d in range(10 if offset_s == 0 else 0):
        x = 10.0 ** d / fs
        if abs(x - round(x)) < 1e-6:
            return d
    return min(12, math.ceil(math.log10(fs)) + 3)


def _gain_fmt(unit: str) -> str:
    # a gain in pulses (kalman-iq's phasor) at the angles' resolution; a coefficient (w1, c, rho)
    # to 7 significant digits: times a dither of ~1000 pulses, ~1e-4 pulse
    return f"%.{PULSE_DECIMALS}f" if unit == "pulses" else "%.7g"


def csv_columns(names: list[str], quantities, method: str, fs: float = 4000.0,
                gain_names=None) -> list[OutputColumn]:
    """The columns of a CSV output of the gyros ``names`` holding ``quantities`` (of
    :data:`QUANTITIES`, in that order) of ``method`` (its gains: ``gain_names``, by default the
    method's, and their unit); ``fs`` sets the time's decimals."""
    spec = _methods.REGISTRY.get(method)
    gunit = spec.gain_unit if spec is not None else ""
    gains = tuple(method_gain_names(method) if gain_names is None else gain_names)
    cols = []
    for q in QUANTITIES:
        if q not in quantities:
            continue
        if q == "time":
            cols.append(OutputColumn("time_s", "time", None, None, "s",
                                     f"%.{time_decimals(fs)}f"))
            continue
        for g, gname in enumerate(names):
            if q == "gains":
                cols.extend(OutputColumn(_join(w, gname, gunit), "gains", g, gname, gunit,
                                         _gain_fmt(gunit), gain=w) for w in gains)
            else:
                fmt = f"%.{PULSE_DECIMALS}f" if UNITS[q] == "pulses" and q != "counts" else "%d"
                cols.append(OutputColumn(_join(q, gname, UNITS[q]), q, g, gname, UNITS[q], fmt))
    # the gains' loop above runs per gyro: group every column by quantity, then gyro
    order = {q: i for i, q in enumerate(QUANTITIES)}
    return sorted(cols, key=lambda c: (order[c.quantity], gains.index(c.gain) if c.gain else 0,
                                       c.gyro or 0))


def parse_csv_quantities(text: str | None) -> tuple:
    """``--csv-columns``: a comma list of :data:`QUANTITIES`, or ``all``; None: the default.

    >>> parse_csv_quantities("zero_lag,fir"), parse_csv_quantities(None)
    (('zero_lag', 'fir'), ('time', 'zero_lag'))
    """
    if text is None:
        return DEFAULT_CSV_QUANTITIES
    parts = [p.strip() for p in str(text).split(",") if p.strip()]
    if parts == ["all"]:
        return QUANTITIES
    bad = [p for p in parts if p not in QUANTITIES]
    if bad or not parts:
        raise InputError(f"--csv-columns {text!r}: choose from {', '.join(QUANTITIES)} (a comma "
                         f"list), or all")
    return tuple(q for q in QUANTITIES if q in parts)


def sidecar_path(path) -> str:
    """Where a CSV output's metadata goes: ``out.csv`` -> ``out.csv.json``."""
    return f"{path}.json"
