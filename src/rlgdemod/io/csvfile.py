"""The one CSV parser: every CSV file the package reads (counts, a pickoff column, a demodulated
output, a truth) goes through :func:`csv_data_rows`, so that all of them see the same rows.

The separator and decimal mark are the file's own (:mod:`rlgdemod.io.dialect`: a ``;``-separated
export with decimal commas reads as a ``,``-separated one), found once when the file is opened;
fields come out with a decimal point.

Rows: blank lines, rows of empty fields and ``#`` comment lines are skipped wherever they are;
comments ``# fs=8000 counter_bits=16`` give ``key=value`` pairs (:func:`csv_comment_values`).
Samples stream through :func:`csv_block` a block at a time (counts, pickoff); a small table of
floats is read whole by :func:`read_csv_table` (a demodulated output, a truth). UTF-8, with or
without a byte-order mark.
"""

from __future__ import annotations

import csv
import itertools
import math
import re
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.checks import counter_bits_value, float_array
from rlgdemod.io.dialect import DECIMAL_COMMA, CsvDialect, sniff_file
from rlgdemod.io.samplerate import time_column_kind

__all__ = ["csv_data_rows", "csv_block", "csv_comment_values", "signal_columns", "CsvLayout",
           "csv_columns", "comment_number", "comment_float", "read_csv_table", "csv_column",
           "csv_axes", "csv_signal", "unread_columns_warning"]


def _parse_number(text: str):
    """An integer exactly (int), else a float; ValueError for anything else."""
    try:
        return int(text)
    except ValueError:
        return float(text)


def _is_comment(text: str) -> bool:
    c = text[:1]
    return c == "#" or (c in " \t" and text.lstrip()[:1] == "#")


def _is_blank(row: list) -> bool:
    return not row or (not row[0].strip() and all(not c.strip() for c in row))


class CsvRows:
    """The data rows of a CSV file, as :func:`csv_data_rows` gives them; also the raw lines of the
    next rows, for :func:`csv_block`'s fast path (a C parser on whole blocks).

    Iterating gives ``(line number, fields)``; :meth:`take_lines` hands over up to ``m`` further
    raw lines instead (comment lines dropped, numbered), from the same place in the file, so the
    two ways can alternate. csv.reader reads a line only when it needs one, so between two rows no
    line waits inside it.
    """

    def __init__(self, fh, skip_header: bool = False, comments: list | None = None,
                 dialect: CsvDialect | None = None):
        self._fh = fh
        self.dialect = dialect if dialect is not None else sniff_file(fh)
        self._comments = comments
        self._header_left = skip_header
        self._number = 0       # lines of the file read so far
        self._where = [0]      # the line the last row ended on
        self._reader = _csv_rows(fh, self._lines(), self._where, self.dialect)

    def _lines(self):  # comments go before the CSV parser: a quote in one cannot swallow data lines
        for text in self._fh:
            self._number += 1
            if _is_comment(text):
                if self._comments is not None:
                    self._comments.append(text.strip())
                continue
            self._where[0] = self._number
            yield text

    def __iter__(self):
        return self

    def __next__(self) -> tuple[int, list]:
        while True:
            row = next(self._reader)  # StopIteration at the end: the iterator's end
            if _is_blank(row):
                continue
            if self._header_left:
                self._header_left = False
                continue
            return self._where[0], row

    def skip_header(self) -> None:
        """Consume the header row now, if it is still ahead (before :meth:`take_lines`)."""
        while self._header_left:
            row = next(self._reader, None)
            if row is None:
                return
            if not _is_blank(row):
                self._header_left = False

    def take_lines(self, m: int) -> tuple[int, list[str]]:
        """Up to ``m`` raw lines that are not comments (blank ones included), and the number of
        the first; fewer only at the end of the file."""
        self.skip_header()
        while True:
            first = self._number + 1
            lines = list(itertools.islice(self._fh, m))
            self._number += len(lines)
            if not lines or "#" not in "".join(lines) or not any(_is_comment(t) for t in lines):
                return first, lines
            kept, number = [], first
            for t in lines:  # the rare file with comments inside a block: keep their order
                if _is_comment(t):
                    if self._comments is not None:
                        self._comments.append(t.strip())
                else:
                    kept.append((number, t))
                number += 1
            if kept:  # (only comments: read on, an empty list means the end of the file)
                return first, kept

    def count_rest(self) -> int:
        """The number of data rows left (the file read to its end, comments collected): as many
        as iterating would give, counted a block of lines at a time."""
        n = 0
        while True:
            first, lines = self.take_lines(FAST_ROWS)
            if not lines:
                return n
            texts = [t for _, t in lines] if isinstance(lines[0], tuple) else lines
            if '"' in "".join(texts):  # quoted fields: the CSV parser decides what a row is
                n += sum(1 for _ in self.rows_of(first, lines))
            else:  # a row is blank when its fields are all whitespace
                sep = self.dialect.delimiter
                n += sum(1 for t in texts if t.replace(sep, "").strip())

    def rows_of(self, first: int, lines: list) -> Iterator[tuple[int, list]]:
        """The data rows of lines :meth:`take_lines` gave, numbered as iterating would have."""
        numbered = lines if lines and isinstance(lines[0], tuple) else \
            [(first + i, t) for i, t in enumerate(lines)]
        where = [0]

        def feed():
            for number, t in numbered:
                where[0] = number
                yield t

        for row in _csv_rows(self._fh, feed(), where, self.dialect):
            if not _is_blank(row):
                yield where[0], row


def csv_data_rows(fh, skip_header: bool = False, comments: list | None = None,
                  dialect: CsvDialect | None = None) -> CsvRows:
    """(line number, fields) of each row of a CSV file that holds data, in order.

    Blank lines, rows of empty fields and comment lines (``#`` first) are skipped wherever they are;
    each comment line's text goes into ``comments`` when given. ``skip_header``: the first row left
    is the header, skipped too. Every CSV reader here takes rows from this one function, so that
    they all see the same rows (the counts and a pickoff column are read in step). ``dialect``:
    the separator and decimal mark, by default sniffed from the file (:mod:`rlgdemod.io.dialect`);
    a decimal comma comes out as a point.
    """
    return CsvRows(fh, skip_header=skip_header, comments=comments, dialect=dialect)


#: Rows parsed by the C parser at a time (numpy.loadtxt), at most: a block's raw lines are held
#: as Python strings while it parses them (some 60 bytes a row: 1 MB).
FAST_ROWS = 1 << 14


def _csv_rows(fh, lines, where, dialect: CsvDialect):
    """csv.reader's rows (decimal commas made points), its csv.Error (a field over 131 072
    characters, a NUL byte) an InputError naming the file and the line."""
    # space-separated: a run of spaces (aligned columns) is one separator
    reader = csv.reader(lines, delimiter=dialect.delimiter,
                        skipinitialspace=dialect.delimiter == " ")
    comma = dialect.decimal == ","

    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as e:
            what = (f"a field longer than {csv.field_size_limit()} characters"
                    if "field larger" in str(e) else f"not a CSV row ({e})")
            raise InputError(f"{getattr(fh, 'name', 'the CSV file')}: line {where[0]}: "
                             f"{what}") from None
        # only numbers: a header name or a text field keeps its commas
        yield [c.replace(",", ".") if "," in c and DECIMAL_COMMA.match(c) else c
               for c in row] if comma else row


def csv_block(path, rows, n: int, cols: list, labels: list, *,
              finite_floats: str | None = None, first_sample: int = 0) -> np.ndarray:
    """Up to ``n`` rows of ``rows`` (the ``(line, fields)`` pairs of :func:`csv_data_rows`), the
    fields at ``cols`` of each, as an array of shape (rows read, len(cols)); fewer than ``n`` only
    at the end of the file. Every CSV reader of samples here parses through it.

    Fast path: the rows of a :class:`CsvRows` are parsed a sub-block at a time by numpy.loadtxt
    (NumPy's C parser, numpy being a dependency already: integers exact as int64, floats as
    Python reads them), when every value of the sub-block is a plain integer (a float block:
    finite numbers). Anything else in a sub-block (a fraction in the counts, a bad field, a
    missing column, a non-finite pickoff, rows of empty fields) sends that sub-block through the
    row-by-row parser below, which gives today's results and messages (the line and field named).

    Row by row, the rows go straight into a NumPy buffer (8 bytes a value; Python lists took ~170
    bytes a row, 2 GB for demod's 2^23-row first chunk), grown as rows come so a short file does
    not allocate ``n``. Integer text stays exact (int64) and the first fraction or non-finite
    value turns the block to float64, for the caller to name (counts). With ``finite_floats``
    (what the values are, for messages: "the pickoff") the block is float64 and a non-finite value
    is an error here, naming its line and sample (counted from ``first_sample``), so that the
    first problem in the file is the one reported. ``labels`` name the columns in messages
    ("column 'counts'").
    """
    if not isinstance(rows, CsvRows):
        return _rows_block(path, rows, n, cols, labels, finite_floats, first_sample)
    dtype = np.float64 if finite_floats else np.int64
    parts, k = [], 0
    while k < n:
        first, lines = rows.take_lines(min(n - k, FAST_ROWS))
        if not lines:
            break
        part = _fast_parse(lines, cols, dtype, finite_floats, rows.dialect)
        if part is None or part.shape[0] > n - k:
            part = _rows_block(path, rows.rows_of(first, lines), len(lines), cols, labels,
                               finite_floats, first_sample + k)
        if part.dtype != dtype:  # a fraction in the counts: the whole block is float64
            dtype = np.float64
            parts = [p.astype(np.float64) for p in parts]
        parts.append(part)
        k += part.shape[0]
    if not parts:
        return np.empty((0, len(cols)), dtype)
    return parts[0] if len(parts) == 1 else np.concatenate(parts)


_BEYOND_LATIN1 = re.compile("[^\x00-\xff]")
_OTHER_BLANK = re.compile(r"[^\S \r\n]")  # whitespace (str.isspace) but a space or a line end
_ASCII_OTHER_BLANKS = "\t\x0b\x0c\x1c\x1d\x1e\x1f"  # its ASCII ones (str.find is quicker)
_COMMA_NO_DIGIT = re.compile(r",(?![0-9])")


def _fast_parse(lines: list, cols: list, dtype, finite_floats,
                dialect: CsvDialect) -> np.ndarray | None:
    """The lines parsed by numpy.loadtxt, or None where it would differ from the row parser."""
    if isinstance(lines[0], tuple):
        lines = [t for _, t in lines]
    # what csv.reader refuses (a NUL byte, a field over its limit), even in a column not read,
    # goes to the row parser, which names it
    text = "".join(lines)
    if "\x00" in text or max(map(len, lines)) > csv.field_size_limit():
        return None
    # numpy's integer parser tests each character with C's isdigit(), which glibc looks up in a
    # table of 384 entries: a code point above U+00FF reads up to 2 MB past it, a segfault where
    # that is unmapped (tests/io/numpy_loadtxt_crash_repro.py; numpy PR #31586). Its float
    # parser stops at the first non-ASCII character before any lookup.
    if dtype is not np.float64 and not text.isascii() and _BEYOND_LATIN1.search(text):
        return None
    # space-separated: loadtxt splits at any whitespace (a tab, a no-break space), csv.reader at
    # spaces only; such a line is the row parser's, which names it
    if dialect.delimiter == " " and (any(c in text for c in _ASCII_OTHER_BLANKS) or (
            not text.isascii() and _OTHER_BLANK.search(text))):
        return None
    if dialect.decimal == ",":
        # a comma with no digit after it ("65,") is not a decimal comma to the row parser
        if _COMMA_NO_DIGIT.search(text):
            return None
        lines = [t.replace(",", ".") for t in lines]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": blank lines only
            sep = None if dialect.delimiter == " " else dialect.delimiter  # None: any blanks
            a = np.loadtxt(lines, delimiter=sep, usecols=cols, dtype=dtype, ndmin=2,
                           quotechar='"', comments=None, encoding=None)
    except (ValueError, OverflowError, IndexError, TypeError):
        return None
    if finite_floats and not np.isfinite(a).all():
        return None
    return a


def _rows_block(path, rows, n: int, cols: list, labels: list, finite_floats, first_sample: int):
    """csv_block row by row (the slow path: exact results and messages for any input)."""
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


# A key starts only where a word starts (the look-behind): tried at every letter of a long word, the
# key's \w* ran to the word's end each time, quadratic in the line (a 500 kB comment never ended).
_COMMENT_PAIR = re.compile(r"(?<!\w)([A-Za-z_]\w*)\s*=\s*([^\s,;]+)")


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
class CsvLayout:
    """What :func:`csv_columns` found: the columns read, the header, the rows, the comments."""

    names: list          # the columns read: header names, or "0", "1"... without a header
    indices: list        # their 0-based positions
    labels: list         # how messages name them: "column 'counts'", "column 2"...
    has_header: bool
    n_rows: int          # data rows
    n_fields: int        # columns in the first row
    meta: dict           # key=value pairs of the comment lines
    dialect: CsvDialect = CsvDialect()  # the separator and decimal mark found
    header: tuple = ()   # every column's name (a header's; "0", "1"... without one)


def csv_columns(path: Path, column, default_stem: str | None = "counts") -> CsvLayout:
    """Find the header, the columns ``column`` picks and the number of data rows of a CSV.

    Without ``column``: the ``default_stem`` column (``counts``), or one per axis (``counts_0``...
    or ``counts_x``...), when the header has them; else the first column that is not a time or
    sample number (``time_s``, ``sample``...), which messages then say was taken by default.
    """
    comments: list = []
    with open(path, newline="", encoding="utf-8-sig") as fh:
        rows = csv_data_rows(fh, comments=comments)
        first = next(rows, (0, None))[1]
        if first is None:
            raise InputError(f"{path}: the record is empty")
        n_data = rows.count_rest()
        dialect = rows.dialect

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
    # by default not a time or sample-number column: those give the rate (io.samplerate)
    untimed = [j for j, n in enumerate(names) if not has_header or time_column_kind(n) is None]
    idx, labels = [], []
    for w in wanted:
        if w is None:
            i = untimed[0] if untimed else 0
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
        first = "the first" if i == 0 else "the first that is not a time"
        labels.append(label(i) + (f" ({first}; choose one with --column)"
                                  if w is None and len(names) > 1 else ""))
    return CsvLayout([names[i] for i in idx], idx, labels, has_header, n_data, len(names),
                     csv_comment_values(comments), dialect, tuple(names))


#: Columns beside the counts that are never a gyro's counts (what rlgdemod simulate and the
#: peers' references write): :func:`unread_columns_warning` does not name them.
NOT_GYRO_COLUMNS = {"truth", "dither", "pickoff", "sensed", "lock_error", "rejected"}


def unread_columns_warning(path, lay: CsvLayout, column, time_column=None) -> list[str]:
    """A warning (in a list; none: empty) naming the columns of a CSV that may be other gyros'
    counts, left unread because the counts column was taken by default (``column`` None, no
    ``counts`` stem: the first that is not a time): every other one but times, sample numbers,
    ``time_column`` and :data:`NOT_GYRO_COLUMNS`. A block's ``x, y, z`` would otherwise be read
    as one gyro without a word."""
    if column is not None or len(lay.names) != 1 or (
            lay.has_header and signal_columns(list(lay.header), "counts") is not None):
        return []
    others = [n for n in lay.header if n not in lay.names and n != time_column
              and (not lay.has_header or (time_column_kind(n) is None
                                          and n.lower() not in NOT_GYRO_COLUMNS))]
    if not others:
        return []
    label = repr if lay.has_header else str
    many = len(others) > 1
    return [f"{path}: read column {label(lay.names[0])} as the counts of one gyro; "
            f"column{'s' if many else ''} {', '.join(label(n) for n in others)} beside it "
            f"{'are' if many else 'is'} not read (--column {','.join([lay.names[0], *others])} "
            f"to take each as a gyro, or one of them alone)"]


def comment_number(path, meta: dict, key: str, kind):
    if key not in meta:
        return None
    if key == "counter_bits":  # the rule of every stored counter width (an .npz's too)
        return counter_bits_value(meta[key], f"{path}: comment 'counter_bits={meta[key]}'")
    try:
        value = kind(meta[key])
        if not math.isfinite(value) or value <= 0:
            raise ValueError
    except ValueError:
        raise InputError(f"{path}: comment '{key}={meta[key]}' is not a positive number") from None
    return value


def read_csv_table(path: Path, need_header: bool = True
              ) -> tuple[list[str] | None, np.ndarray, dict[str, str]]:
    """Header names (None for a headerless file), data (rows, columns) and the ``key=value`` pairs
    of the comment lines of a CSV file.

    Rows and comments come from :func:`csv_data_rows` and :func:`csv_comment_values`, as ``rlgdemod demod`` reads them: comments anywhere,
    ``fs = 8000; counter_bits = 16`` too, the first line giving a key wins. ``need_header``: a
    file without a header row (its first row all numbers) is an error.
    """
    comments: list = []
    rows: list = []
    lines: list = []
    try:
        # utf-8-sig: a byte-order mark (Excel's "CSV UTF-8") is not part of the first name
        with open(path, newline="", encoding="utf-8-sig") as fh:
            for line, row in csv_data_rows(fh, comments=comments):
                rows.append(row)
                lines.append(line)
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read ({exc})") from None
    meta = csv_comment_values(comments)
    if not rows:
        raise InputError(f"{path}: no header row" if need_header else f"{path}: no data rows")

    def numeric(text: str) -> bool:
        try:
            float(text)
        except ValueError:
            return False
        return True

    first = [c.strip() for c in rows[0]]
    header = None if all(numeric(c) for c in first) else first
    if header is None and need_header:
        raise InputError(f"{path}: the first row must be a header of column names, "
                         f"got '{','.join(first)}'")
    body, body_lines = (rows[1:], lines[1:]) if header is not None else (rows, lines)
    if not body:
        raise InputError(f"{path}: no data rows after the header")
    width = len(first)
    for line, row in zip(body_lines, body):
        if len(row) != width:
            raise InputError(f"{path}: line {line}: {len(row)} data columns but "
                             + (f"{width} header names" if header is not None
                                else f"{width} in the first row"))
    try:
        data = np.array(body, dtype=np.float64)
    except ValueError:
        for line, row in zip(body_lines, body):
            for j, text in enumerate(row):
                if not numeric(text.strip()):
                    raise InputError(f"{path}: line {line}, column {j + 1}: bad number "
                                     f"{text.strip()!r}") from None
        raise InputError(f"{path}: bad number in the data") from None
    return header, data.reshape(len(body), width), meta


def csv_column(path: Path, header: list[str], data: np.ndarray, name: str, *,
               finite: bool = True) -> np.ndarray:
    """Column ``name`` of a :func:`read_csv_table` table, float64 (finite unless not ``finite``)."""
    if name not in header:
        raise InputError(f"{path}: no column '{name}' (header: {','.join(header)})")
    return float_array(path, f"column '{name}'", data[:, header.index(name)], finite=finite)


def csv_axes(header: list[str], stem: str) -> int:
    """0 for a plain ``stem`` column, else the number of columns ``stem_0``, ``stem_1``, ..."""
    if stem in header:
        return 0
    m = 0
    while f"{stem}_{m}" in header:
        m += 1
    return m


def csv_signal(path: Path, header, data, stem: str, n_axes: int, *,
               finite: bool = True) -> np.ndarray:
    """Column ``stem`` (``n_axes`` 0), else columns ``stem_0 .. stem_{n_axes - 1}`` stacked."""
    if n_axes == 0:
        return csv_column(path, header, data, stem, finite=finite)
    return np.column_stack([csv_column(path, header, data, f"{stem}_{j}", finite=finite)
                            for j in range(n_axes)])


def comment_float(path: Path, meta: dict, names: tuple[str, ...]) -> float | None:
    for name in names:
        if name in meta:
            try:
                return float(meta[name])
            except ValueError:
                raise InputError(f"{path}: comment '{name}={meta[name]}' is not a number") from None
    return None
