"""Writing demodulated output chunk by chunk, in bounded memory: ``.npz`` (arrays ``zero_lag``,
``fir``, ``stripped``, ``gains``, ``counts``, ``rejected`` (1 where the read-error guard held the
count) and ``fs``, ``delay``, ``method``, ``gain_names``, ``settings`` (JSON text)) or ``.csv``
(columns ``zero_lag``, ``fir``, ``stripped`` and the method's two gains by their names: ``w1``,
``w2`` for kalman-paper, lms and rls, ``c``, ``rho`` for notch, ``phasor_i``, ``phasor_q`` for
kalman-iq, none for fir and integer-period; with ``_0``, ``_1``... per gyro for several gyros,
under a ``# fs=... delay=... method=...`` comment line and a header), by the output's extension.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.result import gain_names as method_gain_names

__all__ = ["ResultWriter", "CsvResultWriter", "NpzResultWriter"]


# When this process started (near enough: this module's import): a writer's leftover older than it
# is not this run's.
_PROCESS_START = time.time()


def _scratch_prefix(path: Path) -> str:
    return f".{path.name}.rlgdemod-tmp-"


def _partial_prefix(path: Path) -> str:
    return f".{path.name}.rlgdemod-partial-"


def partial_path(path: Path) -> Path:
    """Where a ResultWriter writes before the final rename: hidden, named for the output and this
    process, and not ending in .csv or .npz, so that what a SIGKILL leaves cannot pass for a result
    (``out.csv.partial`` was a truncated CSV that looked valid)."""
    return path.with_name(f"{_partial_prefix(path)}{os.getpid()}")


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    if sys.platform == "win32":  # no signal 0 there: only the age decides
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # someone else's process: alive
        return True
    return True


def remove_leftovers(path) -> list[str]:
    """Remove what killed runs writing ``path`` left beside it; the names removed.

    A leftover is a scratch folder ``.NAME.rlgdemod-tmp-PID-*`` or a partial file
    ``.NAME.rlgdemod-partial-PID`` (and the ``NAME.partial`` of earlier versions) that is older
    than this process and whose process PID is not running (a run still writing is left alone).
    """
    path = Path(path)
    parent = path.resolve().parent
    prefixes = (_scratch_prefix(path), _partial_prefix(path))
    removed = []
    try:
        entries = list(os.scandir(parent))
    except OSError:
        return removed
    for entry in entries:
        name = entry.name
        prefix = next((p for p in prefixes if name.startswith(p)), None)
        if prefix is None and name != path.name + ".partial":
            continue
        pid_text = name[len(prefix):].split("-")[0] if prefix else ""
        if pid_text.isdigit() and _alive(int(pid_text)):
            continue
        try:
            if entry.stat(follow_symlinks=False).st_mtime >= _PROCESS_START:
                continue
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path, ignore_errors=True)
            else:
                os.unlink(entry.path)
        except OSError:
            continue
        removed.append(name)
    return removed


def _check_writable(path: Path) -> None:
    parent = path.resolve().parent
    if not parent.is_dir():
        raise InputError(f"{path}: cannot write: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise InputError(f"{path}: cannot write: permission denied")


class ResultWriter:
    """Write a demodulation result chunk by chunk to ``.npz`` or ``.csv`` (bounded memory).

    ``ResultWriter(path, ...)`` gives the writer of the path's format (:class:`NpzResultWriter`,
    :class:`CsvResultWriter`; :attr:`formats` maps each extension to its class). Use as a context
    manager; :meth:`write` takes a :class:`~rlgdemod.DemodResult` chunk and the counts it came
    from. ``input_counter_bits``: the width the reader unwrapped the counts from
    (:attr:`CountSource.counter_bits`), recorded in each axis's settings as ``input_counter_bits``;
    the ``counts`` stored are the unwrapped ones. Nothing is left at ``path`` unless the ``with``
    block ends without an exception: each format writes beside it and renames at the end.
    """

    #: Output extension (without the dot) -> its writer class.
    formats: dict[str, type[ResultWriter]] = {}
    #: The extension a subclass writes.
    extension = ""

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        ResultWriter.formats[cls.extension] = cls

    def __new__(cls, path, *args, input_path=None, **kwargs):
        if cls is ResultWriter:  # the writer of the path's format
            cls = ResultWriter.formats[ResultWriter.check_path(path, input_path)]
        return super().__new__(cls)

    def __init__(self, path, n_samples: int, n_axes: int, *, fs: float, delay: int, method: str,
                 settings=None, input_path=None, input_counter_bits: int | None = None,
                 gain_names=None):
        self.path = Path(path)
        self.input_counter_bits = input_counter_bits
        self.kind = self.check_path(self.path, input_path)
        self.n, self.m = int(n_samples), int(n_axes)
        # the gains' names (DemodResult.gain_names; by default the method's): the CSV's columns
        self.gain_names = tuple(method_gain_names(method) if gain_names is None else gain_names)
        self.meta = {"fs": float(fs), "delay": int(delay), "method": method,
                     "gain_names": np.array(self.gain_names, dtype=str)}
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
        if ext[1:] not in ResultWriter.formats:
            raise InputError(f"{path}: output must be .npz or .csv, not {ext or 'no extension'!r}")
        _check_writable(path)
        return ext[1:]

    def set_settings(self, settings) -> None:
        """The settings stored with the output (``.npz``), when known only after processing."""
        settings = list(settings or [])
        if self.input_counter_bits is not None:
            settings = [{**s, "input_counter_bits": int(self.input_counter_bits)}
                        if isinstance(s, dict) else s for s in settings]
        self.meta["settings"] = json.dumps(settings, default=str)

    def __enter__(self):
        # what a killed run writing this output left (its scratch arrays, a cut partial file)
        self.removed_leftovers = remove_leftovers(self.path)
        self._open()
        return self

    def write(self, result, counts: np.ndarray) -> None:
        """Append a chunk: ``result`` (a DemodResult of ``k`` samples) and its ``counts``."""
        self._write(result, counts, slice(self.pos, self.pos + len(result)))
        self.pos += len(result)

    def __exit__(self, exc_type, exc, tb):
        self._close(commit=exc_type is None)
        return False

    def scratch_paths(self) -> dict | None:
        """The memory-mapped arrays the output is made from (name -> ``.npy`` path, the whole
        record's shape), for other processes on this machine to fill in place (parallel
        demodulation's segments); :meth:`wrote` then says how far. None when the format writes in
        order (``.csv``)."""
        return None

    def wrote(self, n_samples: int) -> None:
        """The arrays hold the first ``n_samples`` (filled through :meth:`scratch_paths`)."""
        self.pos = max(self.pos, int(n_samples))

    # what each format does
    def _open(self) -> None:
        raise NotImplementedError

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        raise NotImplementedError

    def _close(self, commit: bool) -> None:
        """Finish the file at ``path`` (``commit``) or remove every trace of it."""
        raise NotImplementedError


class CsvResultWriter(ResultWriter):
    """``.csv``: columns ``zero_lag, fir, stripped`` and the gains by their names (``_0``, ``_1``...
    per gyro) under a
    ``# fs=... delay=... method=... [counter_bits=...]`` comment line and a header."""

    extension = "csv"

    def _open(self) -> None:
        # Written beside the target and renamed at the end: a failed run leaves no half file
        # and never touches an existing one.
        self._partial = partial_path(self.path)
        self._fh = open(self._partial, "w", newline="")
        names = ["zero_lag", "fir", "stripped", *self.gain_names]
        header = names if self.m == 1 else [f"{c}_{a}" for a in range(self.m) for c in names]
        # A comment line first, so that `rlgdemod evaluate` finds fs and the delay.
        # counter_bits: evaluate puts a separate truth on the wrapped counter's scale with it
        bits = (f" counter_bits={int(self.input_counter_bits)}"
                if self.input_counter_bits is not None else "")
        self._fh.write(f"# fs={self.meta['fs']:.17g} delay={self.meta['delay']} "
                       f"method={self.meta['method']}{bits}\n")
        self._fh.write(",".join(header) + "\n")

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        k, m = len(result), self.m
        zl = result.zero_lag.reshape(k, m)
        fir = result.fir.reshape(k, m)
        st = result.stripped.reshape(k, m)
        g = result.gains.reshape(k, m, 2)
        cols = [zl, fir, st] + [g[..., j] for j in range(len(self.gain_names))]
        block = np.stack(cols, axis=2).reshape(k, len(cols) * m)
        np.savetxt(self._fh, block, delimiter=",", fmt="%.17g")

    def _close(self, commit: bool) -> None:
        self._fh.close()
        if commit:
            os.replace(self._partial, self.path)
        else:
            self._partial.unlink(missing_ok=True)


class NpzResultWriter(ResultWriter):
    """``.npz``: arrays ``zero_lag``, ``fir``, ``stripped``, ``gains``, ``counts`` (memory-mapped
    while written) and ``fs``, ``delay``, ``method``, ``gain_names``, ``settings`` (JSON text)."""

    extension = "npz"

    def _open(self) -> None:
        # Beside the output (its disk, not a possibly small /tmp), named for it, so that what
        # a SIGKILL leaves behind says whose it is.
        self._tmp = tempfile.TemporaryDirectory(dir=self.path.resolve().parent,
                                                prefix=f"{_scratch_prefix(self.path)}{os.getpid()}-")
        shape = (self.n,) if self.m == 1 else (self.n, self.m)
        gshape = shape + (2,)

        def mm(name, shp, dtype=np.float64):
            return np.lib.format.open_memmap(os.path.join(self._tmp.name, name + ".npy"),
                                             mode="w+", dtype=dtype, shape=shp)

        self._arrays = {"zero_lag": mm("zero_lag", shape), "fir": mm("fir", shape),
                        "stripped": mm("stripped", shape), "gains": mm("gains", gshape),
                        "counts": mm("counts", shape, np.int64),
                        "rejected": mm("rejected", shape, np.uint8)}

    def scratch_paths(self) -> dict:
        for a in self._arrays.values():
            a.flush()
        return {name: os.path.join(self._tmp.name, name + ".npy") for name in self._arrays}

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        for name in ("zero_lag", "fir", "stripped", "gains"):
            self._arrays[name][rows] = getattr(result, name)
        self._arrays["counts"][rows] = counts
        if getattr(result, "rejected", None) is not None:  # the read-error guard's
            self._arrays["rejected"][rows] = result.rejected

    def _close(self, commit: bool) -> None:
        try:
            if commit:
                for a in self._arrays.values():
                    a.flush()
                tmp_out = partial_path(self.path)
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
