"""Writing demodulated output chunk by chunk, by the output's extension, in files that open with
their readers' defaults (pandas, Excel, MATLAB, numpy):

* ``.csv``: a header row first, then one row per input sample: ``time_s`` and each gyro's zero-lag
  angle (``zero_lag_x_pulses``..., the gyros named as the input names them:
  :mod:`rlgdemod.io.output_names`), to 0.001 pulse; ``csv_quantities`` (``--csv-columns``) adds
  the FIR, the stripped angle, the method's gains by their names (kalman-iq's
  ``phasor_i_pulses``, ``phasor_q_pulses``; ``w1``, ``w2``; ``c``, ``rho``), the counts and the
  guard's rejections. The metadata (fs, the FIR delay, the method, every column's unit and
  meaning, the settings) goes to the JSON sidecar ``out.csv.json``.
* ``.npz``: arrays ``zero_lag``, ``fir``, ``stripped``, ``gains``, ``counts``, ``rejected``,
  ``time_s``, and as plain (not pickled) fields ``fs``, ``delay``, ``method``, ``gain_names``,
  ``gyro_names``, ``settings`` and ``metadata`` (JSON text: the sidecar's content).
* ``.mat`` (MATLAB v5, :func:`scipy.io.savemat`): the same arrays as columns (samples x gyros),
  the gains as one variable each by name, ``units`` a struct, ``metadata`` and ``settings`` JSON
  text.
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
from rlgdemod.io import output_names as names_
from rlgdemod.lazy import lazy_module
from rlgdemod.result import gain_names as method_gain_names

sio = lazy_module("scipy.io")  # imported at the first .mat (rlgdemod.lazy): 0.2 s at start-up

__all__ = ["ResultWriter", "CsvResultWriter", "NpzResultWriter", "MatResultWriter",
           "remove_leftovers", "partial_path"]

#: MATLAB v5 files hold at most 2^31 bytes per variable.
MAT_MAX_BYTES = (1 << 31) - 1

#: Samples per block when the time column is filled at the end (bounded memory).
_TIME_BLOCK = 1 << 20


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
    """Write a demodulation result chunk by chunk to ``.csv``, ``.npz`` or ``.mat`` (bounded
    memory, but for ``.mat``, which is written whole at the end).

    ``ResultWriter(path, ...)`` gives the writer of the path's format (:class:`CsvResultWriter`,
    :class:`NpzResultWriter`, :class:`MatResultWriter`; :attr:`formats` maps each extension to
    its class). Use as a context manager; :meth:`write` takes a :class:`~rlgdemod.DemodResult`
    chunk and the counts it came from. ``input_counter_bits``: the width the reader unwrapped the
    counts from (:attr:`CountSource.counter_bits`), recorded in each gyro's settings as
    ``input_counter_bits``; the ``counts`` stored are the unwrapped ones. ``gyro_names``: how the
    input names the gyros (:func:`~rlgdemod.io.output_names.gyro_names`; default ``0``, ``1``...);
    ``csv_quantities``: the CSV's columns (:data:`~rlgdemod.io.output_names.QUANTITIES`, default
    the time and the zero-lag angle); ``metadata``: more for the metadata (the input file, the
    version). Nothing is left at ``path`` unless the ``with`` block ends without an exception:
    each format writes beside it and renames at the end.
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

    def __init__(self, path, n_samples: int, n_gyros: int, *, fs: float, delay: int, method: str,
                 settings=None, input_path=None, input_counter_bits: int | None = None,
                 gain_names=None, gyro_names=None, csv_quantities=None, metadata=None):
        self.path = Path(path)
        self.input_counter_bits = input_counter_bits
        self.kind = self.check_path(self.path, input_path)
        self.n, self.m = int(n_samples), int(n_gyros)
        # the gains' names (DemodResult.gain_names; by default the method's): the CSV's columns
        self.gain_names = tuple(method_gain_names(method) if gain_names is None else gain_names)
        names = list(gyro_names) if gyro_names is not None else names_.gyro_names(None, self.m)
        if len(names) != self.m:
            raise ValueError(f"{len(names)} gyro names for {self.m} gyros")
        self.gyro_names = names
        self.csv_quantities = tuple(names_.DEFAULT_CSV_QUANTITIES if csv_quantities is None
                                    else csv_quantities)
        self.fs, self.delay, self.method = float(fs), int(delay), method
        self.extra_metadata = dict(metadata or {})
        self.settings: list = []
        self.set_settings(settings)
        self.pos = 0

    @property
    def meta(self) -> dict:
        """The scalar fields of an ``.npz`` output (``settings``, ``metadata``: JSON text)."""
        return {"fs": self.fs, "delay": self.delay, "method": self.method,
                "gain_names": np.array(self.gain_names, dtype=str),
                "gyro_names": np.array(self.gyro_names, dtype=str),
                "settings": json.dumps(self.settings, default=str),
                "metadata": json.dumps(self.metadata(), default=str)}

    def metadata(self, columns=None) -> dict:
        """What the output is: fs, the FIR delay, the method, the gyros, the units, the settings
        (the CSV's JSON sidecar; the ``metadata`` field of an ``.npz`` or ``.mat``)."""
        spec_unit = names_.csv_columns([""], ("gains",), self.method, self.fs, self.gain_names)
        out = {"format": "rlgdemod demodulated output", **self.extra_metadata,
               "fs_hz": self.fs, "delay_samples": self.delay, "method": self.method,
               "n_samples": self.n, "n_gyros": self.m, "gyro_names": list(self.gyro_names),
               "gain_names": list(self.gain_names),
               "gain_unit": spec_unit[0].unit if spec_unit else "",
               "input_counter_bits": (None if self.input_counter_bits is None
                                      else int(self.input_counter_bits)),
               "units": {**{q: u for q, u in names_.UNITS.items()},
                         "gains": spec_unit[0].unit if spec_unit else ""}}
        if columns is not None:
            out["columns"] = [c.sidecar() for c in columns]
        out["settings"] = self.settings
        return out

    @staticmethod
    def check_path(path, input_path=None) -> str:
        """Check an output path before any work: ``.csv``, ``.npz`` or ``.mat`` (returned,
        without the dot), its folder writable, not the input file. InputError naming the path
        otherwise."""
        path = Path(path)
        if input_path is not None and path.exists() and Path(input_path).exists() and \
                os.path.samefile(path, input_path):
            raise InputError(f"{path}: the output would overwrite the input; choose another file")
        ext = path.suffix.lower()
        if ext[1:] not in ResultWriter.formats:
            raise InputError(f"{path}: output must be .csv, .npz or .mat, not "
                             f"{ext or 'no extension'!r}")
        _check_writable(path)
        return ext[1:]

    def set_settings(self, settings) -> None:
        """The settings stored with the output, when known only after processing."""
        settings = list(settings or [])
        if self.input_counter_bits is not None:
            settings = [{**s, "input_counter_bits": int(self.input_counter_bits)}
                        if isinstance(s, dict) else s for s in settings]
        # through JSON, so that what is stored is what is read back (numpy scalars as numbers)
        self.settings = _strict(json.loads(json.dumps(settings, default=_json_default)))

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

    def _times(self, result, rows: slice) -> np.ndarray:
        """The chunk's times, s: its sample numbers (``t=``) over fs and the grid's offset (the
        input's own times), else its rows'."""
        numbers = getattr(result, "sample_numbers", None)
        if numbers is None:
            return np.arange(rows.start, rows.stop, dtype=np.float64) / self.fs
        return (np.asarray(numbers, dtype=np.float64) / self.fs
                + getattr(result, "time_offset_s", 0.0))

    # what each format does
    def _open(self) -> None:
        raise NotImplementedError

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        raise NotImplementedError

    def _close(self, commit: bool) -> None:
        """Finish the file at ``path`` (``commit``) or remove every trace of it."""
        raise NotImplementedError


def _json_default(x):
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    return str(x)


def _strict(x):
    """``x`` with NaN and infinities as None: strict JSON, which MATLAB's jsondecode and every
    other parser read (Python's NaN token is not JSON)."""
    if isinstance(x, float) and not np.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _strict(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_strict(v) for v in x]
    return x


class CsvResultWriter(ResultWriter):
    """``.csv``: a header row, then the columns of ``csv_quantities`` (default ``time_s`` and
    each gyro's ``zero_lag_<gyro>_pulses``; :func:`~rlgdemod.io.output_names.csv_columns`), at
    0.001 pulse; the metadata in the JSON sidecar ``<path>.json``."""

    extension = "csv"

    def _open(self) -> None:
        # Written beside the target and renamed at the end: a failed run leaves no half file
        # and never touches an existing one.
        self.sidecar = Path(names_.sidecar_path(self.path))
        self.removed_leftovers += remove_leftovers(self.sidecar)
        self.columns = names_.csv_columns(self.gyro_names, self.csv_quantities, self.method,
                                          self.fs, self.gain_names)
        self._fmt = ",".join(c.fmt for c in self.columns)
        self._offset_fmt = False
        self._partial = partial_path(self.path)
        self._fh = open(self._partial, "w", newline="")
        self._fh.write(",".join(c.name for c in self.columns) + "\n")

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        k, m = len(result), self.m
        source = {"zero_lag": result.zero_lag, "fir": result.fir, "stripped": result.stripped,
                  "counts": counts,
                  "rejected": (np.zeros((k, m)) if getattr(result, "rejected", None) is None
                               else result.rejected)}
        gains = result.gains.reshape(k, m, 2)
        times = self._times(result, rows)
        offset = getattr(result, "time_offset_s", 0.0)
        if offset and not self._offset_fmt:  # the input's times between k / fs: more decimals
            self._offset_fmt = True
            self._fmt = ",".join(f"%.{names_.time_decimals(self.fs, offset)}f"
                                 if c.quantity == "time" else c.fmt for c in self.columns)
        cols = []
        for c in self.columns:
            if c.quantity == "time":
                cols.append(times)
            elif c.quantity == "gains":
                cols.append(gains[:, c.gyro, self.gain_names.index(c.gain)])
            else:
                cols.append(np.asarray(source[c.quantity], dtype=np.float64).reshape(k, m)[:, c.gyro])
        block = np.column_stack(cols) if cols else np.empty((k, 0))
        # -0.000 (a tiny negative) reads as 0 anywhere, but is a byte more: print 0.000
        block[block == 0] = 0.0
        np.savetxt(self._fh, block, delimiter=",", fmt=self._fmt)

    def _close(self, commit: bool) -> None:
        self._fh.close()
        side = partial_path(self.sidecar)
        try:
            if commit:
                with open(side, "w", encoding="utf-8") as fh:
                    json.dump(_strict(self.metadata(self.columns)), fh, indent=1,
                              default=_json_default, allow_nan=False)
                    fh.write("\n")
                os.replace(self._partial, self.path)
                os.replace(side, self.sidecar)
        finally:
            self._partial.unlink(missing_ok=True)
            side.unlink(missing_ok=True)


class NpzResultWriter(ResultWriter):
    """``.npz``: arrays ``zero_lag``, ``fir``, ``stripped``, ``gains``, ``counts``, ``rejected``,
    ``time_s`` (memory-mapped while written) and ``fs``, ``delay``, ``method``, ``gain_names``,
    ``gyro_names``, ``settings`` and ``metadata`` (JSON text)."""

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
        self._time = mm("time_s", (self.n,))
        self._own_times = False  # a chunk gave its sample numbers (t=): the times are its

    def scratch_paths(self) -> dict:
        # no flush (msync) first: nothing was written through the mappings (open_memmap wrote
        # the headers with plain writes), the workers' pwrites and these mappings share the page
        # cache, and the flush waited ~40 ms for the header pages to reach the disk before any
        # segment task could start (demod --workers)
        return {name: os.path.join(self._tmp.name, name + ".npy") for name in self._arrays}

    def _write(self, result, counts: np.ndarray, rows: slice) -> None:
        for name in ("zero_lag", "fir", "stripped", "gains"):
            self._arrays[name][rows] = getattr(result, name)
        self._arrays["counts"][rows] = counts
        if getattr(result, "rejected", None) is not None:  # the read-error guard's
            self._arrays["rejected"][rows] = result.rejected
        if getattr(result, "sample_numbers", None) is not None:
            self._own_times = True
            self._time[rows] = self._times(result, rows)

    def _fill_times(self) -> None:
        """Each sample's time, block by block, unless the chunks gave their own."""
        if self._own_times:
            return
        for a in range(0, self.n, _TIME_BLOCK):
            b = min(self.n, a + _TIME_BLOCK)
            self._time[a:b] = np.arange(a, b) / self.fs

    def _save(self, fh) -> None:
        # np.savez streams each memory-mapped array into the archive.
        np.savez(fh, **self._arrays, time_s=self._time,
                 **{k: np.asarray(v) for k, v in self.meta.items()})

    def _close(self, commit: bool) -> None:
        try:
            if commit:
                self._fill_times()
                # no flush (msync) first: the archive is copied from these same mappings, and a
                # scratch file needs no trip to the disk before it is deleted
                tmp_out = partial_path(self.path)
                try:
                    with open(tmp_out, "wb") as fh:
                        self._save(fh)
                    os.replace(tmp_out, self.path)
                except BaseException:  # a full disk, an interrupt: no half-written archive left
                    tmp_out.unlink(missing_ok=True)
                    raise
        finally:
            self._arrays = {}
            self._time = None
            try:
                self._tmp.cleanup()
            except BaseException:  # a SIGTERM inside the removal: finish it, then let it through
                shutil.rmtree(self._tmp.name, ignore_errors=True)
                raise


class MatResultWriter(NpzResultWriter):
    """``.mat`` (MATLAB v5, :func:`scipy.io.savemat`): ``time_s`` (samples x 1), ``zero_lag``,
    ``fir``, ``stripped``, ``counts``, ``rejected`` (samples x gyros), each gain by its name
    (``phasor_i``, ``phasor_q``; ``w1``, ``w2``; ``c``, ``rho``), ``fs``, ``delay``, ``method``,
    ``gyro_names`` and ``gain_names`` (cell arrays), ``units`` (a struct) and ``metadata``,
    ``settings`` (JSON text). Written whole at the end, from the memory-mapped arrays: a v5 file
    holds at most 2 GiB per variable (some 268 M samples x gyros), a longer record is refused
    before any work."""

    extension = "mat"

    def _open(self) -> None:
        if self.n * self.m * 8 > MAT_MAX_BYTES:
            raise InputError(f"{self.path}: {self.n} samples x {self.m} gyros is beyond a MATLAB "
                             f"v5 file's 2 GiB per variable; write .npz")
        super()._open()

    def _save(self, fh) -> None:
        cols = (self.n, self.m)
        data = {name: np.asarray(self._arrays[name]).reshape(cols)
                for name in ("zero_lag", "fir", "stripped", "counts", "rejected")}
        gains = np.asarray(self._arrays["gains"]).reshape(self.n, self.m, 2)
        for j, name in enumerate(self.gain_names):
            data[name] = np.ascontiguousarray(gains[:, :, j])
        meta = self.metadata()
        data.update(time_s=np.asarray(self._time).reshape(self.n, 1), fs=self.fs,
                    delay=float(self.delay), method=self.method,
                    gyro_names=np.array(self.gyro_names, dtype=object),
                    gain_names=np.array(self.gain_names, dtype=object),
                    units={k: v for k, v in meta["units"].items()},
                    settings=json.dumps(self.settings, default=_json_default),
                    metadata=json.dumps(meta, default=_json_default))
        sio.savemat(fh, data, do_compression=False, oned_as="column")
