"""``rlgdemod evaluate``: print the quality metrics of a demodulated record.

The main command line (:mod:`rlgdemod.cli`) adds a sub-command with :func:`add_arguments` and calls
:func:`run`; every user error is an :class:`~rlgdemod.errors.InputError` naming the file, array or
column, which the main command line prints as one line (exit status 2).

Files read:

* OUTPUT ``.npz`` (as written by ``rlgdemod demod``): arrays ``zero_lag``, ``fir``, ``stripped``
  (pulses, ``(n,)`` or ``(n, axes)``), optional ``gains`` and ``counts``; scalars ``fs`` (Hz) and
  ``delay`` (samples) (also accepted: ``fs_hz``, ``delay_samples``); optional ``method`` and
  ``settings`` (a JSON string, list of per-axis dicts).
* OUTPUT ``.csv``: a header row with columns ``zero_lag,fir,stripped,w1,w2`` (one axis) or the same
  names with suffixes ``_0``, ``_1``, ... (several axes), optional ``counts`` / ``counts_0``...;
  optional ``# key=value`` comment lines give ``fs`` and ``delay`` (read as ``rlgdemod demod``
  reads comments: anywhere in the file, ``fs = 8000; counter_bits = 16`` too, the first line giving
  a key wins). ``--fs`` and ``--delay`` supply them otherwise.
* ``--truth`` / ``--counts``: ``.npy``, ``.npz`` (array ``truth`` / ``counts``) or ``.csv``; a CSV
  with a header must have the column ``truth`` / ``counts``, or one per axis ``truth_0``... or
  ``truth_x``... (a one-column file: that column); a CSV without a header gives its columns in
  order. ``--counts`` also takes a raw ``.i16`` / ``.i32`` / ``.i64`` dump. Counts of a wrapping
  counter are unwrapped first, as ``rlgdemod demod`` does: an ``.npz`` or a CSV (``# counter_bits=N``
  comment) with ``counter_bits`` < 64, an ``.npy`` of integers narrower than 64 bits, a raw dump.
* A truth (not wrapped) is shifted by whole counter turns onto the demodulated angles' scale; the
  counter width comes from OUTPUT's settings (``input_counter_bits`` or ``counter_bits``), else the
  truth's file (``counter_bits``), else ``--counts``. An OUTPUT ``.csv`` has no settings but its
  comment's ``counter_bits`` (written by demod since the input's width is known); else give
  ``--counts`` for a wrapped record.
"""

from __future__ import annotations

import argparse
import json
import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from rlgdemod.result import DemodResult
from rlgdemod.core.counter import CounterUnwrapper, truth_on_counter_scale
from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import evaluate, format_table
from rlgdemod.io.files import (_RAW_EXT, csv_comment_values, csv_data_rows, open_counts,
                         signal_columns)

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``evaluate`` arguments to ``parser``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The sub-command's parser.

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(prog="rlgdemod evaluate")
    >>> add_arguments(p)
    >>> a = p.parse_args(["out.npz", "--truth", "truth.npy", "--json"])
    >>> a.output, a.truth, a.fs, a.json, a.pulse_arcsec
    ('out.npz', 'truth.npy', None, True, 0.466)
    """
    parser.add_argument("output", metavar="OUTPUT",
                        help="demodulated record: .npz or .csv written by `rlgdemod demod`")
    parser.add_argument("--truth", metavar="FILE",
                        help="true angle, pulses: .npy, .npz (array 'truth') or .csv "
                             "(column 'truth', or truth_0... / truth_x... per axis)")
    parser.add_argument("--counts", metavar="FILE",
                        help="raw counter angle, pulses, for the residual dither, if OUTPUT has "
                             "none: .npy, .npz (array 'counts'), .csv (column 'counts') or a raw "
                             ".i16/.i32/.i64 dump")
    parser.add_argument("--fs", type=float, metavar="HZ",
                        help="sample rate, Hz (needed when OUTPUT does not say)")
    parser.add_argument("--delay", type=int, metavar="SAMPLES",
                        help="FIR group delay, samples (needed when OUTPUT does not say)")
    parser.add_argument("--settle-s", type=float, metavar="S",
                        help="initial span to skip, s (default max(0.25 s, 4 x delay / fs))")
    parser.add_argument("--dither-hz", type=float, metavar="HZ",
                        help="dither frequency, Hz (default: from the settings, else the "
                             "spectral peak)")
    parser.add_argument("--pulse-arcsec", type=float, default=0.466, metavar="ARCSEC",
                        help="angle of one pulse, arcsec (default 0.466)")
    parser.add_argument("--json", action="store_true",
                        help="print the metrics as JSON instead of a table")


# --------------------------------------------------------------------------------------------------
# readers


def _exists(path: Path) -> None:
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, expected a file")


def _open_npz(path: Path):
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise InputError(f"{path}: cannot read as .npz ({exc})") from None


def _npz_array(path: Path, data, name: str, required: bool = True) -> np.ndarray | None:
    if name not in data.files:
        if not required:
            return None
        raise InputError(f"{path}: no array '{name}' (has: {', '.join(data.files) or 'none'})")
    try:
        arr = data[name]
    except ValueError as exc:
        raise InputError(f"{path}: array '{name}' cannot be read ({exc})") from None
    return arr


def _numeric(path: Path, what: str, arr: np.ndarray) -> np.ndarray:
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


def _scalar(path: Path, data, names: tuple[str, ...]) -> float | None:
    for name in names:
        if name in data.files:
            arr = np.asarray(data[name])
            if arr.size != 1 or arr.dtype.kind not in "biuf":
                raise InputError(f"{path}: '{name}' must be one number, got shape {arr.shape} "
                                 f"dtype {arr.dtype}")
            value = float(arr.reshape(()))
            if not math.isfinite(value):
                raise InputError(f"{path}: '{name}' is {value}")
            return value
    return None


def _read_csv(path: Path, need_header: bool = True
              ) -> tuple[list[str] | None, np.ndarray, dict[str, str]]:
    """Header names (None for a headerless file), data (rows, columns) and the ``key=value`` pairs
    of the comment lines of a CSV file.

    Rows and comments come from :func:`rlgdemod.io.files.csv_data_rows` and
    :func:`rlgdemod.io.files.csv_comment_values`, as ``rlgdemod demod`` reads them: comments anywhere,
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


def _csv_column(path: Path, header: list[str], data: np.ndarray, name: str) -> np.ndarray:
    if name not in header:
        raise InputError(f"{path}: no column '{name}' (header: {','.join(header)})")
    return _numeric(path, f"column '{name}'", data[:, header.index(name)])


def _csv_axes(header: list[str], stem: str) -> int:
    """0 for a plain ``stem`` column, else the number of columns ``stem_0``, ``stem_1``, ..."""
    if stem in header:
        return 0
    m = 0
    while f"{stem}_{m}" in header:
        m += 1
    return m


def _csv_signal(path: Path, header, data, stem: str, n_axes: int) -> np.ndarray:
    if n_axes == 0:
        return _csv_column(path, header, data, stem)
    return np.column_stack([_csv_column(path, header, data, f"{stem}_{j}") for j in range(n_axes)])


def _meta_number(path: Path, meta: dict, names: tuple[str, ...]) -> float | None:
    for name in names:
        if name in meta:
            try:
                return float(meta[name])
            except ValueError:
                raise InputError(f"{path}: comment '{name}={meta[name]}' is not a number") from None
    return None


def _load_output(path: Path) -> tuple[dict[str, Any], float | None, float | None]:
    """Arrays (zero_lag, fir, stripped, gains, counts, method, settings), fs and delay of OUTPUT."""
    _exists(path)
    suffix = path.suffix.lower()
    if suffix == ".npz":
        with _open_npz(path) as data:
            out: dict[str, Any] = {}
            for name in ("zero_lag", "fir", "stripped"):
                out[name] = _numeric(path, f"array '{name}'", _npz_array(path, data, name))
            for name in ("gains", "counts"):
                arr = _npz_array(path, data, name, required=False)
                out[name] = None if arr is None else _numeric(path, f"array '{name}'", arr)
            fs = _scalar(path, data, ("fs", "fs_hz"))
            delay = _scalar(path, data, ("delay", "delay_samples"))
            method = _npz_array(path, data, "method", required=False)
            out["method"] = str(method) if method is not None else "unknown"
            settings = _npz_array(path, data, "settings", required=False)
            out["settings"] = []
            if settings is not None and settings.dtype.kind in "US":
                try:
                    parsed = json.loads(str(settings))
                except ValueError:
                    parsed = None
                if isinstance(parsed, dict):
                    parsed = [parsed]
                if isinstance(parsed, list):
                    out["settings"] = parsed
        return out, fs, delay
    if suffix == ".csv":
        header, data, meta = _read_csv(path)
        n_axes = _csv_axes(header, "zero_lag")
        if n_axes == 0 and "zero_lag" not in header:
            raise InputError(f"{path}: no column 'zero_lag' or 'zero_lag_0' "
                             f"(header: {','.join(header)})")
        out = {name: _csv_signal(path, header, data, name, n_axes)
               for name in ("zero_lag", "fir", "stripped")}
        names = (["w1", "w2"] if n_axes == 0
                 else [f"w{i}_{j}" for i in (1, 2) for j in range(n_axes)])
        has_w = all(name in header for name in names)
        out["gains"] = (np.stack([_csv_signal(path, header, data, w, n_axes) for w in ("w1", "w2")],
                                 axis=-1) if has_w else None)
        has_counts = ("counts" in header) if n_axes == 0 else ("counts_0" in header)
        out["counts"] = _csv_signal(path, header, data, "counts", n_axes) if has_counts else None
        out["method"] = meta.get("method", "unknown")
        # demod's CSV output has no settings, only its comment line: its counter width, if any
        bits = _meta_number(path, meta, ("counter_bits",))
        out["settings"] = [] if bits is None else [{"input_counter_bits": int(bits)}]
        fs = _meta_number(path, meta, ("fs", "fs_hz"))
        return out, fs, _meta_number(path, meta, ("delay", "delay_samples"))
    raise InputError(f"{path}: unsupported file type '{path.suffix}' (expected .npz or .csv)")


def _load_signal(path: Path, name: str, n_axes: int) -> np.ndarray:
    """``truth`` or ``counts`` from .npy, .npz, .csv or (counts) a raw dump."""
    return _load_signal_and_bits(path, name, n_axes)[0]


def _load_signal_and_bits(path: Path, name: str, n_axes: int) -> tuple[np.ndarray, int | None]:
    """``truth`` or ``counts`` from .npy, .npz, .csv or (counts) a raw ``.i16``/``.i32``/``.i64``
    dump, and the width of the wrapping counter the file says it came from (None: not known)."""
    _exists(path)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            arr = np.load(path, allow_pickle=False)
        except (OSError, ValueError, EOFError) as exc:
            raise InputError(f"{path}: cannot read as .npy ({exc})") from None
        arr = np.asarray(arr)
        width = 8 * arr.dtype.itemsize if arr.dtype.kind in "iu" else 64
        out = _numeric(path, "the array", arr)
        bits = None
        if name == "counts" and width < 64:
            bits = width
            if arr.ndim >= 1 and arr.shape[0] > 1:
                # as demod reads it
                out = CounterUnwrapper(width).process(arr.astype(np.int64)).astype(np.float64)
        return out, bits
    if suffix == ".npz":
        with _open_npz(path) as data:
            arr = _npz_array(path, data, name)
            bits = _scalar(path, data, ("counter_bits",))
            arr = _numeric(path, f"array '{name}'", arr)
            bits = int(bits) if bits is not None and 0 < bits < 64 else None
            if name == "counts" and bits is not None and arr.shape[0] > 1:
                arr = CounterUnwrapper(bits).process(arr).astype(np.float64)
            return arr, bits
    if suffix == ".csv":
        header, data, meta = _read_csv(path, need_header=False)
        if header is not None:
            cols = signal_columns(header, name)
            plain = cols == [name]
            if cols is None and len(header) == 1:
                cols, plain = header, True  # the only column: it cannot be another one
            if cols is None:
                raise InputError(f"{path}: no column '{name}' (nor '{name}_0'..., "
                                 f"'{name}_x'...); columns: {', '.join(header)}")
            arrs = [_csv_column(path, header, data, c) for c in cols]
            arr = arrs[0] if plain else np.column_stack(arrs)
        elif n_axes > 1 and data.shape[1] >= n_axes:  # no header: the columns in order
            arr = _numeric(path, f"columns 0..{n_axes - 1}", data[:, :n_axes])
        else:
            arr = _numeric(path, "column 0", data[:, 0])
        # rlgdemod simulate's '# counter_bits=N' comment: wrapped counts, as in its .npz
        bits = _meta_number(path, meta, ("counter_bits",))
        bits = int(bits) if bits is not None and 0 < bits < 64 else None
        if name == "counts" and bits is not None and arr.shape[0] > 1:
            arr = CounterUnwrapper(bits).process(arr).astype(np.float64)
        return arr, bits
    if name == "counts" and suffix in _RAW_EXT:
        src = open_counts(path)  # as `rlgdemod demod` reads it, unwrapped at the samples' width
        return src.read().astype(np.float64), src.counter_bits
    raise InputError(f"{path}: unsupported file type '{path.suffix}' for --{name} (evaluate "
                     f"takes .npy, .npz or .csv"
                     + (", or a raw .i16/.i32/.i64 dump" if name == "counts" else "") + ")")


def _settings_counter_bits(settings: list) -> int | None:
    """The counter width ``rlgdemod demod`` unwrapped the counts at, from the output's settings
    (``input_counter_bits``, else ``counter_bits``, of the first axis saying one), or None."""
    for key in ("input_counter_bits", "counter_bits"):
        for s in settings:
            value = s.get(key) if isinstance(s, dict) else None
            if isinstance(value, (int, float)) and not isinstance(value, bool) \
                    and math.isfinite(value) and 0 < value < 64 and value == int(value):
                return int(value)
    return None


def _match(path: Path, arr: np.ndarray, out_path: Path, shape: tuple) -> np.ndarray:
    if arr.ndim == 0 or arr.ndim > 2:
        raise InputError(f"{path}: expected shape (samples,) or (samples, axes), got {arr.shape}")
    if arr.shape[0] != shape[0]:
        raise InputError(f"{path} has {arr.shape[0]} samples but {out_path} has {shape[0]}")
    if arr.shape == shape:
        return arr
    if arr.size == int(np.prod(shape)) and (arr.ndim == 1 or arr.shape[1] == 1):
        return arr.reshape(shape)
    raise InputError(f"{path} has shape {arr.shape} but {out_path} has shape {shape}")


# --------------------------------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod evaluate`` with parsed arguments; print the table (or JSON) to stdout.

    Parameters
    ----------
    args : argparse.Namespace
        From a parser set up by :func:`add_arguments`.

    Returns
    -------
    int
        0 on success.

    Raises
    ------
    InputError
        A missing or unreadable file, a missing array or column, mismatched lengths (both are
        named), a non-finite value (the sample is named), an unknown sample rate or delay, or a
        record too short for the metrics (the number of samples needed is given).
    """
    if args.dither_hz is not None and not (math.isfinite(args.dither_hz) and args.dither_hz > 0):
        raise InputError(f"--dither-hz must be a positive number of Hz, got {args.dither_hz:g}")
    out_path = Path(args.output)
    arrays, fs, delay = _load_output(out_path)
    shape = arrays["zero_lag"].shape
    for name in ("fir", "stripped"):
        if arrays[name].shape != shape:
            raise InputError(f"{out_path}: '{name}' has shape {arrays[name].shape}, "
                             f"'zero_lag' {shape}")
    if args.fs is not None:
        if fs is not None and not math.isclose(fs, args.fs, rel_tol=1e-9):
            raise InputError(f"{out_path} says fs = {fs:g} Hz but --fs {args.fs:g} was given")
        fs = args.fs
    if fs is None:
        raise InputError(f"{out_path}: no sample rate in the file; pass --fs HZ")
    if not fs > 0:
        raise InputError(f"sample rate must be > 0 Hz, got {fs:g}")
    if args.delay is not None:
        if delay is not None and delay != args.delay:
            raise InputError(f"{out_path} says delay = {delay:g} samples but --delay {args.delay} "
                             "was given")
        delay = args.delay
    if delay is None:
        raise InputError(f"{out_path}: no FIR delay in the file; pass --delay SAMPLES")
    if delay != int(delay) or delay < 0:
        raise InputError(f"{out_path}: FIR delay must be a whole number of samples >= 0, "
                         f"got {delay:g}")

    n_axes = 1 if len(shape) == 1 else shape[1]
    counts, counts_bits = arrays["counts"], None
    if args.counts is not None:
        path = Path(args.counts)
        loaded, counts_bits = _load_signal_and_bits(path, "counts", n_axes)
        counts = _match(path, loaded, out_path, shape)
    elif counts is not None:
        counts = _match(out_path, counts, out_path, shape)
    truth = None
    if args.truth is not None:
        path = Path(args.truth)
        loaded, truth_bits = _load_signal_and_bits(path, "truth", n_axes)
        truth = _match(path, loaded, out_path, shape)
        # A simulated truth is not wrapped; the demodulated angles start at the first (wrapped)
        # reading, which fir[0] holds exactly: put the truth on that scale. The counter's width:
        # what demod unwrapped at (the output's settings), else the truth's file, else --counts.
        bits = _settings_counter_bits(arrays["settings"])
        for other in (truth_bits, counts_bits):
            if bits is None:
                bits = other
        truth = truth_on_counter_scale(truth, arrays["fir"][:1], bits)

    gains = arrays["gains"]
    if gains is None:
        gains = np.zeros((*shape, 2))
    result = DemodResult(zero_lag=arrays["zero_lag"], fir=arrays["fir"],
                         stripped=arrays["stripped"], gains=gains, fs=float(fs), delay=int(delay),
                         method=arrays["method"], settings=arrays["settings"])
    try:
        metrics = evaluate(result, truth, counts=counts, pulse_arcsec=args.pulse_arcsec,
                           settle_s=args.settle_s, dither_hz=args.dither_hz)
    except InputError as exc:
        raise InputError(f"{out_path}: {exc}") from None
    if args.json:
        print(json.dumps(metrics, indent=2, allow_nan=False))
    else:
        print(format_table(metrics))
    return 0
