"""The checks every reader here makes, with messages that name the file: it exists and is a
file, an array is finite numbers, a counter width is whole and from 2 to 64.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["check_file", "float_array", "check_counter_bits"]


def counter_bits_value(value, where: str) -> int:
    """A stored counter width (an .npz's ``counter_bits``, a CSV's ``# counter_bits=`` comment) as
    an int, by the one rule of every reader: a whole number from 2 to 64 (``16``, ``16.0``, an
    integer array of one element); anything else, ``3.5``, ``inf``, ``99``, text, an InputError
    starting with ``where``.

    >>> counter_bits_value("16.0", "rec.csv")
    16
    >>> counter_bits_value(3.5, "rec.npz")
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: rec.npz: counter_bits must be a whole number from 2 to 64, got 3.5
    """
    v = value
    if isinstance(v, (str, bytes)):
        text = v.decode() if isinstance(v, bytes) else v
        try:
            v = int(text)
        except ValueError:
            try:
                v = float(text)
            except ValueError:
                v = text
    if isinstance(v, (float, np.floating)) and math.isfinite(v) and float(v).is_integer():
        v = int(v)
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or not 2 <= v <= 64:
        shown = _number_text(value)
        raise InputError(f"{where}: counter_bits must be a whole number from 2 to 64, got {shown}")
    return int(v)


def _number_text(value) -> str:
    if isinstance(value, (float, np.floating)):
        return repr(float(value)) if math.isfinite(value) else str(float(value))
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value) if isinstance(value, str) else repr(value)


def check_counter_bits(bits, path) -> None:
    if isinstance(bits, bool) or not isinstance(bits, (int, np.integer)) or not 2 <= bits <= 64:
        raise InputError(f"{path}: counter_bits must be a whole number from 2 to 64, got {bits!r}")


def check_file(path: Path) -> None:
    """InputError unless ``path`` is an existing file (not a folder)."""
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, expected a file")


def float_array(path: Path, what: str, arr: np.ndarray, *, finite: bool = True) -> np.ndarray:
    """``arr`` as float64; InputError naming ``path`` and ``what`` (and with ``finite``, the first
    non-finite sample and axis) if it is not numbers."""
    if arr.dtype.kind not in "biuf":
        raise InputError(f"{path}: {what} is not numeric (dtype {arr.dtype})")
    arr = arr.astype(np.float64)
    if not finite:
        return arr
    bad = ~np.isfinite(arr)
    if bad.any():
        flat = bad.reshape(arr.shape[0], -1) if arr.ndim else bad.reshape(1, 1)
        i = int(np.flatnonzero(flat.any(axis=1))[0])
        where = f"sample {i}"
        if arr.ndim == 2:
            where += f", axis {int(np.flatnonzero(flat[i])[0])}"
        raise InputError(f"{path}: {what} has a non-finite value at {where}")
    return arr
