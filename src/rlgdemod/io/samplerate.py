"""The sample rate of a recording, by one rule for every command (demod, batch, report, compare,
export-c): :func:`resolve_sample_rate` weighs ``--fs``, the file's own ``fs`` (an ``.npz``'s or
``.mat``'s ``fs``, a CSV's ``# fs=`` comment, an HDF5 attribute) and the rate its time column
shows (:func:`read_timebase`).

* ``--fs`` given: it is used; a file's ``fs`` or time column that disagrees (by more than
  :data:`FS_TOLERANCE`) is a warning naming both.
* No ``--fs``: the file's ``fs`` and its time column must agree (an error naming both if not);
  either alone gives the rate; neither is an error that asks for ``--fs``.

A time column is one named for it (:func:`time_column_kind`: ``t``, ``time``, ``time_s``,
``timestamp``, ``time_ms``, ``time [us]``..., in seconds unless its name gives the unit) or a
sample-number column (``sample``, ``sample_number``, ``index``, the unnamed index column of
pandas' ``to_csv``...), which gives no rate but shows
missing samples; so does a time column's step that is longer than the rest (a warning that
``--time-column NAME`` bridges them).

Examples
--------
>>> import numpy as np
>>> tb = timebase_from_values(np.arange(1000) / 8000.0, "time_s", "s")
>>> tb.fs, tb.gaps
(8000.0, 0)
>>> resolve_sample_rate("rec.csv", None, None, tb)[0]
8000.0
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["TimeBase", "time_column_kind", "find_time_name", "timebase_from_values",
           "resolve_sample_rate", "gap_warning", "FS_TOLERANCE", "TIME_ROWS"]

#: Relative difference at which two sample rates disagree.
FS_TOLERANCE = 1e-3
#: Samples of a time column read to find the rate (its first; 1 M at most).
TIME_ROWS = 1 << 20

# "": the unnamed first column pandas' to_csv writes its index into (re-read: "Unnamed: 0")
_SAMPLE_NAMES = {"sample", "samples", "sample_number", "sample_numbers", "sample_no", "sample_nr",
                 "sample_index", "sample_idx", "samplenumber", "index", "idx", "n", "k", "",
                 "unnamed: 0"}
_TIME_STEMS = ("t", "time", "times", "timestamp", "time_stamp", "elapsed", "elapsed_time", "zeit",
               "seconds", "secs", "sec")
_UNITS = {"s": 1.0, "sec": 1.0, "secs": 1.0, "seconds": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6,
          "ns": 1e-9}
_TIME_NAME = re.compile(r"(?P<stem>[a-zäöü_]+?)"
                        r"(?:[\s_\-]*[\[\(]?(?P<unit>s|sec|secs|seconds|ms|us|µs|ns)[\]\)]?)?")


def time_column_kind(name: str) -> tuple[str, float] | None:
    """``("s", seconds per unit)`` for a column named as a time, ``("samples", 1.0)`` for a
    sample number, None for anything else.

    >>> time_column_kind("time_s"), time_column_kind("Time [ms]"), time_column_kind("sample")
    (('s', 1.0), ('s', 0.001), ('samples', 1.0))
    >>> time_column_kind("counts") is None
    True
    """
    n = str(name).strip().lower()
    if n in _SAMPLE_NAMES:
        return "samples", 1.0
    if n in _TIME_STEMS:
        return "s", 1.0
    if n in _UNITS:  # a column named "s" or "ms"
        return "s", _UNITS[n]
    m = _TIME_NAME.fullmatch(n)
    if m is None or m.group("unit") is None:
        return None
    stem = m.group("stem").rstrip("_")
    if stem in _TIME_STEMS and stem not in ("seconds", "secs", "sec"):
        return "s", _UNITS[m.group("unit")]
    return None


def find_time_name(names) -> str | None:
    """The first of ``names`` (a header, a file's arrays) that is a time or sample-number column."""
    for name in names:
        if time_column_kind(name) is not None:
            return name
    return None


@dataclass(frozen=True)
class TimeBase:
    """What a time or sample-number column says about the sampling.

    Attributes
    ----------
    name : str
        The column (or array).
    unit : str
        ``"s"`` (times) or ``"samples"`` (sample numbers).
    fs : float or None
        The rate its steps show, Hz (None for sample numbers, or times that do not increase).
    step_s : float or None
        Its typical step (the median), seconds.
    gaps : int
        Steps longer than 1.5 typical ones among the samples read: missing samples.
    first_gap : int or None
        The sample after the first such step.
    problem : str or None
        Why it gives no rate (it does not increase), or None.
    """

    name: str
    unit: str
    fs: float | None
    step_s: float | None = None
    gaps: int = 0
    first_gap: int | None = None
    problem: str | None = None

    @property
    def label(self) -> str:
        return f"time column {self.name!r}" if self.unit == "s" else \
            f"sample-number column {self.name!r}"


def _round_rate(fs: float) -> float:
    """A rate within 1 ppm of a whole number of Hz is that number (times printed with few digits
    do not make 8000 Hz read 7999.99999)."""
    whole = round(fs)
    return float(whole) if whole and abs(fs - whole) <= 1e-6 * fs else float(fs)


def timebase_from_values(values, name: str, unit: str | None = None) -> TimeBase:
    """The :class:`TimeBase` of a time column's first values (``unit``: ``"s"``, ``"samples"``, a
    number of seconds per unit, or None for what the name says)."""
    kind = time_column_kind(name)
    if unit is None or unit == "auto":
        unit, scale = kind if kind is not None else ("s", 1.0)
    elif unit == "samples":
        scale = 1.0
    else:
        scale = _UNITS.get(unit, 1.0) if isinstance(unit, str) else float(unit)
        unit = "s"
    t = np.asarray(values, dtype=np.float64).reshape(-1)
    if t.size < 2 or not np.isfinite(t).all():
        return TimeBase(name, unit, None, problem="it has fewer than two finite values"
                        if t.size < 2 else "it holds values that are not finite")
    steps = np.diff(t)
    if not (steps > 0).all():
        i = int(np.argmax(~(steps > 0)))
        return TimeBase(name, unit, None, problem=f"it does not increase at sample {i + 1}")
    typical = float(np.median(steps))
    long = steps > 1.5 * typical
    gaps = int(long.sum())
    first = int(np.argmax(long)) + 1 if gaps else None
    if unit == "samples":
        return TimeBase(name, unit, None, None, gaps, first)
    step_s = typical * scale
    regular = np.abs(steps - typical) <= 0.01 * typical
    # the mean of the regular steps (all of them: the span over their number): less sensitive to
    # the rounding of printed times than any one step
    span = float(np.mean(steps[regular])) * scale
    return TimeBase(name, unit, _round_rate(1.0 / span), step_s, gaps, first)


def _differ(a: float, b: float) -> bool:
    return abs(a - b) > FS_TOLERANCE * max(abs(a), abs(b))


def resolve_sample_rate(path, given: float | None, stored: float | None,
                        timebase: TimeBase | None) -> tuple[float, list[str], str]:
    """The sample rate, the warnings it comes with and where it comes from (``"--fs"``,
    ``"the file's fs"`` or the time column), by the rule of the module docstring.

    Raises
    ------
    InputError
        No ``--fs`` and the file's ``fs`` and time column disagree, or the file says nothing of
        its rate.
    """
    timed = timebase.fs if timebase is not None else None
    warnings: list[str] = []
    if timebase is not None and timebase.unit == "s" and timebase.problem:
        warnings.append(f"{path}: {timebase.label} gives no sample rate: {timebase.problem}")
    if given is not None:
        if stored is not None and _differ(given, stored):
            warnings.append(f"{path}: --fs {given:g} Hz differs from the file's fs {stored:g} "
                            f"Hz; using --fs")
        if timed is not None and _differ(given, timed):
            warnings.append(f"{path}: --fs {given:g} Hz differs from the {timebase.label}, whose "
                            f"step of {timebase.step_s:.6g} s is {timed:g} Hz; using --fs")
        return float(given), warnings, "--fs"
    if stored is not None and timed is not None and _differ(stored, timed):
        raise InputError(f"{path}: the file's fs {stored:g} Hz and its {timebase.label} (a step of "
                         f"{timebase.step_s:.6g} s: {timed:g} Hz) disagree; give the right rate "
                         f"with --fs HZ, or the column's unit with --time-unit")
    if stored is not None:
        return float(stored), warnings, "the file's fs"
    if timed is not None:
        return float(timed), warnings, f"the {timebase.label}"
    raise InputError(f"{path}: the file does not say its sample rate (an .npz's or .mat's fs, a "
                     f"CSV's '# fs=' comment or time column, an HDF5 'fs' attribute): give it "
                     f"with --fs HZ")


def gap_warning(path, timebase: TimeBase | None, fs: float) -> str | None:
    """A warning when the time or sample-number column shows missing samples that nothing
    bridges (``--time-column`` was not given), else None."""
    if timebase is None or not timebase.gaps:
        return None
    return (f"{path}: the {timebase.label} skips samples {timebase.gaps} time(s) (first before "
            f"sample {timebase.first_gap}); the record is demodulated as if evenly sampled at "
            f"{fs:g} Hz: give --time-column {timebase.name} to bridge the gaps")

