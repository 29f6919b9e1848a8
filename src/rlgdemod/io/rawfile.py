"""Raw binary counter dumps: words of one integer type, little- or big-endian, one axis or
several interleaved (``axes``: sample 0 of axis 0, 1, 2, then sample 1 of each...), memory-mapped.

Formats: ``int8`` ... ``int64`` and ``uint8`` ... ``uint64`` (extensions ``.i8 .i16 .i32 .i64
.u8 .u16 .u32 .u64``); the byte order ``little`` (the default: x86, ARM) or ``big``. The words
are a wrapping counter's readings, unwrapped modulo their width (unsigned words the same way:
the difference of two readings modulo 2^bits is the step either way).

Examples
--------
>>> import numpy as np, tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "rec.u16")
>>> np.array([[65534, 7], [65535, 8], [0, 9]], dtype=">u2").tofile(path)
>>> arr = open_raw(path, "uint16", byte_order="big", axes=2)
>>> arr.shape, arr[2].tolist()
((3, 2), [0, 9])
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["RAW_FORMATS", "RAW_EXTENSIONS", "BYTE_ORDERS", "raw_dtype", "open_raw"]

#: Raw word formats and their little-endian NumPy types.
RAW_FORMATS = {"int8": "<i1", "int16": "<i2", "int32": "<i4", "int64": "<i8",
               "uint8": "<u1", "uint16": "<u2", "uint32": "<u4", "uint64": "<u8"}
#: The extensions that name a raw format.
RAW_EXTENSIONS = {".i8": "int8", ".i16": "int16", ".i32": "int32", ".i64": "int64",
                  ".u8": "uint8", ".u16": "uint16", ".u32": "uint32", ".u64": "uint64"}
BYTE_ORDERS = ("little", "big")


def raw_dtype(fmt: str, byte_order: str | None = None) -> np.dtype:
    """The NumPy type of a raw format in a byte order (None: little-endian)."""
    if fmt not in RAW_FORMATS:
        raise InputError(f"unknown raw format {fmt!r}; valid: {', '.join(RAW_FORMATS)}")
    order = byte_order or "little"
    if order not in BYTE_ORDERS:
        raise InputError(f"byte order must be 'little' or 'big', got {order!r}")
    return np.dtype(RAW_FORMATS[fmt]).newbyteorder("<" if order == "little" else ">")


def open_raw(path, fmt: str, byte_order: str | None = None, axes: int | None = None) -> np.memmap:
    """The dump memory-mapped as (samples,) or, for ``axes`` > 1, (samples, axes).

    Raises
    ------
    InputError
        A size that is not whole frames of ``axes`` words (the last sample cut short), an empty
        file, a bad ``axes``.
    """
    path = Path(path)
    dtype = raw_dtype(fmt, byte_order)
    n_axes = 1 if axes is None else axes
    if isinstance(n_axes, bool) or not isinstance(n_axes, (int, np.integer)) or n_axes < 1:
        raise InputError(f"--axes must be a whole number of at least 1, got {axes!r}")
    size = path.stat().st_size
    frame = dtype.itemsize * int(n_axes)
    if size % frame:
        what = (f"{n_axes} interleaved axes of {dtype.itemsize}-byte words"
                if n_axes > 1 else f"{dtype.itemsize}-byte samples")
        raise InputError(f"{path}: truncated {fmt} file: {size} bytes is not a whole number of "
                         f"{what} (last sample cut short)")
    n = size // frame
    if n == 0:
        raise InputError(f"{path}: the record is empty")
    shape = (n,) if n_axes == 1 else (n, int(n_axes))
    return np.memmap(path, dtype=dtype, mode="r", shape=shape)
