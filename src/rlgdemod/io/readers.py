"""Reading counter recordings in bounded memory (:func:`open_counts`), and a truth or counts
signal whole (:func:`load_signal`).

Inputs (by extension, or ``fmt=``):

* ``.npy``: a 1-D (samples) or 2-D (samples x axes) array of counts; memory-mapped. ``column``
  picks axes (columns) by 0-based index, as for the ``.npz`` array.
* ``.npz``: as written by ``rlgdemod simulate``: array ``counts`` (and ``fs``, ``counter_bits``;
  :func:`rlgdemod.io.npz.npz_metadata` reads these and the rest of its extras).
* In both, integers narrower than 64 bits (``int16``, ``uint32``...) are a wrapping counter's
  readings: unwrapped modulo their width (unless ``counter_bits`` says otherwise).
* ``.csv`` (and a logger's ``.tsv``, ``.txt``: text tables alike): one column of counts chosen
  by name or 0-based index, or several (comma-separated names or indices) for several axes; by
  default the header's ``counts`` column, or one per axis ``counts_0, counts_1...``
  (``counts_x, counts_y...``: what ``rlgdemod simulate`` writes), else the first column that is
  not a time. An optional header line; blank lines and ``#`` comment lines
  are skipped anywhere, and a comment ``# fs=8000 counter_bits=16`` gives the sample rate and
  counter width (as an ``.npz`` does). The separator and decimal mark are sniffed from the file
  (:mod:`rlgdemod.io.dialect`: ``;`` with decimal commas too). UTF-8, with or without a byte-order
  mark.
* ``.mat`` (v5, and v7.3 with h5py) and ``.h5``/``.hdf5`` (h5py): the array ``variable`` names,
  else ``counts``, else the only numeric one (:mod:`rlgdemod.io.matfile`); their ``fs``.
* raw counter dumps (:mod:`rlgdemod.io.rawfile`), ``fmt`` ``int8`` to ``int64`` or ``uint8`` to
  ``uint64`` (extensions ``.i16``, ``.u32``...), little- or big-endian (``byte_order``), ``axes``
  interleaved: the counter's readings, unwrapped modulo their width.
* A time or sample-number column (array, variable) beside the counts, named as one (``time_s``,
  ``sample``...; or ``time_column``), is read for the sample rate it shows
  (:attr:`CountSource.timebase`; :mod:`rlgdemod.io.samplerate` weighs it against ``fs``).

Every chunk is checked for what no gyro counter does (:mod:`rlgdemod.io.checks`): readings the
counter width cannot hold, jumps of a counter's width in counts not unwrapped, steps far beyond
any gyro's; each an error that says which flag fits.

Outputs: :mod:`rlgdemod.io.writers` writes them, :mod:`rlgdemod.io.results` reads them back.

Examples
--------
>>> import numpy as np, tempfile, os
>>> from rlgdemod.io.readers import open_counts
>>> path = os.path.join(tempfile.mkdtemp(), "rec.i16")
>>> np.array([32766, 32767, -32768], dtype="<i2").tofile(path)
>>> src = open_counts(path)
>>> src.n_samples, np.concatenate(list(src.chunks(2))).tolist()
(3, [32766, 32767, 32768])
"""

from __future__ import annotations

import mmap
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.core.counter import CounterUnwrapper, as_counts, check_layout
from rlgdemod.errors import InputError
from rlgdemod.io.checks import (check_counter_bits, check_file, check_fits_width, check_steps,
                                counter_bits_value, float_array, wrap_error, wrap_width)
from rlgdemod.io.csvfile import (comment_float, comment_number, csv_block, csv_column, csv_columns,
                                 csv_data_rows, read_csv_table, signal_columns,
                                 unread_columns_warning)
from rlgdemod.io.dialect import CsvDialect
from rlgdemod.io.matfile import FS_NAMES, open_named_arrays
from rlgdemod.io.npz import (MEMBER_ERRORS, check_zip, magic, npz_array, npz_member, npz_number,
                             open_npz, read_npz_metadata)
from rlgdemod.io.rawfile import RAW_EXTENSIONS, RAW_FORMATS, open_raw
from rlgdemod.io.samplerate import TIME_ROWS, TimeBase, find_time_name, timebase_from_values

__all__ = ["CountSource", "open_counts", "load_signal", "load_signal_and_bits", "match_shape",
           "RAW_FORMATS", "RAW_EXTENSIONS", "INPUT_FORMATS"]

INPUT_FORMATS = ("npy", "npz", "csv", "mat", "h5", *RAW_FORMATS)
#: Extensions of the formats that are not raw dumps.
FORMAT_EXTENSIONS = {".npy": "npy", ".npz": "npz", ".csv": "csv", ".tsv": "csv", ".txt": "csv",
                     ".mat": "mat", ".h5": "h5", ".hdf5": "h5"}


@dataclass
class CountSource:
    """A recording opened for reading in chunks (see :func:`open_counts`).

    Attributes
    ----------
    path : Path
    fmt : str
        One of :data:`INPUT_FORMATS` (``npy``, ``csv``, ``mat``, ``h5``, ``int32``, ``uint16``...).
    n_samples : int
    n_axes : int
    counter_bits : int or None
        Width of the wrapping counter the chunks are unwrapped from (None: already unwrapped).
    fs : float or None
        Sample rate stored in the file, Hz, if any.
    columns : list of str
        What was read (CSV column names, or array names).
    counter_bits_from : str or None
        Where ``counter_bits`` comes from: ``"counter_bits given"``, ``"the file's counter_bits"``
        or the file's integer samples, whose width it is (e.g. ``"int16 samples"``).
    timebase : TimeBase or None
        What the file's time or sample-number column says of its sampling (None: it has none).
    warnings : list of str
        What the reading found doubtful (one line each): the commands print them and keep them in
        the result's ``settings["warnings"]``.
    warnings_after : list of str
        Printed once the record is demodulated (columns left unread; an error names the column).
    dialect : CsvDialect or None
        A CSV's separator and decimal mark.
    """

    path: Path
    fmt: str
    n_samples: int
    n_axes: int
    counter_bits: int | None = None
    fs: float | None = None
    columns: list = field(default_factory=list)
    counter_bits_from: str | None = None
    timebase: TimeBase | None = None
    warnings: list = field(default_factory=list)
    warnings_after: list = field(default_factory=list)
    warnings_shown: int = 0  # how many of them the command line has printed
    dialect: CsvDialect | None = None
    _array: np.ndarray | None = None
    _csv_cols: list | None = None
    _csv_has_header: bool = False
    _axes: list | None = None        # the array's columns read (--column), None: all
    _axis_names: list | None = None  # how messages name each axis read (None: axis 0, axis 1...)
    _csv_labels: list | None = None  # how messages name each CSV column read
    _handle: object = None           # an open HDF5 file whose dataset is _array

    @property
    def where(self) -> str:
        """The file, and for one column of several, that column (for a CSV saying when it was
        taken by default): what messages about the counts start with."""
        if self.n_axes == 1 and self._axis_names:
            return f"{self.path}: {self._axis_names[0]}"
        return str(self.path)

    @property
    def unwrap_note(self) -> str:
        """For a summary: ``", unwrapped as a 16-bit counter: int16 samples"``, or ``""`` when
        the counts are taken as they are."""
        if self.counter_bits is None or self.counter_bits >= 64:
            return ""
        return f", unwrapped as a {self.counter_bits}-bit counter: {self.counter_bits_from}"

    def chunks(self, chunk_samples: int = 1 << 18,
               first_samples: int | None = None) -> Iterator[np.ndarray]:
        """Validated int64 counts, unwrapped when the file is a wrapping counter; in order.

        ``first_samples``: the size of the first chunk, when it should differ (a demodulator
        configures itself from it); then ``chunk_samples`` each.
        """
        unwrap = CounterUnwrapper(self.counter_bits) if self.counter_bits is not None else None
        sizes = _chunk_sizes(chunk_samples, first_samples)
        if self.fmt == "csv":
            it = self._csv_chunks(sizes)
        else:
            it = self._array_chunks(sizes)
        # a width the user or the file gives is checked; a width of the samples' type always fits
        given = self.counter_bits is not None and not str(self.counter_bits_from).endswith(
            "samples")
        previous, first = None, True
        for start, raw in it:
            counts = as_counts(raw, where=self.where, first_sample=start,
                               axis_names=self._axis_names)
            if given:
                check_fits_width(counts, self.counter_bits, self.counter_bits_from, self.where,
                                 start)
            said = self.counter_bits is not None or self.counter_bits_from is not None
            if not said and counts.shape[0]:
                found = wrap_width(counts, previous)
                if found is not None:
                    raise wrap_error(self.where, found, start)
                previous = counts[-1]
            out = unwrap.process(counts) if unwrap is not None else counts
            if first:
                check_steps(out, self.where, raw_dump=self.fmt in RAW_FORMATS)
                first = False
            yield out

    def raw_block(self, start: int, stop: int) -> np.ndarray:
        """Samples ``start .. stop`` as stored (not unwrapped), validated as int64 counts: random
        access into a memory-mapped input (``.npy``, raw dumps), what parallel demodulation reads
        by path. A ``.csv`` or ``.npz`` has none: InputError."""
        if self.fmt in ("csv", "npz", "mat", "h5"):
            raise InputError(f"{self.path}: a .{self.fmt} file cannot be read at an offset; "
                             f"convert it to .npy for parallel reading")
        block = np.asarray(self._array[start:stop])
        if self._axes is not None and block.ndim == 2:
            block = block[:, self._axes[0]] if len(self._axes) == 1 else block[:, self._axes]
        return as_counts(block, where=self.where, first_sample=start, axis_names=self._axis_names)

    def read(self) -> np.ndarray:
        """The whole record as int64 (for records that fit in memory)."""
        parts = list(self.chunks())
        return np.concatenate(parts) if parts else np.empty((0,), np.int64)

    def _array_chunks(self, sizes):
        a = self._array
        start = 0
        while start < self.n_samples:
            size = next(sizes)
            block = np.asarray(a[start:start + size])
            if self._axes is not None and block.ndim == 2:
                block = block[:, self._axes[0]] if len(self._axes) == 1 else block[:, self._axes]
            _release_pages(a)
            yield start, block
            start += size

    def _csv_chunks(self, sizes):
        with open(self.path, newline="", encoding="utf-8-sig") as fh:
            rows = csv_data_rows(fh, skip_header=self._csv_has_header, dialect=self.dialect)
            start = 0
            for size in sizes:
                block = csv_block(self.path, rows, size, self._csv_cols, self._csv_labels)
                if block.shape[0]:
                    yield start, self._shape(block)
                    start += block.shape[0]
                if block.shape[0] < size:
                    return

    def _shape(self, a: np.ndarray) -> np.ndarray:
        return a[:, 0] if self.n_axes == 1 else a


def _release_pages(a) -> None:
    """Drop the pages of a memory-mapped input that a chunk was read from out of this process's
    resident memory (they stay in the system's page cache): a record read in chunks from a
    ``.npy`` or a raw dump then costs resident memory for a chunk, not for the whole file."""
    mm = getattr(a, "_mmap", None)  # numpy.memmap's mapping (None: an array in memory)
    if mm is not None and hasattr(mm, "madvise") and hasattr(mmap, "MADV_DONTNEED"):
        try:
            mm.madvise(mmap.MADV_DONTNEED)
        except (OSError, ValueError):  # a closed or unusual mapping: nothing to release
            pass


def _chunk_sizes(chunk_samples: int, first_samples: int | None) -> Iterator[int]:
    if chunk_samples < 1:
        raise InputError(f"chunk_samples must be at least 1, got {chunk_samples}")
    yield max(int(first_samples), 1) if first_samples is not None else int(chunk_samples)
    while True:
        yield int(chunk_samples)


def _infer_format(path: Path, fmt: str | None) -> str:
    if fmt:
        if fmt not in INPUT_FORMATS:
            raise InputError(f"unknown input format {fmt!r}; valid: {', '.join(INPUT_FORMATS)}")
        return fmt
    ext = path.suffix.lower()
    if ext in FORMAT_EXTENSIONS:
        return FORMAT_EXTENSIONS[ext]
    if ext in RAW_EXTENSIONS:
        return RAW_EXTENSIONS[ext]
    raise InputError(f"{path}: cannot tell the format from the extension {ext!r}; give --format "
                     f"({', '.join(INPUT_FORMATS)})")


def open_counts(path, fmt: str | None = None, column=None, counter_bits: int | None = None, *,
                axes: int | None = None, byte_order: str | None = None,
                variable: str | None = None, time_column: str | None = None,
                time_unit: str | None = None) -> CountSource:
    """Open a recording of counter samples for chunked reading.

    Parameters
    ----------
    path : str or Path
    fmt : str, optional
        One of :data:`INPUT_FORMATS`; by default from the extension.
    column : str or int, optional
        CSV column(s) by name or 0-based index, comma-separated for several axes (default:
        ``counts``, or ``counts_0``... / ``counts_x``... per axis, else the first column that is
        not a time); for arrays (``.npy``, ``.npz``, ``.mat``, ``.h5``), their columns (axes) by
        0-based index (default: all).
    counter_bits : int, optional
        The counts wrap at this width and are unwrapped. ``.npz`` files from ``rlgdemod simulate``
        carry their own (its CSV files in a ``# counter_bits=`` comment); raw dumps and integer
        arrays narrower than 64 bits (``int8`` to ``int32``, ``uint8`` to ``uint32``), a wrapping
        counter's readings, default to their samples' width.
    axes : int, optional
        A raw dump's interleaved axes (default 1).
    byte_order : str, optional
        A raw dump's: ``"little"`` (default) or ``"big"``.
    variable : str, optional
        The array of a ``.mat`` or HDF5 file that holds the counts (an HDF5 path for a dataset in a
        group); by default ``counts``, else the only numeric array that is not a time.
    time_column : str, optional
        The column (array) of times or sample numbers read for the rate (default: one named as a
        time, ``time_s``, ``t``, ``sample``...). ``time_unit``: ``"s"``, ``"samples"`` (default:
        from its name).

    Raises
    ------
    InputError
        The file is missing, empty, truncated, or not numeric; the message names it.
    """
    path = Path(path)
    fmt = _infer_format(path, fmt)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, not a recording")
    if fmt not in RAW_FORMATS and (axes is not None or byte_order is not None):
        raise InputError(f"{path}: --axes and --byte-order are for raw dumps (--format "
                         f"{'|'.join(RAW_FORMATS)}); a .{fmt} file says its own shape")
    if variable is not None and fmt not in ("mat", "h5", "npz"):
        raise InputError(f"{path}: --variable names an array of a .mat, .h5 or .npz file, not of "
                         f"a .{fmt} file (--column chooses a CSV's columns)")
    try:
        if fmt in RAW_FORMATS:
            arr = open_raw(path, fmt, byte_order, axes)  # --column picks of its --axes
            bits, why = _counter_width(path, arr.dtype, counter_bits)
            return _array_source(path, fmt, arr, bits, None, [fmt], why, column)
        if fmt == "npy":
            arr = _load_npy(path)
            bits, why = _counter_width(path, arr.dtype, counter_bits)
            return _array_source(path, fmt, arr, bits, None, ["counts"], why, column)
        if fmt == "npz":
            return _open_npz(path, column, counter_bits, variable, time_column, time_unit)
        if fmt in ("mat", "h5"):
            return _open_named(path, fmt, column, counter_bits, variable, time_column, time_unit)
        return _open_csv(path, column, counter_bits, time_column, time_unit)
    except PermissionError:
        raise InputError(f"{path}: permission denied") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a recording") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file (give --format for a raw dump)") from None


def _load_npy(path: Path) -> np.ndarray:
    if magic(path).startswith(b"PK"):  # a zip: np.load would open it as an .npz
        if not zipfile.is_zipfile(path):
            raise InputError(f"{path}: not a .npy array: it starts as a zip archive "
                             f"(\"PK\") but is not a readable one either")
        raise InputError(f"{path}: a .npz archive (zip), not a .npy array: give --format "
                         f"npz (or name it .npz)")
    try:
        arr = np.load(path, mmap_mode="r", allow_pickle=False)
    except PermissionError:
        raise
    except MEMBER_ERRORS as e:  # a damaged header, a negative shape, tokenizer errors
        raise InputError(f"{path}: not a readable .npy array ({type(e).__name__}: "
                         f"{e})") from None
    return arr


def _open_npz(path, column, counter_bits, variable, time_column, time_unit) -> CountSource:
    check_zip(path)
    try:
        z = np.load(path, allow_pickle=False)
    except PermissionError:
        raise
    except MEMBER_ERRORS as e:
        raise InputError(f"{path}: not a readable .npz archive ({type(e).__name__}: "
                         f"{e})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):  # a .npy under another name: one array
        raise InputError(f"{path}: not a .npz archive (it holds a single array; give "
                         f"--format npy)")
    name = variable or "counts"
    with z:  # an .npz is read whole: the archive is closed before any chunk is asked for
        if name not in z.files:
            raise InputError(f"{path}: no array {name!r} (arrays: "
                             f"{', '.join(z.files) or 'none, the archive is empty'}"
                             + ("" if variable else "; choose one with --variable NAME") + ")")
        meta = read_npz_metadata(z, path, read_truth=False)
        counts = npz_member(z, name, path, value_error=f"array {name!r} is not numeric")
        tname = time_column or find_time_name(n for n in z.files if n != name)
        times = None
        if tname is not None and tname in z.files:
            times = npz_member(z, tname, path, value_error=f"array {tname!r} is not numeric")
    bits, why = _counter_width(path, counts.dtype, counter_bits, stored=meta.counter_bits)
    src = _array_source(path, "npz", counts, bits, meta.fs, [name], why, column)
    _set_timebase(src, tname, times, time_unit)
    return src


def _open_named(path, fmt, column, counter_bits, variable, time_column, time_unit) -> CountSource:
    """A ``.mat`` or HDF5 file's counts (:mod:`rlgdemod.io.matfile`)."""
    named = open_named_arrays(path, fmt)
    name, arr = named.choose(variable)
    fs = next((v for v in (named.number(name, k) for k in FS_NAMES) if v is not None), None)
    stored = named.number(name, "counter_bits")
    if stored is not None:
        stored = counter_bits_value(stored, f"{path}: counter_bits")
    bits, why = _counter_width(path, arr.dtype, counter_bits, stored=stored)
    src = _array_source(path, fmt, arr, bits, fs, [name], why, column)
    src._handle = named.handle
    timed = named.time_array(exclude=name) if time_column is None else (
        (time_column, np.asarray(named.choose(time_column)[1][:])))
    if timed is not None:
        _set_timebase(src, timed[0], timed[1], time_unit)
    return src


def _open_csv(path, column, counter_bits, time_column, time_unit) -> CountSource:
    if counter_bits is not None:
        check_counter_bits(counter_bits, path)
    lay = csv_columns(path, column)
    if lay.n_rows == 0:
        raise InputError(f"{path}: the record is empty (a header and no samples)")
    # rlgdemod simulate's "# fs=8000 counter_bits=16" comment, as an .npz carries fs and
    # counter_bits
    fs = comment_number(path, lay.meta, "fs", float)
    stored = comment_number(path, lay.meta, "counter_bits", None)
    # text has no sample width of its own: only the flag or the comment gives one
    bits, why = _counter_width(path, np.dtype(np.float64), counter_bits, stored=stored)
    # messages name the column when the file has several
    names = lay.labels if lay.n_fields > 1 else None
    src = CountSource(path, "csv", lay.n_rows, len(lay.names), bits, fs, lay.names,
                      counter_bits_from=why, dialect=lay.dialect, _csv_cols=lay.indices,
                      _csv_has_header=lay.has_header, _axis_names=names,
                      _csv_labels=lay.labels)
    # columns a default counts column left unread: said once the record is demodulated
    src.warnings_after.extend(unread_columns_warning(path, lay, column, time_column))
    tname = time_column
    if tname is None and lay.has_header:
        tname = find_time_name(n for n in lay.header if n not in lay.names)
    if tname is not None and lay.has_header and tname in lay.header:
        where = lay.header.index(tname)
        label = f"column {tname!r}"
        try:
            with open(path, newline="", encoding="utf-8-sig") as fh:
                rows = csv_data_rows(fh, skip_header=True, dialect=lay.dialect)
                block = csv_block(path, rows, TIME_ROWS, [where], [label],
                                  finite_floats="the times")
        except InputError as e:
            if time_column is not None:
                raise
            src.warnings.append(f"{e} (not used for the sample rate)")
            return src
        _set_timebase(src, tname, block[:, 0], time_unit)
    return src


def _set_timebase(src: CountSource, name, values, unit) -> None:
    if name is None or values is None:
        return
    values = np.asarray(values)
    if values.ndim != 1 and not (values.ndim == 2 and 1 in values.shape):
        src.warnings.append(f"{src.path}: array {name!r} of shape {values.shape} is not one time "
                            f"per sample (not used for the sample rate)")
        return
    values = values.reshape(-1)[:TIME_ROWS]
    src.timebase = timebase_from_values(values, name, unit)


def _counter_width(path, dtype: np.dtype, counter_bits,
                   stored: int | None = None) -> tuple[int | None, str | None]:
    """The width the samples are unwrapped at (None: not at all), and where it comes from.

    ``counter_bits`` (given) first, else the file's own ``stored`` counter_bits (an ``.npz``; 64:
    never wraps), else the width of integer samples narrower than 64 bits (a raw dump's, or an
    ``int8`` to ``int32``/``uint32`` array's: what a wrapping counter's readings are stored as).
    """
    dtype = np.dtype(dtype)
    width = 8 * dtype.itemsize if dtype.kind in "iu" else None
    if counter_bits is not None:
        bits, why = counter_bits, "counter_bits given"
    elif stored is not None:
        if stored >= 64:  # said not to wrap: no jump is taken for a wrap either
            return None, "the file's counter_bits 64: never wraps"
        bits, why = stored, "the file's counter_bits"
    elif width is not None and width < 64:
        bits, why = width, f"{dtype.name} samples"
    else:
        return None, None
    check_counter_bits(bits, path)
    if width is not None and bits > width:
        raise InputError(f"{path}: counter_bits {bits} is wider than the file's {width}-bit "
                         f"samples ({dtype.name}), which cannot hold such a counter")
    return int(bits), why


def _array_source(path, fmt, arr, counter_bits, fs, columns, counter_bits_from=None,
                  column=None) -> CountSource:
    if arr.dtype.kind not in "iuf":
        raise InputError(f"{path}: counts must be numbers, the array has dtype {arr.dtype}")
    if arr.ndim not in (1, 2):
        raise InputError(f"{path}: counts must be 1-D (samples) or 2-D (samples x axes), "
                         f"got shape {arr.shape}")
    if arr.shape[0] == 0:
        raise InputError(f"{path}: the record is empty")
    if arr.ndim == 2 and arr.shape[1] == 0:
        raise InputError(f"{path}: shape {arr.shape} has no axes (no columns): counts are samples "
                         f"x axes")
    n, width = int(arr.shape[0]), 1 if arr.ndim == 1 else int(arr.shape[1])
    if width > n:  # stored axes x samples: say so even when --column picks a few "axes"
        check_layout(arr.shape, str(path))
    axes = _array_axes(path, column, width, arr.ndim)
    if axes is None and arr.ndim == 2 and width == 1:  # (n, 1): one gyro, read as (n,)
        axes = [0]
    n_axes = width if axes is None else len(axes)
    check_layout((n, n_axes) if arr.ndim == 2 else (n,), str(path))
    names = None
    if axes is not None and arr.ndim == 2 and width > 1:
        names = [f"axis {i}" for i in axes]  # the file's own column numbers, in messages
    return CountSource(path, fmt, n, n_axes, counter_bits, fs, columns, _array=arr,
                       counter_bits_from=counter_bits_from, _axes=axes, _axis_names=names)


def _array_axes(path, column, width: int, ndim: int) -> list | None:
    """The columns of a (samples x axes) array that ``column`` picks: 0-based indices, a comma
    list for several; None for all. An array has no column names, so a name is refused."""
    if column is None:
        return None
    axes = []
    for item in str(column).split(","):
        item = item.strip()
        if not item.lstrip("-").isdigit():
            raise InputError(f"{path}: column {item!r}: an array's columns have no names; choose "
                             f"axes by 0-based index (0 to {width - 1}), a comma list for several")
        i = int(item)
        if not 0 <= i < width:
            what = f"{width} columns (axes)" if ndim == 2 else "one axis (a 1-D array)"
            raise InputError(f"{path}: no column {i}; the array has {what}: 0 to {width - 1}")
        axes.append(i)
    return axes


def load_signal(path: Path, name: str, n_axes: int) -> np.ndarray:
    """``truth`` or ``counts`` from .npy, .npz, .csv or (counts) a raw dump."""
    return load_signal_and_bits(path, name, n_axes)[0]


def load_signal_and_bits(path: Path, name: str, n_axes: int) -> tuple[np.ndarray, int | None]:
    """``truth`` or ``counts`` from .npy, .npz, .csv, .mat, .h5 or (counts) a raw ``.i16``,
    ``.i32``... dump, and the width of the wrapping counter the file says it came from (None: not known)."""
    check_file(path)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            arr = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError) as exc:
            raise InputError(f"{path}: cannot read as .npy ({exc})") from None
        arr = np.asarray(arr)
        width = 8 * arr.dtype.itemsize if arr.dtype.kind in "iu" else 64
        out = float_array(path, "the array", arr)
        bits = None
        if name == "counts" and width < 64:
            bits = width
            if arr.ndim >= 1 and arr.shape[0] > 1:
                # as demod reads it
                out = CounterUnwrapper(width).process(arr.astype(np.int64)).astype(np.float64)
        return out, bits
    if suffix == ".npz":
        with open_npz(path) as data:
            arr = npz_array(path, data, name)
            bits = npz_number(path, data, ("counter_bits",))
            arr = float_array(path, f"array '{name}'", arr)
            bits = int(bits) if bits is not None and 0 < bits < 64 else None
            if name == "counts" and bits is not None and arr.shape[0] > 1:
                arr = CounterUnwrapper(bits).process(arr).astype(np.float64)
            return arr, bits
    if suffix == ".csv":
        header, data, meta = read_csv_table(path, need_header=False)
        if header is not None:
            cols = signal_columns(header, name)
            plain = cols == [name]
            if cols is None and len(header) == 1:
                cols, plain = header, True  # the only column: it cannot be another one
            if cols is None:
                raise InputError(f"{path}: no column '{name}' (nor '{name}_0'..., "
                                 f"'{name}_x'...); columns: {', '.join(header)}")
            arrs = [csv_column(path, header, data, c) for c in cols]
            arr = arrs[0] if plain else np.column_stack(arrs)
        elif n_axes > 1 and data.shape[1] >= n_axes:  # no header: the columns in order
            arr = float_array(path, f"columns 0..{n_axes - 1}", data[:, :n_axes])
        else:
            arr = float_array(path, "column 0", data[:, 0])
        # rlgdemod simulate's '# counter_bits=N' comment: wrapped counts, as in its .npz
        bits = comment_float(path, meta, ("counter_bits",))
        bits = int(bits) if bits is not None and 0 < bits < 64 else None
        if name == "counts" and bits is not None and arr.shape[0] > 1:
            arr = CounterUnwrapper(bits).process(arr).astype(np.float64)
        return arr, bits
    if name == "counts" and (suffix in RAW_EXTENSIONS or suffix in (".mat", ".h5", ".hdf5")):
        src = open_counts(path)  # as `rlgdemod demod` reads it, unwrapped at the samples' width
        return src.read().astype(np.float64), src.counter_bits
    if suffix in (".mat", ".h5", ".hdf5"):  # the array of that name (e.g. 'truth')
        _, arr = open_named_arrays(path).choose(name)
        return float_array(path, f"array '{name}'", np.asarray(arr[()])), None
    raise InputError(f"{path}: unsupported file type '{path.suffix}' for --{name} (evaluate "
                     f"takes .npy, .npz, .csv, .mat or .h5"
                     + (", or a raw .i16/.i32/.i64... dump" if name == "counts" else "") + ")")


def match_shape(path: Path, arr: np.ndarray, out_path: Path, shape: tuple) -> np.ndarray:
    if arr.ndim == 0 or arr.ndim > 2:
        raise InputError(f"{path}: expected shape (samples,) or (samples, axes), got {arr.shape}")
    if arr.shape[0] != shape[0]:
        raise InputError(f"{path} has {arr.shape[0]} samples but {out_path} has {shape[0]}")
    if arr.shape == shape:
        return arr
    if arr.size == int(np.prod(shape)) and (arr.ndim == 1 or arr.shape[1] == 1):
        return arr.reshape(shape)
    raise InputError(f"{path} has shape {arr.shape} but {out_path} has shape {shape}")
