"""A demodulated record kept on disk while its report is made: a report of any length in bounded
memory.

``rlgdemod report`` streams its input through the streaming demodulator and appends each chunk's
counts, outputs, gains and truth to a :class:`RecordStore`: one raw float64 file per series and
gyro in a temporary folder. The metrics (:func:`rlgdemod.metrics.evaluation.evaluate_with_curves`)
and the figures' data (:mod:`rlgdemod.viz.figure_data`) then read it through
:class:`~rlgdemod.metrics.kernels.Blocks`, a block at a time: the same kernels as on arrays in
memory, so the same numbers, and memory that does not grow with the record (the store's pages are
the kernel's page cache, not the process's). Disk: 8 bytes per sample and series (counts,
zero_lag, fir, stripped, two gains, truth): 56 bytes per sample per gyro with a truth.

:func:`stream_truth` reads a truth a block at a time from a ``.npy`` or a ``.npz`` member (of any
other file it is read whole).

Examples
--------
>>> import numpy as np, tempfile
>>> with RecordStore(tempfile.mkdtemp(), n_gyros=1) as store:
...     store.append("zero_lag", 0, np.arange(5.0))
...     store.append("zero_lag", 0, np.arange(5.0, 8.0))
...     x = store.series("zero_lag")
...     x.size, x[2:6].tolist()
(8, [2.0, 3.0, 4.0, 5.0])
"""

from __future__ import annotations

import os
import shutil
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.npz import npy_header
from rlgdemod.metrics.kernels import Blocks, Table

__all__ = ["RecordStore", "StoredResult", "stream_truth", "SERIES"]

#: The series a record store keeps per gyro.
SERIES = ("counts", "zero_lag", "fir", "stripped", "gain_0", "gain_1", "truth")

_ITEM = 8  # bytes of a float64


class RecordStore:
    """Series of float64 samples per gyro, appended in order and read back a block at a time.

    ``folder``: where the temporary folder goes (removed by :meth:`close`, or on leaving a
    ``with`` block).
    """

    def __init__(self, folder=None, *, n_gyros: int):
        self.n_gyros = int(n_gyros)
        self.root = Path(tempfile.mkdtemp(prefix="rlgdemod-report-", dir=folder))
        self._files: dict[tuple[str, int], object] = {}
        self._sizes: dict[tuple[str, int], int] = {}
        self._fds: dict[tuple[str, int], int] = {}

    def __enter__(self) -> RecordStore:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _path(self, name: str, gyro: int) -> Path:
        return self.root / f"{name}_{gyro}.f64"

    def append(self, name: str, gyro: int, values) -> None:
        """Append samples (converted to float64) to series ``name`` of gyro ``gyro``."""
        key = (name, gyro)
        if key not in self._files:
            self._files[key] = open(self._path(name, gyro), "wb")
            self._sizes[key] = 0
        a = np.ascontiguousarray(values, dtype=np.float64)
        try:
            self._files[key].write(a.data)
        except OSError as exc:
            raise InputError(f"{self.root}: cannot write the report's working copy of the "
                             f"record ({exc.strerror or exc}; it needs 8 bytes per sample and "
                             f"series on disk)") from None
        self._sizes[key] += a.size

    def has(self, name: str) -> bool:
        return (name, 0) in self._files

    def series(self, name: str, gyro: int = 0) -> Blocks:
        """Series ``name`` of gyro ``gyro`` as a :class:`Blocks` reading the file."""
        key = (name, gyro)
        if key not in self._fds:
            self._files[key].flush()
            self._fds[key] = os.open(self._path(name, gyro), os.O_RDONLY)
        fd = self._fds[key]

        def block(i: int, j: int) -> np.ndarray:
            out = np.empty(j - i)
            if j > i:
                got = os.preadv(fd, [out.data.cast("B")], i * _ITEM)
                if got != (j - i) * _ITEM:
                    raise InputError(f"{self.root}: the report's working copy of the record "
                                     f"was cut short ({got} of {(j - i) * _ITEM} bytes)")
            return out

        return Blocks(self._sizes[key], block)

    def table(self, name: str):
        """Series ``name`` of every gyro: a Blocks for one gyro, else a :class:`Table`."""
        cols = [self.series(name, j) for j in range(self.n_gyros)]
        return cols[0] if self.n_gyros == 1 else Table(cols)

    def close(self) -> None:
        for fd in self._fds.values():
            os.close(fd)
        for f in self._files.values():
            f.close()
        self._fds, self._files = {}, {}
        shutil.rmtree(self.root, ignore_errors=True)


class StoredResult:
    """A :class:`~rlgdemod.result.DemodResult`'s attributes over a :class:`RecordStore`: the
    outputs as Blocks (a Table for several gyros), the gains as a Table of two columns per gyro;
    ``gaps``, the indices of the samples that follow missing ones (a record read with its times),
    in place of the sample numbers, which are not stored."""

    def __init__(self, store: RecordStore, *, fs: float, delay: int, method: str, settings,
                 gain_names, gaps=None):
        self.zero_lag = store.table("zero_lag")
        self.fir = store.table("fir")
        self.stripped = store.table("stripped")
        self.gains = Table([store.series(f"gain_{k}", j) for j in range(store.n_gyros)
                            for k in range(2)])
        self.fs, self.delay, self.method = float(fs), int(delay), method
        self.settings, self.gain_names = settings, gain_names
        self.n_gyros = store.n_gyros
        self.gaps = gaps


def _npy_header(fh, path):
    """``(shape, fortran_order, dtype)``, or None for a version other than 1.0 and 2.0."""
    try:
        return npy_header(fh)
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"{path}: not a readable .npy array ({exc})") from None


def _open_member(path: Path, name: str):
    """A file object at the start of the .npy (or the .npz member ``name``), or None."""
    try:
        if path.suffix.lower() == ".npz":
            z = zipfile.ZipFile(path)
            if f"{name}.npy" not in z.namelist():
                z.close()
                return None
            fh = z.open(f"{name}.npy")
            fh.close_archive = z.close  # closed with the member
            return fh
        if path.suffix.lower() == ".npy":
            return open(path, "rb")
    except (OSError, zipfile.BadZipFile):
        return None
    return None


def _close(fh) -> None:
    fh.close()
    getattr(fh, "close_archive", lambda: None)()


def stream_truth(path, name: str = "truth"):
    """The array ``name`` of a ``.npy`` (or a ``.npz`` member) as ``(shape, blocks)``:
    ``blocks()`` yields float64 rows in order, in bounded memory; None when the file is neither
    (or holds no such member, is stored in Fortran order, or in a .npy version other than 1.0 and
    2.0): read it whole then."""
    path = Path(path)
    fh = _open_member(path, name)
    if fh is None:
        return None
    try:
        header = _npy_header(fh, path)
    finally:
        _close(fh)
    if header is None:
        return None
    shape, fortran, dtype = header
    if fortran or dtype.kind not in "iuf" or len(shape) not in (1, 2):
        return None
    width = int(np.prod(shape[1:])) if len(shape) > 1 else 1

    def blocks(rows: int = 1 << 16):
        f = _open_member(path, name)
        try:
            _npy_header(f, path)
            left = shape[0]
            while left:
                m = min(rows, left)
                raw = f.read(m * width * dtype.itemsize)
                if len(raw) != m * width * dtype.itemsize:
                    raise InputError(f"{path}: array {name!r} is cut short")
                a = np.frombuffer(raw, dtype=dtype).astype(np.float64)
                yield a.reshape(m, width)
                left -= m
        finally:
            _close(f)

    return tuple(shape), blocks
