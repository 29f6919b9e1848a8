"""MATLAB ``.mat`` files and HDF5 files: the arrays they hold, by name, and their scalars.

* MAT v4 to v7 (``save rec.mat``, ``scipy.io.savemat``): read whole by :func:`scipy.io.loadmat`.
  A MATLAB vector (1 x n or n x 1) is one axis; an n x 3 matrix three.
* MAT v7.3 (``save -v7.3``, an HDF5 file): read with h5py (the ``[hdf5]`` extra), whole; MATLAB
  stores its matrices column-major, so each is transposed back to MATLAB's own shape.
* HDF5 (``.h5``, ``.hdf5``): with h5py, every numeric dataset by its path (``counts``,
  ``gyro/counts``; a name that only one dataset ends with is enough), read a block at a time.
  The sample rate: a scalar dataset or an attribute ``fs`` (or ``fs_hz``, ``sample_rate``,
  ``sampling_rate``) of the dataset, its groups or the file; ``counter_bits`` the same way.

:func:`open_named_arrays` opens one; :meth:`NamedArrays.choose` picks the counts (the variable
named, else ``counts``, else the one numeric array that is not a time; several or none: an error
that lists them).

Examples
--------
>>> import numpy as np, scipy.io, tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "rec.mat")
>>> scipy.io.savemat(path, {"gyro": np.arange(5.0), "fs": 4000.0})
>>> f = open_named_arrays(path)
>>> name, arr = f.choose(None)
>>> name, np.asarray(arr).tolist(), f.number(name, "fs")
('gyro', [0.0, 1.0, 2.0, 3.0, 4.0], 4000.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.samplerate import time_column_kind
from rlgdemod.lazy import lazy_module

sio = lazy_module("scipy.io")

__all__ = ["NamedArrays", "open_named_arrays", "FS_NAMES", "MISSING_H5PY", "is_mat_v73"]

#: The names a file's sample rate goes by (a scalar variable, dataset or attribute), Hz.
FS_NAMES = ("fs", "fs_hz", "sample_rate", "sampling_rate")
#: Arrays that are never the counts by default.
NOT_COUNTS = ("truth", "pickoff")

MISSING_H5PY = ("reading {what} needs h5py: pip install 'rlgdemod[hdf5]' (or pip install h5py); "
                "or save it as MAT v7 (save -v7) or .npy")


def _h5py(path, what: str):
    try:
        import h5py  # the [hdf5] extra
    except ImportError:
        raise InputError(f"{path}: " + MISSING_H5PY.format(what=what)) from None
    return h5py


def is_mat_v73(path) -> bool:
    """A MAT v7.3 file: MATLAB's text header, then HDF5 at byte 512 (or HDF5 from the start)."""
    with open(path, "rb") as fh:
        head = fh.read(520)
    signature = b"\x89HDF\r\n\x1a\n"
    return head.startswith(b"MATLAB 7.3") or head[:8] == signature or head[512:520] == signature


@dataclass
class NamedArrays:
    """The numeric arrays of a ``.mat`` or HDF5 file (name -> array or h5py dataset, samples
    first), its scalar numbers (name -> float) and the attributes that apply to each array."""

    path: Path
    kind: str                                   # "MAT v5", "MAT v7.3", "HDF5"
    arrays: dict = field(default_factory=dict)
    numbers: dict = field(default_factory=dict)
    attributes: dict = field(default_factory=dict)  # array name -> {attribute: number}
    others: list = field(default_factory=list)   # what is not a numeric array (a struct, text)
    handle: object = None                        # the open h5py file, for streaming datasets

    def listing(self) -> str:
        """``gyro (4000, 3) int32, t (4000,) float64``: for messages."""
        parts = [f"{n} {tuple(a.shape)} {a.dtype}" for n, a in self.arrays.items()]
        parts += [f"{n} (scalar)" for n in self.numbers]
        parts += [f"{n} (not numeric)" for n in self.others]
        return ", ".join(parts) or "nothing"

    def _resolve(self, name: str) -> str | None:
        if name in self.arrays:
            return name
        key = name.strip("/")
        if key in self.arrays:
            return key
        tails = [n for n in self.arrays if n.split("/")[-1] == key]
        return tails[0] if len(tails) == 1 else None

    def choose(self, variable: str | None) -> tuple[str, object]:
        """The counts: ``variable`` (a name or an HDF5 path), else the array ``counts``, else the
        only numeric array that is neither a time, a truth nor a pickoff."""
        if variable is not None:
            name = self._resolve(variable)
            if name is None:
                raise InputError(f"{self.path}: no array {variable!r} ({self.kind}); it holds: "
                                 f"{self.listing()}")
            return name, self.arrays[name]
        name = self._resolve("counts")
        if name is not None:
            return name, self.arrays[name]
        candidates = [n for n, a in self.arrays.items() if a.shape and a.shape[0] > 1
                      and time_column_kind(n.split("/")[-1]) is None
                      and n.split("/")[-1] not in NOT_COUNTS]
        if len(candidates) == 1:
            return candidates[0], self.arrays[candidates[0]]
        if not candidates:
            raise InputError(f"{self.path}: no array of counts ({self.kind}); it holds: "
                             f"{self.listing()}; choose one with --variable NAME")
        raise InputError(f"{self.path}: several arrays could be the counts ({self.kind}): "
                         f"{self.listing()}; choose one with --variable NAME")

    def number(self, name: str, key: str) -> float | None:
        """The scalar ``key`` (e.g. ``fs``) for array ``name``: its own attribute or its groups'
        (HDF5), else the file's scalar of that name."""
        attrs = self.attributes.get(name, {})
        if key in attrs:
            return attrs[key]
        return self.numbers.get(key)

    def time_array(self, exclude: str) -> tuple[str, np.ndarray] | None:
        """The first array named as a time or sample number (not ``exclude``), whole."""
        for n, a in self.arrays.items():
            if n != exclude and time_column_kind(n.split("/")[-1]) is not None:
                return n, np.asarray(a[:])
        return None


def _as_samples(a: np.ndarray) -> np.ndarray:
    """A MATLAB vector as 1-D; matrices as they are (samples x axes)."""
    if a.ndim == 2 and 1 in a.shape:
        return a.reshape(-1)
    return a


def _scalar(a) -> float | None:
    a = np.asarray(a)
    if a.size != 1 or a.dtype.kind not in "iufb":
        return None
    v = float(a.reshape(()).item())
    return v if math.isfinite(v) else None


def _read_mat_v5(path: Path) -> NamedArrays:
    try:
        data = sio.loadmat(path, squeeze_me=False, mat_dtype=False)
    except NotImplementedError:  # v7.3: HDF5
        return _read_hdf5(path, matlab=True)
    except (ValueError, TypeError, OSError, EOFError, IndexError, KeyError) as e:
        if isinstance(e, PermissionError):
            raise
        raise InputError(f"{path}: not a readable .mat file ({type(e).__name__}: {e})") from None
    out = NamedArrays(path, "MAT v5")
    for name, value in data.items():
        if name.startswith("__"):
            continue
        a = np.asarray(value)
        if a.dtype.kind not in "iuf":
            out.others.append(name)
        elif a.size == 1:
            out.numbers[name] = _scalar(a)
        else:
            out.arrays[name] = _as_samples(a)
    return out


def _attribute_numbers(attrs) -> dict:
    out = {}
    for key in (*FS_NAMES, "counter_bits"):
        if key in attrs:
            v = _scalar(attrs[key])
            if v is not None:
                out[key] = v
    return out


def _read_hdf5(path: Path, matlab: bool = False) -> NamedArrays:
    kind = "MAT v7.3" if matlab else "HDF5"
    h5py = _h5py(path, "a MAT v7.3 file" if matlab else "an HDF5 file")
    try:
        handle = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: not a readable {kind} file ({e})") from None
    out = NamedArrays(path, kind, handle=None if matlab else handle)
    root = _attribute_numbers(handle.attrs)

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset) or name.startswith("#refs#"):
            return
        if obj.dtype.kind not in "iuf" or (matlab and obj.attrs.get("MATLAB_class") in
                                           (b"char", b"cell", b"struct", b"logical")):
            out.others.append(name)
            return
        if obj.size == 1:
            out.numbers[name.split("/")[-1]] = _scalar(obj[()])
            return
        attrs = dict(root)
        parts = name.split("/")
        for i in range(1, len(parts)):  # the groups' own, nearer ones last (they win)
            attrs.update(_attribute_numbers(handle["/".join(parts[:i])].attrs))
        attrs.update(_attribute_numbers(obj.attrs))
        out.attributes[name] = attrs
        # MATLAB writes column-major: its n x 3 matrix is a (3, n) dataset
        out.arrays[name] = _as_samples(np.asarray(obj[()]).T) if matlab else obj

    try:
        handle.visititems(visit)
    finally:
        if matlab:
            handle.close()
    for key, v in root.items():
        out.numbers.setdefault(key, v)
    return out


def open_named_arrays(path, kind: str | None = None) -> NamedArrays:
    """The arrays of ``path``: ``kind`` ``"mat"`` (v5 or v7.3, told apart by the file) or
    ``"h5"``; by default from the extension (``.mat``; ``.h5``, ``.hdf5``)."""
    path = Path(path)
    if kind is None:
        kind = "mat" if path.suffix.lower() == ".mat" else "h5"
    if kind == "mat":
        return _read_hdf5(path, matlab=True) if is_mat_v73(path) else _read_mat_v5(path)
    return _read_hdf5(path)
