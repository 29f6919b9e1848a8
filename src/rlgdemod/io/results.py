"""Reading a demodulated output back: the ``.npz``, ``.csv`` (with its JSON sidecar) or ``.mat``
that ``rlgdemod demod`` (a :class:`~rlgdemod.io.writers.ResultWriter`) writes, as arrays
(:func:`read_result_arrays`) or as a :class:`~rlgdemod.result.DemodResult` (:func:`load_result`).
A CSV of earlier versions (a ``# fs=... delay=...`` comment line, columns ``zero_lag``,
``zero_lag_0``...) and one written by hand with those names are read too.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.checks import check_file, float_array
from rlgdemod.io.csvfile import comment_float, csv_axes, csv_column, csv_signal, read_csv_table
from rlgdemod.io.npz import npz_array, npz_number, open_npz
from rlgdemod.io.output_names import sidecar_path
from rlgdemod.lazy import lazy_module
from rlgdemod.result import UNKNOWN_GAIN_NAMES, DemodResult, gain_names, grid_anchor, grid_numbers

sio = lazy_module("scipy.io")  # imported at the first .mat (rlgdemod.lazy): 0.2 s at start-up

__all__ = ["load_result", "read_result_arrays", "settings_counter_bits"]


def load_result(path) -> DemodResult:
    """Read an output of ``rlgdemod demod`` (a :class:`~rlgdemod.io.writers.ResultWriter`'s
    ``.npz`` or ``.csv``) back into a :class:`~rlgdemod.DemodResult`; the file is closed when it
    returns. The file must hold the gains and say ``fs`` and ``delay``.

    Examples
    --------
    >>> import numpy as np, tempfile, os
    >>> from rlgdemod import demodulate
    >>> from rlgdemod.io import ResultWriter
    >>> counts = np.arange(1000, dtype=np.int64)
    >>> out = demodulate(counts, fs=4000.0, method="fir", dither_hz=343.0)
    >>> path = os.path.join(tempfile.mkdtemp(), "out.npz")
    >>> with ResultWriter(path, 1000, 1, fs=4000.0, delay=out.delay, method="fir") as w:
    ...     w.write(out, counts)
    >>> back = load_result(path)
    >>> back.method, back.delay, bool(np.array_equal(back.zero_lag, out.zero_lag))
    ('fir', 40, True)
    """
    path = Path(path)
    arrays, fs, delay = read_result_arrays(path)
    if arrays["gains"] is None and gain_names(arrays["method"]) == ():  # fir, integer-period
        arrays["gains"] = np.full((*arrays["zero_lag"].shape, 2), np.nan)
    missing = [name for name, v in (("gains", arrays["gains"]), ("fs", fs), ("delay", delay))
               if v is None]
    if missing:
        raise InputError(f"{path}: missing array(s) {', '.join(missing)}")
    rejected, names = None, None
    if path.suffix.lower() == ".npz":  # the read-error guard's mask, when the writer had one
        with np.load(path, allow_pickle=False) as z:
            if "rejected" in z.files:
                rejected = z["rejected"].astype(bool)
            if "gain_names" in z.files:
                names = tuple(str(n) for n in z["gain_names"])
    numbers, offset = _sample_numbers_of(arrays.get("time_s"), float(fs))
    return DemodResult(zero_lag=arrays["zero_lag"], fir=arrays["fir"], stripped=arrays["stripped"],
                       gains=arrays["gains"], fs=float(fs), delay=int(delay),
                       method=arrays["method"], settings=arrays["settings"], rejected=rejected,
                       gain_names=names, sample_numbers=numbers, time_offset_s=offset)


def _sample_numbers_of(time_s, fs: float):
    """``sample_numbers`` and ``time_offset_s`` of an output's ``time_s`` (the writer's
    ``sample_numbers / fs + time_offset_s``), as the run that wrote it had them: None and 0 for
    samples ``0, 1, 2 ...`` (a record without a time column), the numbers otherwise (missing
    samples bridged, or a clock that did not start at 0)."""
    if time_s is None or time_s.size == 0:
        return None, 0.0
    n0, offset = grid_anchor(float(time_s[0]), fs)
    numbers = grid_numbers(time_s, float(time_s[0]), n0, fs)[0]
    if abs(offset) * fs < 1e-3:  # a time on the grid, as the writer rounded it (a CSV writes
        offset = 0.0             # an offset to 1/1000 of a sample)
    if n0 == 0 and offset == 0.0 and int(numbers[-1]) == numbers.size - 1:
        return None, 0.0
    return numbers, offset


def read_result_arrays(path) -> tuple[dict[str, Any], float | None, float | None]:
    """Arrays (zero_lag, fir, stripped, gains, counts, method, settings; ``time_s`` when the file
    has each sample's time, else None or absent), fs and delay of an output (None when the file
    does not say). The outputs must be finite; the gains may be NaN (the
    methods without gains, fir and integer-period, write NaN)."""
    path = Path(path)
    check_file(path)
    suffix = path.suffix.lower()
    if suffix == ".npz":
        with open_npz(path) as data:
            out: dict[str, Any] = {}
            for name in ("zero_lag", "fir", "stripped"):
                out[name] = float_array(path, f"array '{name}'", npz_array(path, data, name))
            for name in ("gains", "counts"):
                arr = npz_array(path, data, name, required=False)
                out[name] = None if arr is None else float_array(path, f"array '{name}'", arr,
                                                                 finite=name != "gains")
            fs = npz_number(path, data, ("fs", "fs_hz"))
            delay = npz_number(path, data, ("delay", "delay_samples"))
            method = npz_array(path, data, "method", required=False)
            out["method"] = str(method) if method is not None else "unknown"
            settings = npz_array(path, data, "settings", required=False)
            out["settings"] = []
            if settings is not None and settings.dtype.kind in "US":
                out["settings"] = _parse_settings(settings)
            gyros = npz_array(path, data, "gyro_names", required=False)
            out["gyro_names"] = (None if gyros is None or gyros.dtype.kind not in "US"
                                 else [str(g) for g in gyros.reshape(-1)])
            times = npz_array(path, data, "time_s", required=False)
            out["time_s"] = (None if times is None or times.dtype.kind != "f"
                             else np.asarray(times, dtype=np.float64).reshape(-1))
        return out, fs, delay
    if suffix == ".csv":
        side = Path(sidecar_path(path))
        if side.is_file():
            return _read_csv_with_sidecar(path, side)
        return _read_csv_of_names(path)
    if suffix == ".mat":
        return _read_mat(path)
    raise InputError(f"{path}: unsupported file type '{path.suffix}' (expected .npz, .csv or .mat)")


def _parse_settings(text) -> list:
    try:
        parsed = json.loads(str(text))
    except ValueError:
        return []
    if isinstance(parsed, dict):
        parsed = [parsed]
    return parsed if isinstance(parsed, list) else []


def _read_csv_with_sidecar(path: Path, side: Path):
    """A CSV output and its JSON sidecar (what each column is, fs, the delay, the settings)."""
    try:
        meta = json.loads(side.read_text(encoding="utf-8"))
        columns = meta["columns"]
        n_gyros = int(meta["n_gyros"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InputError(f"{side}: not the sidecar of an rlgdemod output ({exc})") from None
    header, data, _ = read_csv_table(path)
    found = {(c.get("quantity"), c.get("gain"), c.get("gyro")): c.get("name") for c in columns}

    def signal(quantity, gain=None, finite=True):
        names = [found.get((quantity, gain, g)) for g in range(n_gyros)]
        if None in names:
            return None
        cols = [csv_column(path, header, data, name, finite=finite) for name in names]
        return cols[0] if n_gyros == 1 else np.column_stack(cols)

    out: dict[str, Any] = {}
    written = ",".join(header)
    for name in ("zero_lag", "fir", "stripped"):
        out[name] = signal(name)
        if out[name] is None:
            raise InputError(f"{path}: no {name} column (it holds {written}): write it with "
                             f"`rlgdemod demod --csv-columns all`, or as .npz or .mat")
    gains = [signal("gains", w, finite=False) for w in meta.get("gain_names", [])]
    out["gains"] = (np.stack(gains, axis=-1) if gains and all(g is not None for g in gains)
                    else None)
    out["counts"] = signal("counts")
    out["method"] = str(meta.get("method", "unknown"))
    out["settings"] = meta.get("settings") if isinstance(meta.get("settings"), list) else []
    out["gyro_names"] = [str(g) for g in meta.get("gyro_names", [])] or None
    time_name = found.get(("time", None, None))
    out["time_s"] = None if time_name is None else csv_column(path, header, data, time_name)
    return out, meta.get("fs_hz"), meta.get("delay_samples")


def _read_csv_of_names(path: Path):
    """A CSV without a sidecar: columns ``zero_lag`` (or ``zero_lag_0``...), ``fir``,
    ``stripped``, the gains by name, ``# key=value`` comments for fs and the delay (the format
    of earlier versions, or one written by hand)."""
    header, data, meta = read_csv_table(path)
    header = _old_names(header)
    n_axes = csv_axes(header, "zero_lag")
    if n_axes == 0 and "zero_lag" not in header:
        raise InputError(f"{path}: no column 'zero_lag' or 'zero_lag_0' "
                         f"(header: {','.join(header)}; an rlgdemod output's metadata is in "
                         f"{Path(sidecar_path(path)).name}, not found)")
    out = {name: csv_signal(path, header, data, name, n_axes)
           for name in ("zero_lag", "fir", "stripped")}
    # the gains' columns are named by the method (w1, w2; c, rho; phasor_i, phasor_q; none
    # for fir and integer-period); a file of another method, or none said, has w1, w2
    gain_cols = gain_names(meta.get("method", "unknown"))
    if gain_cols == UNKNOWN_GAIN_NAMES:
        gain_cols = ("w1", "w2")
    names = (list(gain_cols) if n_axes == 0
             else [f"{w}_{j}" for w in gain_cols for j in range(n_axes)])
    has_w = bool(gain_cols) and all(name in header for name in names)
    out["gains"] = (np.stack([csv_signal(path, header, data, w, n_axes, finite=False)
                              for w in gain_cols], axis=-1) if has_w else None)
    has_counts = ("counts" in header) if n_axes == 0 else ("counts_0" in header)
    out["counts"] = csv_signal(path, header, data, "counts", n_axes) if has_counts else None
    out["method"] = meta.get("method", "unknown")
    # such a CSV has no settings, at most a comment line: its counter width, if any
    bits = comment_float(path, meta, ("counter_bits",))
    out["settings"] = [] if bits is None else [{"input_counter_bits": int(bits)}]
    out["gyro_names"] = None
    fs = comment_float(path, meta, ("fs", "fs_hz"))
    return out, fs, comment_float(path, meta, ("delay", "delay_samples"))


def _old_names(header: list) -> list:
    """A header of this version's names without the sidecar (``zero_lag_pulses``,
    ``fir_x_pulses``...) as the names of earlier versions (``zero_lag``, ``fir_0``...), by the
    gyros of the zero-lag columns, in order."""
    if "zero_lag_pulses" in header:
        return [h[:-len("_pulses")] if h.endswith("_pulses") else h for h in header]
    gyros = [h[len("zero_lag_"):-len("_pulses")] for h in header
             if h.startswith("zero_lag_") and h.endswith("_pulses")]
    if not gyros:
        return header
    out = []
    for h in header:
        new = h
        for j, g in enumerate(gyros):
            for suffix in (f"_{g}_pulses", f"_{g}"):
                if h.endswith(suffix) and h != suffix[1:]:
                    new = f"{h[:-len(suffix)]}_{j}"
                    break
            if new != h:
                break
        out.append(new)
    return out


def _read_mat(path: Path):
    """A ``.mat`` output (MatResultWriter's): columns samples x gyros, each gain by its name."""
    try:
        z = sio.loadmat(path, squeeze_me=False, chars_as_strings=True)
    except (ValueError, OSError, NotImplementedError, TypeError) as exc:
        raise InputError(f"{path}: not a MATLAB v5 file scipy can read ({exc})") from None

    def text(name):
        v = z.get(name)
        return None if v is None or v.size == 0 else str(np.asarray(v).ravel()[0])

    meta = _parse_settings(text("metadata") or "{}")
    meta = meta[0] if meta and isinstance(meta[0], dict) else {}
    n_gyros = int(meta.get("n_gyros", 0)) or None

    def signal(name, finite=True):
        if name not in z:
            return None
        arr = np.asarray(z[name], dtype=np.float64)
        arr = arr.reshape(arr.shape[0], -1)
        if n_gyros == 1 or arr.shape[1] == 1:
            arr = arr[:, 0]
        return float_array(path, f"variable '{name}'", arr, finite=finite)

    out: dict[str, Any] = {}
    for name in ("zero_lag", "fir", "stripped"):
        out[name] = signal(name)
        if out[name] is None:
            raise InputError(f"{path}: no variable '{name}' (variables: "
                             f"{', '.join(k for k in z if not k.startswith('__'))})")
    gains = [signal(w, finite=False) for w in meta.get("gain_names", [])]
    out["gains"] = (np.stack(gains, axis=-1) if gains and all(g is not None for g in gains)
                    else None)
    out["counts"] = signal("counts")
    out["method"] = text("method") or "unknown"
    out["settings"] = _parse_settings(text("settings") or "[]")
    out["gyro_names"] = meta.get("gyro_names")
    fs = z.get("fs")
    delay = z.get("delay")
    return (out, None if fs is None else float(np.asarray(fs).ravel()[0]),
            None if delay is None else float(np.asarray(delay).ravel()[0]))


def settings_counter_bits(settings: list) -> int | None:
    """The counter width ``rlgdemod demod`` unwrapped the counts at, from the output's settings
    (``input_counter_bits``, else ``counter_bits``, of the first axis saying one), or None."""
    for key in ("input_counter_bits", "counter_bits"):
        for s in settings:
            value = s.get(key) if isinstance(s, dict) else None
            if isinstance(value, (int, float)) and not isinstance(value, bool) \
                    and math.isfinite(value) and 0 < value < 64 and value == int(value):
                return int(value)
    return None
