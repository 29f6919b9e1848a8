"""Reading a demodulated output back: the ``.npz`` or ``.csv`` that ``rlgdemod demod`` (a
:class:`~rlgdemod.io.writers.ResultWriter`) writes, as arrays (:func:`read_result_arrays`) or as a
:class:`~rlgdemod.result.DemodResult` (:func:`load_result`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.checks import check_file, finite_float_array
from rlgdemod.io.csvfile import comment_float, csv_axes, csv_signal, read_csv_table
from rlgdemod.io.npz import npz_array, npz_number, open_npz
from rlgdemod.result import DemodResult

__all__ = ["load_result", "read_result_arrays", "settings_counter_bits"]


def load_result(path):
    """Read a ``.npz`` written by :class:`ResultWriter` back into a :class:`~rlgdemod.DemodResult`."""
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


def read_result_arrays(path: Path) -> tuple[dict[str, Any], float | None, float | None]:
    """Arrays (zero_lag, fir, stripped, gains, counts, method, settings), fs and delay of OUTPUT."""
    check_file(path)
    suffix = path.suffix.lower()
    if suffix == ".npz":
        with open_npz(path) as data:
            out: dict[str, Any] = {}
            for name in ("zero_lag", "fir", "stripped"):
                out[name] = finite_float_array(path, f"array '{name}'", npz_array(path, data, name))
            for name in ("gains", "counts"):
                arr = npz_array(path, data, name, required=False)
                out[name] = None if arr is None else finite_float_array(path, f"array '{name}'", arr)
            fs = npz_number(path, data, ("fs", "fs_hz"))
            delay = npz_number(path, data, ("delay", "delay_samples"))
            method = npz_array(path, data, "method", required=False)
            out["method"] = str(method) if method is not None else "unknown"
            settings = npz_array(path, data, "settings", required=False)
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
        header, data, meta = read_csv_table(path)
        n_axes = csv_axes(header, "zero_lag")
        if n_axes == 0 and "zero_lag" not in header:
            raise InputError(f"{path}: no column 'zero_lag' or 'zero_lag_0' "
                             f"(header: {','.join(header)})")
        out = {name: csv_signal(path, header, data, name, n_axes)
               for name in ("zero_lag", "fir", "stripped")}
        names = (["w1", "w2"] if n_axes == 0
                 else [f"w{i}_{j}" for i in (1, 2) for j in range(n_axes)])
        has_w = all(name in header for name in names)
        out["gains"] = (np.stack([csv_signal(path, header, data, w, n_axes) for w in ("w1", "w2")],
                                 axis=-1) if has_w else None)
        has_counts = ("counts" in header) if n_axes == 0 else ("counts_0" in header)
        out["counts"] = csv_signal(path, header, data, "counts", n_axes) if has_counts else None
        out["method"] = meta.get("method", "unknown")
        # demod's CSV output has no settings, only its comment line: its counter width, if any
        bits = comment_float(path, meta, ("counter_bits",))
        out["settings"] = [] if bits is None else [{"input_counter_bits": int(bits)}]
        fs = comment_float(path, meta, ("fs", "fs_hz"))
        return out, fs, comment_float(path, meta, ("delay", "delay_samples"))
    raise InputError(f"{path}: unsupported file type '{path.suffix}' (expected .npz or .csv)")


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
