"""The checks every reader here makes, with messages that name the file: it exists and is a
file, an array is finite numbers, a counter width is whole and from 2 to 64.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["check_file", "finite_float_array", "check_counter_bits"]


def check_counter_bits(bits, path) -> None:
    if isinstance(bits, bool) or not isinstance(bits, (int, np.integer)) or not 2 <= bits <= 64:
        raise InputError(f"{path}: counter_bits must be a whole number from 2 to 64, got {bits!r}")


def check_file(path: Path) -> None:
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, expected a file")


def finite_float_array(path: Path, what: str, arr: np.ndarray) -> np.ndarray:
    if arr.dtype.kind not in "biuf":
        raise InputError(f"{path}: {what} is not numeric (dtype {arr.dtype})")
    arr = arr.astype(np.float64)
    bad = ~np.isfinite(arr)
    if bad.any():
        flat = bad.reshape(arr.shape[0], -1) if arr.ndim else bad.reshape(1, 1)
        i = int(np.flatnonzero(flat.any(axis=1))[0])
        where = f"sample {i}"
        if arr.ndim == 2:
            where += f", axis {int(np.flatnonzero(flat[i])[0])}"
        raise InputError(f"{path}: {what} has a non-finite value at {where}")
    return arr
