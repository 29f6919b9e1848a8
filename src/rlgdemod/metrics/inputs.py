"""The checks of :func:`rlgdemod.metrics.evaluation.evaluate`'s inputs: arrays of angles (or records
read a block at a time) of the right shape and finite, one value per axis.

Examples
--------
>>> import numpy as np
>>> as_angles("truth", [0.0, 1.0, float("nan")])
Traceback (most recent call last):
...
rlgdemod.errors.InputError: truth has a non-finite value (nan) at sample 2
>>> per_axis(2.0, 3, "dither_hz")
[2.0, 2.0, 2.0]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.metrics.kernels import Table, every, is_blocks

__all__ = ["as_angles", "check_finite", "check_finite_blocks", "per_axis", "settings_dither_hz"]


def check_finite(name: str, a: np.ndarray) -> None:
    """Raise InputError naming the first non-finite sample (and axis) of ``a``."""
    bad = ~np.isfinite(a)
    if not bad.any():
        return
    if a.ndim == 1:
        i = int(np.flatnonzero(bad)[0])
        raise InputError(f"{name} has a non-finite value ({a[i]}) at sample {i}")
    rows = bad.reshape(a.shape[0], -1).any(axis=1)
    i = int(np.flatnonzero(rows)[0])
    j = int(np.flatnonzero(bad.reshape(a.shape[0], -1)[i])[0])
    raise InputError(f"{name} has a non-finite value ({a.reshape(a.shape[0], -1)[i, j]}) "
                     f"at sample {i}, axis {j}")


def check_finite_blocks(name: str, a) -> None:
    """:func:`_check_finite` of a record read a block at a time (a column, or each column)."""
    cols = a.columns if isinstance(a, Table) else [a]
    for j, col in enumerate(cols):
        for start, block in every(col):
            bad = ~np.isfinite(block)
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                where = f", axis {j}" if isinstance(a, Table) else ""
                raise InputError(f"{name} has a non-finite value ({block[i]}) at sample "
                                 f"{start + i}{where}")


def as_angles(name: str, a: Any, shape: tuple | None = None) -> np.ndarray:
    if is_blocks(a):  # a record on disk: checked a block at a time, read by the kernels
        if shape is not None and a.shape != shape:
            raise InputError(f"{name} has shape {a.shape}, the output has shape {shape}")
        check_finite_blocks(name, a)
        return a
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} is not numeric: {exc}") from None
    if arr.ndim not in (1, 2):
        raise InputError(f"{name} must be 1-D (samples,) or 2-D (samples, axes), "
                         f"got shape {arr.shape}")
    if shape is not None and arr.shape != shape:
        if arr.shape[0] != shape[0]:
            raise InputError(f"{name} has {arr.shape[0]} samples, the output has {shape[0]}")
        raise InputError(f"{name} has shape {arr.shape}, the output has shape {shape}")
    check_finite(name, arr)
    return arr


def per_axis(value: Any, n_axes: int, name: str) -> list:
    """Broadcast a scalar or a per-axis sequence to a list of ``n_axes`` values."""
    if value is None or np.ndim(value) == 0:
        return [value] * n_axes
    values = list(value)
    if len(values) != n_axes:
        raise InputError(f"{name} has {len(values)} values for {n_axes} axes")
    return values


def settings_dither_hz(settings: Any, axis: int) -> float | None:
    if isinstance(settings, dict):
        entry = settings
    elif (isinstance(settings, (list, tuple)) and axis < len(settings)
          and isinstance(settings[axis], dict)):
        entry = settings[axis]
    else:
        return None
    value = entry.get("dither_hz")
    if value is None:
        return None
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) and value > 0 else None
