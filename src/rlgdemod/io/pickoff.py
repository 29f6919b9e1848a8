"""Reading an external dither pickoff in step with the counts' chunks, in bounded memory.

``rlgdemod demod --pickoff FILE`` (:func:`open_pickoff_file`): a ``.npy`` (memory-mapped), an
``.npz`` with array ``pickoff`` (streamed out of the archive) or a ``.csv`` (column ``pickoff``, or
``pickoff_0``, ``pickoff_1``... for several axes, else the first columns). ``--pickoff-column NAME``
(:func:`open_pickoff_column`): a column of the CSV the counts come from, read alongside them.

A :class:`PickoffSource` hands out the next ``n`` samples as float64 (pulses of dither angle) with
:meth:`~PickoffSource.read`, so that the caller takes exactly as many as each counts chunk holds.
Every problem is an :class:`~rlgdemod.errors.InputError` naming the file, the column or the sample.

Examples
--------
>>> import numpy as np, tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "pk.npz")
>>> np.savez(path, pickoff=np.array([0.5, -1.25, 2.0]))
>>> with open_pickoff_file(path, n_axes=1) as pk:
...     pk.n_samples, pk.read(2).tolist(), pk.read(1).tolist()
(3, [0.5, -1.25], [2.0])
"""

from __future__ import annotations

import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.csvfile import csv_block, csv_columns, csv_data_rows, signal_columns
from rlgdemod.io.matfile import open_named_arrays
from rlgdemod.io.npz import npy_header

__all__ = ["PickoffSource", "open_pickoff_file", "open_pickoff_column", "open_time_column"]

#: The array an .npz pickoff file must hold.
NPZ_ARRAY = "pickoff"


class PickoffSource:
    """A pickoff opened for reading in order, ``n`` samples at a time.

    Attributes
    ----------
    path : Path
    n_samples : int
    n_axes : int
    columns : list of str or None
        The CSV columns read (one per axis), None for an array.
    """

    def __init__(self, path: Path, n_samples: int, n_axes: int,
                 next_block: Callable[[int], np.ndarray], columns: list | None = None,
                 close: Callable[[], None] | None = None):
        self.path, self.n_samples, self.n_axes, self.columns = path, n_samples, n_axes, columns
        self._next_block, self._close = next_block, close
        self._pos = 0

    @property
    def description(self) -> str:
        """What it is, for messages and the summary: the file, and its column(s) if a CSV."""
        if not self.columns:
            return str(self.path)
        return f"{self.path} column{'s' if len(self.columns) > 1 else ''} " + \
            ", ".join(repr(c) for c in self.columns)

    def read(self, n: int) -> np.ndarray:
        """The next ``n`` samples, float64, shape (n,) for one axis or (n, axes); all finite."""
        block = np.asarray(self._next_block(n), dtype=np.float64)
        if block.shape[0] != n:  # the caller checked n_samples: the file changed under us
            raise InputError(f"{self.path}: the pickoff ended at sample "
                             f"{self._pos + block.shape[0]}, expected {self.n_samples} samples")
        bad = ~np.isfinite(block)
        if bad.any():
            row = int(np.argmax(bad.reshape(n, -1).any(axis=1)))
            axis = int(np.argmax(bad.reshape(n, -1)[row]))
            value = block.reshape(n, -1)[row, axis]
            if self.columns:
                where = f"column {self.columns[axis]!r}, sample"
            else:
                where = "pickoff sample" if self.n_axes == 1 else f"axis {axis}, pickoff sample"
            raise InputError(f"{self.path}: {where} {self._pos + row} is {value} (the pickoff must "
                             f"be finite)")
        self._pos += n
        return block

    def close(self) -> None:
        if self._close is not None:
            self._close()
            self._close = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def open_pickoff_file(path, n_axes: int) -> PickoffSource:
    """Open a separate pickoff file: ``.npy``, ``.npz`` (array ``pickoff``) or ``.csv``.

    ``n_axes``: the counts' axes, which a CSV without ``pickoff`` columns gives as its first
    columns. The caller compares :attr:`~PickoffSource.n_samples` and ``n_axes`` with the counts.
    """
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in (".npy", ".npz", ".csv"):
        raise InputError(f"{path}: a pickoff must be .npy, .npz (array {NPZ_ARRAY!r}) or .csv, not "
                         f"{ext or 'no extension'!r}")
    if not path.exists():
        raise InputError(f"{path}: no such file (the pickoff)")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, not a pickoff recording")
    try:
        if ext == ".npy":
            try:
                arr = np.load(path, mmap_mode="r", allow_pickle=False)
            except ValueError as e:
                raise InputError(f"{path}: not a readable .npy array ({e})") from None
            return _array_source(path, arr)
        if ext == ".npz":
            return _npz_source(path)
        return _csv_source(path, _default_csv_columns(path, n_axes))
    except PermissionError:
        raise InputError(f"{path}: permission denied") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file") from None


def open_pickoff_column(path, column) -> PickoffSource:
    """Open column(s) ``column`` (name or 0-based index, a comma list for several axes) of the
    CSV recording ``path`` as its pickoff."""
    return _csv_source(Path(path), column)


def open_time_column(path, column, fmt: str | None = None) -> PickoffSource:
    """Open the samples' times of a recording, read in step with its counts like a pickoff: column
    ``column`` of a CSV (a text table: ``fmt`` ``"csv"``, or a ``.csv``, ``.tsv`` or ``.txt``),
    array ``column`` of an ``.npz``, or variable (dataset) ``column`` of a ``.mat`` or HDF5 file,
    an HDF5 dataset read a block at a time (``rlgdemod demod --time-column``)."""
    path = Path(path)
    ext = path.suffix.lower()
    if fmt == "csv" or (fmt is None and ext in (".csv", ".tsv", ".txt")):
        return _csv_source(path, column)
    if fmt in ("mat", "h5") or (fmt is None and ext in (".mat", ".h5", ".hdf5")):
        f = open_named_arrays(path, fmt)
        try:
            _, arr = f.choose(column)
            if isinstance(arr, np.ndarray) and arr.ndim == 2 and 1 in arr.shape:
                arr = arr.reshape(-1)  # a MATLAB vector, 1 x n or n x 1
            _check_array(path, tuple(arr.shape), arr.dtype, f"variable {column!r} (the times)")
        except BaseException:
            if f.handle is not None:
                f.handle.close()
            raise
        return _array_source(path, arr, None if f.handle is None else f.handle.close)
    if fmt == "npz" or (fmt is None and ext == ".npz"):
        with np.load(path, allow_pickle=False) as z:
            if column not in z.files:
                raise InputError(f"{path}: no array {column!r} for the times (--time-column); it "
                                 f"has {', '.join(z.files)}")
            arr = z[column]
        _check_array(path, arr.shape, arr.dtype, f"array {column!r} (the times)")
        return _array_source(path, arr)
    raise InputError(f"{path}: --time-column {column} needs a text table (.csv, .tsv, .txt: a "
                     f"column), an .npz (an array) or a .mat or HDF5 file (a variable) input, not "
                     f"{ext or 'no extension'!r}")


def _check_array(path: Path, shape: tuple, dtype: np.dtype, what: str) -> None:
    if dtype.kind not in "iuf":
        raise InputError(f"{path}: {what} must be numbers, it has dtype {dtype}")
    if len(shape) not in (1, 2):
        raise InputError(f"{path}: {what} must be 1-D (samples) or 2-D (samples x axes), got "
                         f"shape {shape}")
    if shape[0] == 0:
        raise InputError(f"{path}: the pickoff is empty")


def _array_source(path: Path, arr: np.ndarray, close=None) -> PickoffSource:
    _check_array(path, arr.shape, arr.dtype, "the pickoff")
    pos = 0

    def next_block(n: int) -> np.ndarray:
        nonlocal pos
        block = np.asarray(arr[pos:pos + n])  # a memory map: only this block is read
        pos += block.shape[0]
        return block

    return PickoffSource(path, int(arr.shape[0]), 1 if arr.ndim == 1 else int(arr.shape[1]),
                         next_block, close=close)


def _npz_source(path: Path) -> PickoffSource:
    """Stream array ``pickoff`` out of the archive row block by row block (np.load would read it
    whole); a Fortran-ordered 2-D array, whose rows are not contiguous, is read whole."""
    try:
        zf = zipfile.ZipFile(path)
    except zipfile.BadZipFile as e:
        raise InputError(f"{path}: not a readable .npz archive ({e})") from None
    member = NPZ_ARRAY + ".npy"
    if member not in zf.namelist():
        names = [n[:-4] if n.endswith(".npy") else n for n in zf.namelist()]
        zf.close()
        raise InputError(f"{path}: no array {NPZ_ARRAY!r} (arrays: {', '.join(names)})")
    try:
        fh = zf.open(member)
        shape, fortran_order, dtype = npy_header(fh) or (None, False, None)
    except (ValueError, OSError, zipfile.BadZipFile) as e:
        zf.close()
        raise InputError(f"{path}: array {NPZ_ARRAY!r} is not a readable .npy ({e})") from None
    except BaseException:
        zf.close()
        raise
    if shape is None or (fortran_order and len(shape) == 2 and shape[1] > 1):
        zf.close()
        try:
            with np.load(path, allow_pickle=False) as z:
                arr = z[NPZ_ARRAY]
        except ValueError as e:  # e.g. an object array, which needs pickle
            raise InputError(f"{path}: array {NPZ_ARRAY!r} is not numeric ({e})") from None
        return _array_source(path, arr)
    _check_array(path, shape, dtype, f"array {NPZ_ARRAY!r}")
    row_shape = tuple(shape[1:])
    row_bytes = dtype.itemsize * int(np.prod(row_shape, dtype=np.int64))

    def next_block(n: int) -> np.ndarray:
        data = fh.read(n * row_bytes)
        rows = len(data) // row_bytes
        return np.frombuffer(data[:rows * row_bytes], dtype=dtype).reshape((rows, *row_shape))

    def close() -> None:
        fh.close()
        zf.close()

    return PickoffSource(path, int(shape[0]), 1 if len(shape) == 1 else int(shape[1]), next_block,
                         close=close)


def _default_csv_columns(path: Path, n_axes: int) -> str:
    """The pickoff columns of a separate CSV: ``pickoff`` (or one per axis), else the first."""
    header = _first_row(path)  # named as rlgdemod compare --pickoff reads it
    if header is not None:
        named = signal_columns(header, NPZ_ARRAY)
        if named is not None:
            return ",".join(named)
    width = len(header) if header is not None else 1
    return ",".join(str(i) for i in range(min(n_axes, width)))


def _first_row(path: Path) -> list | None:
    """The first row's fields, stripped (blank lines and # comments skipped, as everywhere)."""
    with open(path, newline="", encoding="utf-8-sig") as fh:
        for _, row in csv_data_rows(fh):
            return [c.strip() for c in row]
    return None


def _csv_source(path: Path, column) -> PickoffSource:
    # The counts reader's column rules, header detection and row counting, so that both take the
    # same rows of the same file in step.
    try:
        lay = csv_columns(path, column, default_stem=None)
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file") from None
    names, indices, has_header, n_rows = lay.names, lay.indices, lay.has_header, lay.n_rows
    if n_rows == 0:
        raise InputError(f"{path}: the pickoff is empty (no samples)")
    fh = open(path, newline="", encoding="utf-8-sig")
    rows = csv_data_rows(fh, skip_header=has_header)
    labels = [f"column {name!r}" for name in names]
    done = [0]

    def next_block(n: int) -> np.ndarray:
        block = csv_block(path, rows, n, indices, labels, finite_floats="the pickoff",
                          first_sample=done[0])
        done[0] += block.shape[0]
        return block[:, 0] if len(names) == 1 else block

    return PickoffSource(path, n_rows, len(names), next_block, columns=names, close=fh.close)
