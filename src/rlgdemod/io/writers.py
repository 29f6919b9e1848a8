"""Writing demodulated output chunk by chunk, in bounded memory: ``.npz`` (arrays ``zero_lag``,
``fir``, ``stripped``, ``gains``, ``counts`` and ``fs``, ``delay``, ``method``, ``settings`` (JSON
text)) or ``.csv`` (columns ``zero_lag``, ``fir``, ``stripped``, ``w1``, ``w2``, with ``_0``,
``_1``... per axis for several axes, under a ``# fs=... delay=... method=...`` comment line and a
header), by the output's extension.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["ResultWriter"]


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
