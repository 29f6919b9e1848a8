"""What a segment task reads and writes: its own window of the record, and its own rows of the
output ``.npy`` files, each in the worker's process.

A task is handed a :class:`Window` (where its samples are, not the samples): it reads them itself,
so that no chunk of the record passes through the scheduler or from one worker to another, and a
worker holds only the windows of the tasks it runs. A record from :func:`from_npy` is read by exact
offset (one copy of the window's bytes); any other Dask array through its own graph, culled to the
window and computed in the task with dask's synchronous scheduler; a NumPy array is sliced.

Outputs are written with :func:`write_rows`: plain ``pwrite`` of the rows into the file's data at
their offset. Not through a memory map: first touching a mapped page costs a page fault, and
``flush`` (``msync``) writes the pages to the disk synchronously, which a scratch file read back
on the same machine does not need (the page cache is shared, and a killed process's writes are
in it). Closing the file is enough for a network file system's close-to-open consistency.

>>> import numpy as np, tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "a.npy")
>>> np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(6, 2)).flush()
>>> write_rows(path, 2, np.ones((3, 2)))
>>> np.load(path)[:, 0].tolist()
[0.0, 0.0, 1.0, 1.0, 1.0, 0.0]
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from rlgdemod.io.npz import npy_header

#: Largest write handed to one ``pwrite`` (Linux writes at most 0x7ffff000 bytes a call).
_WRITE_BYTES = 1 << 30

# Dask arrays made by :func:`from_npy` (their name -> the file's reader), so that a window of one
# is read by offset rather than through its chunks.
_READERS: dict[str, Callable] = {}


def register_reader(array, reader) -> None:
    """Say that ``array`` (a Dask array, whole) reads as ``reader(start, stop)`` (a picklable
    callable returning samples ``start .. stop`` as a NumPy array): its segments' windows are then
    read with it, in the task (the command line's raw and ``.npy`` sources use this)."""
    _READERS[array.name] = reader


class Window:
    """Samples ``start .. stop`` of a record, read where :meth:`read` runs (a task's worker).

    ``np.asarray(window)`` reads it too."""

    def __init__(self, source, start: int, stop: int, reader=None):
        self.start, self.stop = int(start), int(stop)
        self._reader = reader
        self._piece = None
        if reader is None:
            piece = source[self.start:self.stop]
            if hasattr(piece, "dask"):
                import dask

                (piece,) = dask.optimize(piece)  # culled: only this window's chunks
            self._piece = piece
        tail = tuple(source.shape[1:])
        self.shape = (self.stop - self.start,) + tail

    def read(self, scheduler: str = "sync", view: bool = False) -> np.ndarray:
        """The samples (a task reads with dask's synchronous scheduler: it is one of the
        cluster's threads already); ``view``: a read-only view of them where the reader has
        one (a ``.npy``'s memory map: no copy)."""
        if self._reader is not None:
            if view and hasattr(self._reader, "view"):
                return self._reader.view(self.start, self.stop)
            return np.asarray(self._reader(self.start, self.stop))
        piece = self._piece
        if hasattr(piece, "dask"):
            return np.asarray(piece.compute(scheduler=scheduler))
        return np.asarray(piece)

    def pieces(self, samples: int, scheduler: str = "sync") -> Iterator[tuple[int, np.ndarray]]:
        """The window ``samples`` at a time, as ``(first sample, samples)``: read by offset piece
        by piece where the window has a reader (a worker then holds one piece of the counts, not
        the window); otherwise read whole (a Dask array's chunks, computed once) and sliced."""
        step = max(int(samples), 1)
        if self._reader is not None:
            for a in range(self.start, self.stop, step):
                yield a, np.asarray(self._reader(a, min(self.stop, a + step)))
            return
        yield from pieces(self.read(scheduler), self.start, step)

    def __array__(self, dtype=None, copy=None):
        a = self.read()
        return a if dtype is None else a.astype(dtype, copy=False)

    def __len__(self) -> int:
        return self.shape[0]


def pieces(block, start: int, samples: int) -> Iterator[tuple[int, np.ndarray]]:
    """A task's block (a :class:`Window`, or the samples themselves, whose first is sample
    ``start``) ``samples`` at a time, as ``(first sample, samples)``."""
    if isinstance(block, Window):
        yield from block.pieces(samples)
        return
    a = np.asarray(block)
    step = max(int(samples), 1)
    for k in range(0, a.shape[0], step):
        yield start + k, a[k:k + step]


def window(source, start: int, stop: int):
    """A task's argument for samples ``start .. stop`` of ``source``: a :class:`Window` of a Dask
    array, the slice itself of a NumPy one."""
    if not hasattr(source, "dask"):
        return np.asarray(source[start:stop])
    return Window(source, start, stop, _READERS.get(source.name))


def read(source, start: int, stop: int) -> np.ndarray:
    """Samples ``start .. stop`` of ``source`` here (the client: a Dask array's chunks on local
    threads), as a NumPy array: of a ``.npy`` (:func:`from_npy`), a read-only view of its memory
    map (configuration reads 2^23 samples: a 64 MB copy was 20 ms before any task)."""
    w = window(source, start, stop)
    return w.read(scheduler="threads", view=True) if isinstance(w, Window) else w


def from_npy(path, chunk_samples: int):
    """A Dask array of a ``.npy`` file whose tasks memory-map it by path (nothing of the file is
    in the task graph); a segment's window of it is read by offset (:class:`Window`)."""
    import dask.array as dask_array
    from dask import delayed

    path = str(Path(path).resolve())
    a = np.load(path, mmap_mode="r", allow_pickle=False)
    n = a.shape[0]
    parts = []
    for b in range(0, n, chunk_samples):
        e = min(n, b + chunk_samples)
        d = delayed(read_npy, pure=True)(path, b, e)
        parts.append(dask_array.from_delayed(d, shape=(e - b,) + a.shape[1:], dtype=a.dtype))
    x = dask_array.concatenate(parts, axis=0) if len(parts) > 1 else parts[0]
    register_reader(x, NpyReader(path))
    return x


def read_npy(path: str, start: int, stop: int) -> np.ndarray:
    """Samples ``start .. stop`` of a ``.npy`` file (a copy, from its memory map)."""
    return np.array(np.load(path, mmap_mode="r", allow_pickle=False)[start:stop])


class NpyReader:
    """A ``.npy`` file's reader by offset (picklable: its path): called, a copy of the samples
    (:func:`read_npy`, what a task holds); :meth:`view`, a read-only view of its memory map."""

    def __init__(self, path: str):
        self.path = str(path)

    def __call__(self, start: int, stop: int) -> np.ndarray:
        return read_npy(self.path, start, stop)

    def view(self, start: int, stop: int) -> np.ndarray:
        return np.load(self.path, mmap_mode="r", allow_pickle=False)[start:stop]


def _data_layout(fh) -> tuple[int, tuple, np.dtype]:
    header = npy_header(fh)
    if header is None:
        raise ValueError(f"{fh.name}: a .npy format version other than 1.0 and 2.0 (rlgdemod "
                         f"writes those)")
    shape, fortran, dtype = header
    if fortran and len(shape) > 1:
        raise ValueError(f"{fh.name}: a Fortran-ordered array's rows are not contiguous")
    return fh.tell(), shape, dtype


def create_npy(path, shape: tuple, dtype) -> None:
    """A ``.npy`` file of ``shape`` and ``dtype``, its data zeros (a sparse file: the header
    written, the rest by truncating to the full size), for :class:`RowWriter` to fill. Not
    through ``np.lib.format.open_memmap(...).flush()``: the flush (``msync``) waits for the
    header's page to reach the disk, 40 to 46 ms for the six outputs of a record here, before
    any task could start."""
    dtype = np.dtype(dtype)
    header = {"descr": np.lib.format.dtype_to_descr(dtype), "fortran_order": False,
              "shape": tuple(int(k) for k in shape)}
    with open(path, "wb") as fh:
        try:
            np.lib.format.write_array_header_1_0(fh, header)
        except ValueError:  # a header too long for version 1.0 (many dimensions)
            fh.seek(0)
            fh.truncate()
            np.lib.format.write_array_header_2_0(fh, header)
        fh.truncate(fh.tell() + math.prod(header["shape"]) * dtype.itemsize)


class RowWriter:
    """Rows written into a ``.npy`` file in place (``pwrite`` at their offset; the file keeps its
    shape), the file opened and its header read once for all the rows a task writes."""

    def __init__(self, path):
        self.path = path
        self._fh = open(path, "r+b")
        try:
            self._offset, self._shape, self._dtype = _data_layout(self._fh)
        except BaseException:
            self._fh.close()
            raise
        self._row_bytes = math.prod(self._shape[1:]) * self._dtype.itemsize

    def write(self, start: int, rows: np.ndarray) -> None:
        """``rows`` from row ``start`` on."""
        shape = self._shape
        data = np.ascontiguousarray(rows, dtype=self._dtype)
        if tuple(data.shape[1:]) != tuple(shape[1:]) or start < 0 or \
                start + data.shape[0] > shape[0]:
            raise ValueError(f"{self.path}: rows {start}..{start + data.shape[0]} of shape "
                             f"{data.shape} do not fit the file's {shape}")
        buf = memoryview(data.reshape(-1).view(np.uint8))
        pos = self._offset + start * self._row_bytes
        fd = self._fh.fileno()
        while buf.nbytes:
            k = os.pwrite(fd, buf[:_WRITE_BYTES], pos)
            buf, pos = buf[k:], pos + k

    def close(self) -> None:
        self._fh.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def write_rows(path, start: int, rows: np.ndarray) -> None:
    """Write ``rows`` into the ``.npy`` file ``path`` from row ``start`` on, in place (``pwrite``
    at the rows' offset; the file keeps its shape)."""
    with RowWriter(path) as w:
        w.write(start, rows)
