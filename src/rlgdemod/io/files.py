"""Reading counter recordings and writing demodulated output, in bounded memory.

Inputs (by extension, or ``fmt=``):

* ``.npy``: a 1-D (samples) or 2-D (samples x axes) array of counts; memory-mapped. ``column``
  picks axes (columns) by 0-based index, as for the ``.npz`` array.
* ``.npz``: as written by ``rlgdemod simulate``: array ``counts`` (and ``fs``, ``counter_bits``;
  :func:`npz_metadata` reads these and the rest of its extras).
* In both, integers narrower than 64 bits (``int16``, ``uint32``...) are a wrapping counter's
  readings: unwrapped modulo their width (unless ``counter_bits`` says otherwise).
* ``.csv``: one column of counts chosen by name or 0-based index, or several (comma-separated
  names or indices) for several axes; by default the header's ``counts`` column, or one per axis
  ``counts_0, counts_1...`` (``counts_x, counts_y...``: what ``rlgdemod simulate`` writes), else the
  first column. An optional header line; blank lines and ``#`` comment lines are skipped anywhere,
  and a comment ``# fs=8000 counter_bits=16`` gives the sample rate and counter width (as an
  ``.npz`` does). UTF-8, with or without a byte-order mark.
* raw little-endian counter dumps, ``fmt`` ``int16``, ``int32`` or ``int64`` (extensions ``.i16``,
  ``.i32``, ``.i64``): the counter's readings, unwrapped modulo their width.

Outputs by extension: ``.npz`` (arrays ``zero_lag``, ``fir``, ``stripped``, ``gains``, ``counts``
and ``fs``, ``delay``, ``method``, ``settings`` (JSON text)) or ``.csv`` (columns ``zero_lag``, ``fir``,
``stripped``, ``w1``, ``w2``, with ``_0``, ``_1``... per axis for several axes, under a
``# fs=... delay=... method=...`` comment line and a header).

Examples
--------
>>> import numpy as np, tempfile, os
>>> from rlgdemod.io.files import open_counts
>>> path = os.path.join(tempfile.mkdtemp(), "rec.i16")
>>> np.array([32766, 32767, -32768], dtype="<i2").tofile(path)
>>> src = open_counts(path)
>>> src.n_samples, np.concatenate(list(src.chunks(2))).tolist()
(3, [32766, 32767, 32768])
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import shutil
import tempfile
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.core.counter import CounterUnwrapper, as_counts, check_layout
from rlgdemod.errors import InputError

RAW_FORMATS = {"int16": "<i2", "int32": "<i4", "int64": "<i8"}
_RAW_EXT = {".i16": "int16", ".i32": "int32", ".i64": "int64"}
INPUT_FORMATS = ("npy", "npz", "csv", *RAW_FORMATS)


@dataclass
class CountSource:
    """A recording opened for reading in chunks (see :func:`open_counts`).

    Attributes
    ----------
    path : Path
    fmt : str
        One of ``npy``, ``npz``, ``csv``, ``int16``, ``int32``, ``int64``.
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
    """

    path: Path
    fmt: str
    n_samples: int
    n_axes: int
    counter_bits: int | None = None
    fs: float | None = None
    columns: list = field(default_factory=list)
    counter_bits_from: str | None = None
    _array: np.ndarray | None = None
    _csv_cols: list | None = None
    _csv_has_header: bool = False
    _axes: list | None = None        # the array's columns read (--column), None: all
    _axis_names: list | None = None  # how messages name each axis read (None: axis 0, axis 1...)
    _csv_labels: list | None = None  # how messages name each CSV column read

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
        for start, raw in it:
            counts = as_counts(raw, where=self.where, first_sample=start,
                               axis_names=self._axis_names)
            yield unwrap.process(counts) if unwrap is not None else counts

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
            yield start, block
            start += size

    def _csv_chunks(self, sizes):
        with open(self.path, newline="", encoding="utf-8-sig") as fh:
            rows = csv_data_rows(fh, skip_header=self._csv_has_header)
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


def _parse_number(text: str):
    """An integer exactly (int), else a float; ValueError for anything else."""
    try:
        return int(text)
    except ValueError:
        return float(text)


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
    if ext in (".npy", ".npz", ".csv"):
        return ext[1:]
    if ext in _RAW_EXT:
        return _RAW_EXT[ext]
    raise InputError(f"{path}: cannot tell the format from the extension {ext!r}; give --format "
                     f"({', '.join(INPUT_FORMATS)})")


def csv_data_rows(fh, skip_header: bool = False, comments: list | None = None):
    """(line number, fields) of each row of a CSV file that holds data, in order.

    Blank lines, rows of empty fields and comment lines (``#`` first) are skipped wherever they are;
    each comment line's text goes into ``comments`` when given. ``skip_header``: the first row left
    is the header, skipped too. Every CSV reader here takes rows from this one function, so that
    they all see the same rows (the counts and a pickoff column are read in step).
    """
    where = [0]

    def lines():  # comments go before the CSV parser: a quote in one cannot swallow data lines
        number = 0
        for text in fh:
            number += 1
            c = text[:1]
            if c == "#" or (c in " \t" and text.lstrip()[:1] == "#"):
                if comments is not None:
                    comments.append(text.strip())
                continue
            where[0] = number
            yield text

    header_left = skip_header
    for row in csv.reader(lines()):
        if not row or (not row[0].strip() and all(not c.strip() for c in row)):
            continue  # blank
        if header_left:
            header_left = False
            continue
        yield where[0], row


def csv_block(path, rows, n: int, cols: list, labels: list, *,
              finite_floats: str | None = None, first_sample: int = 0) -> np.ndarray:
    """Up to ``n`` rows of ``rows`` (the ``(line, fields)`` pairs of :func:`csv_data_rows`), the
    fields at ``cols`` of each, as an array of shape (rows read, len(cols)); fewer than ``n`` only
    at the end of the file. Every CSV reader of samples here parses through it.

    The rows go straight into a NumPy buffer (8 bytes a value; Python lists took ~170 bytes a row,
    2 GB for demod's 2^23-row first chunk), grown as rows come so a short file does not allocate
    ``n``. Integer text stays exact (int64) and the first fraction or non-finite value turns the
    block to float64, for the caller to name (counts). With ``finite_floats`` (what the values are,
    for messages: "the pickoff") the block is float64 and a non-finite value is an error here,
    naming its line and sample (counted from ``first_sample``), so that the first problem in the
    file is the one reported. ``labels`` name the columns in messages ("column 'counts'").
    """
    m = len(cols)
    buf = np.empty((min(n, 1 << 16), m), np.float64 if finite_floats else np.int64)
    k = 0
    while k < n:
        item = next(rows, None)
        if item is None:
            break
        line, row = item
        if k == buf.shape[0]:
            buf = np.concatenate([buf, np.empty((min(n, 2 * k) - k, m), buf.dtype)])
        for j, (label, idx) in enumerate(zip(labels, cols)):
            if idx >= len(row):
                raise InputError(f"{path}: line {line} has no {label} ({len(row)} fields)")
            text = row[idx].strip()
            try:
                v = float(text) if finite_floats else _parse_number(text)
            except ValueError:
                note = f" ({finite_floats})" if finite_floats else ""
                raise InputError(f"{path}: line {line}, {label}: {text!r} is not a number"
                                 f"{note}") from None
            if finite_floats:
                if not math.isfinite(v):
                    raise InputError(f"{path}: line {line}, {label}, sample {first_sample + k} is "
                                     f"{v} ({finite_floats} must be finite)")
            elif type(v) is not int and buf.dtype == np.int64:
                buf = buf.astype(np.float64)
            try:
                buf[k, j] = v
            except OverflowError:
                raise InputError(f"{path}: line {line}, {label}: {text} is beyond the int64 "
                                 f"range") from None
        k += 1
    return buf[:k]


_COMMENT_PAIR = re.compile(r"([A-Za-z_]\w*)\s*=\s*([^\s,;]+)")


def csv_comment_values(comments: list) -> dict:
    """``key=value`` pairs of comment lines such as ``# fs=8000 counter_bits=16`` (``fs = 8000``
    too; other words ignored); the first line that gives a key wins.

    >>> csv_comment_values(["# recorded 2024, fs = 8000; counter_bits=16", "# fs=4000"])
    {'fs': '8000', 'counter_bits': '16'}
    """
    out: dict = {}
    for text in comments:
        for key, value in _COMMENT_PAIR.findall(text.lstrip("#")):
            out.setdefault(key, value)
    return out


def signal_columns(header: list, stem: str) -> list | None:
    """``[stem]``, or the per-axis columns ``stem_0, stem_1...`` or ``stem_x, stem_y...`` (as
    ``rlgdemod simulate`` writes them), or None."""
    if stem in header:
        return [stem]
    for suffixes in ([str(j) for j in range(len(header))], ["x", "y", "z"]):
        cols = []
        for suffix in suffixes:
            if f"{stem}_{suffix}" not in header:
                break
            cols.append(f"{stem}_{suffix}")
        if cols:
            return cols
    return None


@dataclass
class _CsvLayout:
    """What :func:`_csv_columns` found: the columns read, the header, the rows, the comments."""

    names: list          # the columns read: header names, or "0", "1"... without a header
    indices: list        # their 0-based positions
    labels: list         # how messages name them: "column 'counts'", "column 2"...
    has_header: bool
    n_rows: int          # data rows
    n_fields: int        # columns in the first row
    meta: dict           # key=value pairs of the comment lines


def _csv_columns(path: Path, column, default_stem: str | None = "counts") -> _CsvLayout:
    """Find the header, the columns ``column`` picks and the number of data rows of a CSV.

    Without ``column``: the ``default_stem`` column (``counts``), or one per axis (``counts_0``...
    or ``counts_x``...), when the header has them; else the first column, which messages then say
    was taken by default.
    """
    comments: list = []
    with open(path, newline="", encoding="utf-8-sig") as fh:
        rows = csv_data_rows(fh, comments=comments)
        first = next(rows, (0, None))[1]
        if first is None:
            raise InputError(f"{path}: the record is empty")
        n_data = sum(1 for _ in rows)

    def numeric(c: str) -> bool:
        try:
            float(c)
            return True
        except ValueError:
            return False

    # Empty fields (a trailing comma) say nothing: a row of numbers and blanks is data, not a
    # header, or its first sample would be dropped.
    has_header = not all(numeric(c.strip()) for c in first if c.strip())
    names = [c.strip() for c in first] if has_header else [str(i) for i in range(len(first))]
    if not has_header:
        n_data += 1

    def label(i: int) -> str:
        return f"column {names[i]!r}" if has_header else f"column {i}"

    by_default = column is None
    if by_default:
        named = signal_columns(names, default_stem) if has_header and default_stem else None
        wanted = named if named is not None else [None]
    else:
        wanted = [c.strip() for c in str(column).split(",")]
    idx, labels = [], []
    for w in wanted:
        if w is None:
            i = 0
        elif w in names:
            i = names.index(w)
        elif w.lstrip("-").isdigit():
            i = int(w)
            if not 0 <= i < len(names):
                raise InputError(f"{path}: no column {i}; the file has {len(names)} columns "
                                 f"({', '.join(names)})")
        else:
            raise InputError(f"{path}: no column named {w!r}; columns: {', '.join(names)}")
        idx.append(i)
        labels.append(label(i) + (" (the first; choose one with --column)"
                                  if w is None and len(names) > 1 else ""))
    return _CsvLayout([names[i] for i in idx], idx, labels, has_header, n_data, len(names),
                      csv_comment_values(comments))


def _comment_number(path, meta: dict, key: str, kind):
    if key not in meta:
        return None
    try:
        value = kind(meta[key])
        if not math.isfinite(value) or value <= 0:
            raise ValueError
    except ValueError:
        raise InputError(f"{path}: comment '{key}={meta[key]}' is not a positive number") from None
    return value


def open_counts(path, fmt: str | None = None, column=None,
                counter_bits: int | None = None) -> CountSource:
    """Open a recording of counter samples for chunked reading.

    Parameters
    ----------
    path : str or Path
    fmt : str, optional
        ``npy``, ``npz``, ``csv``, ``int16``, ``int32`` or ``int64``; by default from the extension.
    column : str or int, optional
        CSV column(s) by name or 0-based index, comma-separated for several axes (default:
        ``counts``, or ``counts_0``... / ``counts_x``... per axis, else the first column); for
        ``.npy`` and ``.npz``, the array's columns (axes) by 0-based index (default: all).
    counter_bits : int, optional
        The counts wrap at this width and are unwrapped. ``.npz`` files from ``rlgdemod simulate``
        carry their own (its CSV files in a ``# counter_bits=`` comment); raw dumps and integer
        arrays narrower than 64 bits (``int8`` to ``int32``, ``uint8`` to ``uint32``), a wrapping
        counter's readings, default to their samples' width.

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
    try:
        if fmt in RAW_FORMATS:
            if column is not None:
                raise InputError(f"{path}: column {str(column)!r}: a raw {fmt} dump is one axis, "
                                 f"without columns; --column is for .csv, .npy and .npz inputs")
            dtype = np.dtype(RAW_FORMATS[fmt])
            size = path.stat().st_size
            if size % dtype.itemsize:
                raise InputError(f"{path}: truncated {fmt} file: {size} bytes is not a whole number "
                                 f"of {dtype.itemsize}-byte samples (last sample cut short)")
            n = size // dtype.itemsize
            if n == 0:
                raise InputError(f"{path}: the record is empty")
            arr = np.memmap(path, dtype=dtype, mode="r", shape=(n,))
            bits, why = _counter_width(path, dtype, counter_bits)
            return CountSource(path, fmt, n, 1, bits, None, [fmt], _array=arr,
                               counter_bits_from=why)
        if fmt == "npy":
            try:
                arr = np.load(path, mmap_mode="r", allow_pickle=False)
            except ValueError as e:
                raise InputError(f"{path}: not a readable .npy array ({e})") from None
            bits, why = _counter_width(path, arr.dtype, counter_bits)
            return _array_source(path, fmt, arr, bits, None, ["counts"], why, column)
        if fmt == "npz":
            try:
                z = np.load(path, allow_pickle=False)
            except (ValueError, zipfile.BadZipFile) as e:
                raise InputError(f"{path}: not a readable .npz archive ({e})") from None
            if not isinstance(z, np.lib.npyio.NpzFile):  # a .npy under another name: one array
                raise InputError(f"{path}: not a .npz archive (it holds a single array; give "
                                 f"--format npy)")
            if "counts" not in z.files:
                raise InputError(f"{path}: no array 'counts' (arrays: {', '.join(z.files)})")
            meta = _read_npz_metadata(z, path, read_truth=False)
            try:
                counts = z["counts"]
            except ValueError as e:  # e.g. an object array, which needs pickle
                raise InputError(f"{path}: array 'counts' is not numeric ({e})") from None
            bits, why = _counter_width(path, counts.dtype, counter_bits, stored=meta.counter_bits)
            return _array_source(path, fmt, counts, bits, meta.fs, ["counts"], why, column)
        if counter_bits is not None:
            _check_bits(counter_bits, path)
        lay = _csv_columns(path, column)
        if lay.n_rows == 0:
            raise InputError(f"{path}: the record is empty (a header and no samples)")
        # rlgdemod simulate's "# fs=8000 counter_bits=16" comment, as an .npz carries fs and
        # counter_bits
        fs = _comment_number(path, lay.meta, "fs", float)
        stored = _comment_number(path, lay.meta, "counter_bits", int)
        # text has no sample width of its own: only the flag or the comment gives one
        bits, why = _counter_width(path, np.dtype(np.float64), counter_bits, stored=stored)
        # messages name the column when the file has several
        names = lay.labels if lay.n_fields > 1 else None
        return CountSource(path, "csv", lay.n_rows, len(lay.names), bits, fs, lay.names,
                           counter_bits_from=why, _csv_cols=lay.indices,
                           _csv_has_header=lay.has_header, _axis_names=names,
                           _csv_labels=lay.labels)
    except PermissionError:
        raise InputError(f"{path}: permission denied") from None
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a recording") from None
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file (give --format for a raw dump)") from None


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
        if stored >= 64:
            return None, None
        bits, why = stored, "the file's counter_bits"
    elif width is not None and width < 64:
        bits, why = width, f"{dtype.name} samples"
    else:
        return None, None
    _check_bits(bits, path)
    if width is not None and bits > width:
        raise InputError(f"{path}: counter_bits {bits} is wider than the file's {width}-bit "
                         f"samples ({dtype.name}), which cannot hold such a counter")
    return int(bits), why


def _check_bits(bits, path) -> None:
    if isinstance(bits, bool) or not isinstance(bits, (int, np.integer)) or not 2 <= bits <= 64:
        raise InputError(f"{path}: counter_bits must be a whole number from 2 to 64, got {bits!r}")


def _npz_scalar(z, name: str, path, kind):
    try:
        a = np.asarray(z[name])
    except ValueError as e:  # e.g. an object array, which needs pickle
        raise InputError(f"{path}: '{name}' must be one number ({e})") from None
    try:
        if a.size != 1:
            raise ValueError
        v = kind(a.reshape(()).item())
    except (TypeError, ValueError):
        raise InputError(f"{path}: '{name}' must be one number, got {a.dtype} of shape "
                         f"{a.shape}") from None
    return v


@dataclass(frozen=True)
class NpzMetadata:
    """What a ``.npz`` written by ``rlgdemod simulate`` carries beside its counts (see
    :func:`npz_metadata`); each field is None when the file does not hold it.

    Attributes
    ----------
    fs : float or None
        Sample rate, Hz (scalar ``fs``).
    counter_bits : int or None
        Width of the counter the counts were read from, 2 to 64 (scalar ``counter_bits``; 64: the
        counts never wrap).
    pulse_arcsec : float or None
        Angle of one pulse, arcsec (``pulse_arcsec`` in the JSON text ``params_json``).
    truth : ndarray or None
        The true angle, pulses, float64 (array ``truth``); read only with ``read_truth=True``.
    """

    fs: float | None = None
    counter_bits: int | None = None
    pulse_arcsec: float | None = None
    # not compared: == on arrays is elementwise, not a bool
    truth: np.ndarray | None = field(default=None, repr=False, compare=False)


def npz_metadata(path, *, read_truth: bool = False) -> NpzMetadata:
    """Read the optional extras of a ``.npz`` from ``rlgdemod simulate``: ``fs``, ``counter_bits``,
    the pulse size from ``params_json`` and, with ``read_truth``, the array ``truth``.

    Any ``.npz`` can be read: what it does not hold is None. A ``params_json`` that is not JSON, or
    has no numeric ``pulse_arcsec``, gives ``pulse_arcsec=None`` (it only records the simulation's
    parameters); the other fields, when present, must be well formed.

    Raises
    ------
    InputError
        The file is missing or not a ``.npz`` archive; ``fs`` or ``counter_bits`` is not one number;
        ``counter_bits`` is not 2 to 64; ``truth`` is not numeric. The message names the file and
        the field.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from rlgdemod.io.files import npz_metadata
    >>> path = os.path.join(tempfile.mkdtemp(), "rec.npz")
    >>> np.savez(path, counts=np.arange(3), truth=np.array([0.0, 0.5, 1.0]), fs=np.float64(4000.0),
    ...          counter_bits=np.int64(16), params_json=np.array('{"pulse_arcsec": 0.466}'))
    >>> meta = npz_metadata(path, read_truth=True)
    >>> meta.fs, meta.counter_bits, meta.pulse_arcsec, meta.truth.tolist()
    (4000.0, 16, 0.466, [0.0, 0.5, 1.0])
    >>> np.savez(path, counts=np.arange(3))
    >>> npz_metadata(path)
    NpzMetadata(fs=None, counter_bits=None, pulse_arcsec=None)
    """
    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, not a .npz archive")
    try:
        z = np.load(path, allow_pickle=False)
    except PermissionError:
        raise InputError(f"{path}: permission denied") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
        raise InputError(f"{path}: not a readable .npz archive ({e})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):  # a .npy under another name: one array
        raise InputError(f"{path}: not a .npz archive (it holds a single array)")
    with z:
        return _read_npz_metadata(z, path, read_truth)


def _read_npz_metadata(z, path, read_truth: bool) -> NpzMetadata:
    """:func:`npz_metadata` of an archive already open (``np.load``'s NpzFile)."""
    fs = _npz_scalar(z, "fs", path, float) if "fs" in z.files else None
    counter_bits = None
    if "counter_bits" in z.files:
        counter_bits = _npz_scalar(z, "counter_bits", path, int)
        _check_bits(counter_bits, path)
    pulse_arcsec = None
    if "params_json" in z.files:
        try:
            value = json.loads(str(z["params_json"])).get("pulse_arcsec")
        except (ValueError, AttributeError):  # not JSON, or not a JSON object
            value = None
        pulse_arcsec = float(value) if isinstance(value, (int, float)) else None
    truth = None
    if read_truth and "truth" in z.files:
        try:
            truth = np.asarray(z["truth"], dtype=np.float64)
        except (ValueError, TypeError) as e:  # e.g. text, or an object array (needs pickle)
            raise InputError(f"{path}: array 'truth' is not numeric ({e})") from None
    return NpzMetadata(fs=fs, counter_bits=counter_bits, pulse_arcsec=pulse_arcsec, truth=truth)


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
    n_axes = width if axes is None else len(axes)
    check_layout((n, n_axes) if arr.ndim == 2 else (n,), str(path))
    names = None
    if axes is not None and arr.ndim == 2:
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


def _check_writable(path: Path) -> None:
    parent = path.resolve().parent
    if not parent.is_dir():
        raise InputError(f"{path}: cannot write: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise InputError(f"{path}: cannot write: permission denied")


class ResultWriter:
    """Write a demodulation result chunk by chunk to ``.npz`` or ``.csv`` (bounded memory).

    Use as a context manager; :meth:`write` takes a :class:`~rlgdemod.DemodResult` chunk and the
    counts it came from. ``input_counter_bits``: the width the reader unwrapped the counts from
    (:attr:`CountSource.counter_bits`), recorded in each axis's settings as ``input_counter_bits``;
    the ``counts`` stored are the unwrapped ones.
    """

    def __init__(self, path, n_samples: int, n_axes: int, *, fs: float, delay: int, method: str,
                 settings=None, input_path=None, input_counter_bits: int | None = None):
        self.path = Path(path)
        self.input_counter_bits = input_counter_bits
        self.kind = self.check_path(self.path, input_path)
        self.n, self.m = int(n_samples), int(n_axes)
        self.meta = {"fs": float(fs), "delay": int(delay), "method": method}
        self.set_settings(settings)
        self.pos = 0

    @staticmethod
    def check_path(path, input_path=None) -> str:
        """Check an output path before any work: ``.npz`` or ``.csv`` (returned, without the dot),
        its folder writable, not the input file. InputError naming the path otherwise."""
        path = Path(path)
        if input_path is not None and path.exists() and Path(input_path).exists() and \
                os.path.samefile(path, input_path):
            raise InputError(f"{path}: the output would overwrite the input; choose another file")
        ext = path.suffix.lower()
        if ext not in (".npz", ".csv"):
            raise InputError(f"{path}: output must be .npz or .csv, not {ext or 'no extension'!r}")
        _check_writable(path)
        return ext[1:]

    def __enter__(self):
        if self.kind == "csv":
            # Written beside the target and renamed at the end: a failed run leaves no half file
            # and never touches an existing one.
            self._partial = self.path.with_name(self.path.name + ".partial")
            self._fh = open(self._partial, "w", newline="")
            names = ["zero_lag", "fir", "stripped", "w1", "w2"]
            header = names if self.m == 1 else [f"{c}_{a}" for a in range(self.m) for c in names]
            # A comment line first, so that `rlgdemod evaluate` finds fs and the delay.
            # counter_bits: evaluate puts a separate truth on the wrapped counter's scale with it
            bits = (f" counter_bits={int(self.input_counter_bits)}"
                    if self.input_counter_bits is not None else "")
            self._fh.write(f"# fs={self.meta['fs']:.17g} delay={self.meta['delay']} "
                           f"method={self.meta['method']}{bits}\n")
            self._fh.write(",".join(header) + "\n")
        else:
            # Beside the output (its disk, not a possibly small /tmp), named for it, so that what
            # a SIGKILL leaves behind says whose it is.
            self._tmp = tempfile.TemporaryDirectory(dir=self.path.resolve().parent,
                                                    prefix=f".{self.path.name}.rlgdemod-tmp-")
            shape = (self.n,) if self.m == 1 else (self.n, self.m)
            gshape = shape + (2,)

            def mm(name, shp, dtype=np.float64):
                return np.lib.format.open_memmap(os.path.join(self._tmp.name, name + ".npy"),
                                                 mode="w+", dtype=dtype, shape=shp)

            self._arrays = {"zero_lag": mm("zero_lag", shape), "fir": mm("fir", shape),
                            "stripped": mm("stripped", shape), "gains": mm("gains", gshape),
                            "counts": mm("counts", shape, np.int64)}
        return self

    def set_settings(self, settings) -> None:
        """The settings stored with the output (``.npz``), when known only after processing."""
        settings = list(settings or [])
        if self.input_counter_bits is not None:
            settings = [{**s, "input_counter_bits": int(self.input_counter_bits)}
                        if isinstance(s, dict) else s for s in settings]
        self.meta["settings"] = json.dumps(settings, default=str)

    def write(self, result, counts: np.ndarray) -> None:
        k = len(result)
        if self.kind == "csv":
            m = self.m
            zl = result.zero_lag.reshape(k, m)
            fir = result.fir.reshape(k, m)
            st = result.stripped.reshape(k, m)
            g = result.gains.reshape(k, m, 2)
            block = np.stack([zl, fir, st, g[..., 0], g[..., 1]], axis=2).reshape(k, 5 * m)
            np.savetxt(self._fh, block, delimiter=",", fmt="%.17g")
        else:
            sl = slice(self.pos, self.pos + k)
            for name in ("zero_lag", "fir", "stripped", "gains"):
                self._arrays[name][sl] = getattr(result, name)
            self._arrays["counts"][sl] = counts
        self.pos += k

    def __exit__(self, exc_type, exc, tb):
        if self.kind == "csv":
            self._fh.close()
            if exc_type is None:
                os.replace(self._partial, self.path)
            else:
                self._partial.unlink(missing_ok=True)
            return False
        try:
            if exc_type is None:
                for a in self._arrays.values():
                    a.flush()
                tmp_out = self.path.with_name(self.path.name + ".partial")
                try:
                    # np.savez streams each memory-mapped array into the archive.
                    with open(tmp_out, "wb") as fh:
                        np.savez(fh, **self._arrays,
                                 **{k: np.asarray(v) for k, v in self.meta.items()})
                    os.replace(tmp_out, self.path)
                except BaseException:  # a full disk, an interrupt: no half-written archive left
                    tmp_out.unlink(missing_ok=True)
                    raise
        finally:
            self._arrays = {}
            try:
                self._tmp.cleanup()
            except BaseException:  # a SIGTERM inside the removal: finish it, then let it through
                shutil.rmtree(self._tmp.name, ignore_errors=True)
                raise
        return False


def load_result(path):
    """Read a ``.npz`` written by :class:`ResultWriter` back into a :class:`~rlgdemod.DemodResult`."""
    from rlgdemod.result import DemodResult

    path = Path(path)
    if not path.exists():
        raise InputError(f"{path}: no such file")
    z = np.load(path, allow_pickle=False)
    missing = [k for k in ("zero_lag", "fir", "stripped", "gains", "fs", "delay") if k not in z.files]
    if missing:
        raise InputError(f"{path}: missing array(s) {', '.join(missing)}")
    settings = json.loads(str(z["settings"])) if "settings" in z.files else []
    return DemodResult(zero_lag=z["zero_lag"], fir=z["fir"], stripped=z["stripped"],
                       gains=z["gains"], fs=float(z["fs"]), delay=int(z["delay"]),
                       method=str(z["method"]) if "method" in z.files else "kalman",
                       settings=settings)
