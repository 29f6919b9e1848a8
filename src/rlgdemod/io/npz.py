"""``.npz`` archives: opening one with a clear error, reading a named array or scalar, and the
extras a ``.npz`` from ``rlgdemod simulate`` carries beside its counts (:func:`npz_metadata`).
"""

from __future__ import annotations

import json
import math
import tokenize
import zipfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.io.checks import counter_bits_value

__all__ = ["npy_header", "NpzMetadata", "npz_metadata", "read_npz_metadata", "open_npz", "npz_array",
           "npz_number", "npz_scalar"]


# What reading one member of an archive can raise on a damaged or foreign file: a bad CRC or a cut
# archive (BadZipFile, EOFError, zlib.error), a bad .npy header (ValueError, a negative shape's
# OverflowError; numpy parses the header dict with the tokenizer: TokenError, SyntaxError, and a
# TypeError or KeyError for a dict of the wrong shape), an object array (ValueError: needs pickle).
MEMBER_ERRORS = (ValueError, OverflowError, EOFError, OSError, zipfile.BadZipFile, zlib.error,
                  NotImplementedError, SyntaxError, tokenize.TokenError, TypeError, KeyError)


def npy_header(fh):
    """``(shape, fortran_order, dtype)`` of the ``.npy`` array that file object ``fh`` is at, which
    is left at the array's data; None for a format version other than 1.0 and 2.0 (what rlgdemod
    and NumPy write; the caller then reads the array whole). numpy's own errors pass through."""
    read = {(1, 0): np.lib.format.read_array_header_1_0,
            (2, 0): np.lib.format.read_array_header_2_0}.get(np.lib.format.read_magic(fh))
    return None if read is None else read(fh)


def magic(path) -> bytes:
    with open(path, "rb") as fh:
        return fh.read(6)


def check_zip(path) -> None:
    """A file that starts as a zip must be a readable one before np.load opens it (np.load leaves
    the file open when zipfile refuses it)."""
    if magic(path).startswith(b"PK"):
        try:
            with zipfile.ZipFile(path) as zf:  # closes the file when it refuses it
                zf.namelist()
        except (zipfile.BadZipFile, OSError, ValueError, EOFError, NotImplementedError) as e:
            if isinstance(e, PermissionError):
                raise
            raise InputError(f"{path}: not a readable .npz archive (a damaged or cut zip file: "
                             f"{e})") from None


def npz_member(z, name: str, path, value_error: str | None = None) -> np.ndarray:
    """Array ``name`` of an open archive, or an InputError naming the file and the member
    (``value_error``: what to say of a ValueError, e.g. an object array, instead)."""
    try:
        a = z[name]
    except PermissionError:
        raise
    except ValueError as e:
        if value_error is None:
            raise InputError(f"{path}: array '{name}' cannot be read: the archive is damaged or "
                             f"the member is not a plain .npy array ({e})") from None
        raise InputError(f"{path}: {value_error} ({e})") from None
    except MEMBER_ERRORS as e:
        raise InputError(f"{path}: array '{name}' cannot be read: the archive is damaged or the "
                         f"member is not a plain .npy array ({type(e).__name__}: {e})") from None
    if not isinstance(a, np.ndarray):  # a member that is not .npy data comes back as bytes
        raise InputError(f"{path}: member '{name}' of the archive is not an array (.npy data)")
    return a


def npz_scalar(z, name: str, path, kind):
    """One number of an archive: ``kind`` of it (float), or the value itself for ``kind`` None."""
    a = np.asarray(npz_member(z, name, path, value_error=f"'{name}' must be one number"))
    try:
        if a.size != 1 or a.dtype.kind not in "iufb":
            raise ValueError
        v = a.reshape(()).item()
        v = kind(v) if kind is not None else v
    except (TypeError, ValueError, OverflowError):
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
    >>> from rlgdemod.io.npz import npz_metadata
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
        check_zip(path)
        z = np.load(path, allow_pickle=False)
    except PermissionError:
        raise InputError(f"{path}: permission denied") from None
    except MEMBER_ERRORS as e:
        raise InputError(f"{path}: not a readable .npz archive ({type(e).__name__}: {e})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):  # a .npy under another name: one array
        raise InputError(f"{path}: not a .npz archive (it holds a single array)")
    with z:
        return read_npz_metadata(z, path, read_truth)


def read_npz_metadata(z, path, read_truth: bool) -> NpzMetadata:
    """:func:`npz_metadata` of an archive already open (``np.load``'s NpzFile)."""
    fs = npz_scalar(z, "fs", path, float) if "fs" in z.files else None
    counter_bits = None
    if "counter_bits" in z.files:
        counter_bits = counter_bits_value(npz_scalar(z, "counter_bits", path, None), str(path))
    pulse_arcsec = None
    if "params_json" in z.files:
        try:
            value = json.loads(str(z["params_json"])).get("pulse_arcsec")
        except PermissionError:
            raise
        except (AttributeError, *MEMBER_ERRORS):  # not JSON, not a JSON object, unreadable
            value = None
        pulse_arcsec = float(value) if isinstance(value, (int, float)) else None
    truth = None
    if read_truth and "truth" in z.files:
        try:
            truth = np.asarray(npz_member(z, "truth", path, value_error="array 'truth' is not "
                                          "numeric"), dtype=np.float64)
        except (ValueError, TypeError) as e:  # e.g. text, or an object array (needs pickle)
            raise InputError(f"{path}: array 'truth' is not numeric ({e})") from None
    return NpzMetadata(fs=fs, counter_bits=counter_bits, pulse_arcsec=pulse_arcsec, truth=truth)


def open_npz(path: Path):
    try:
        return np.load(path, allow_pickle=False)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise InputError(f"{path}: cannot read as .npz ({exc})") from None


def npz_array(path: Path, data, name: str, required: bool = True) -> np.ndarray | None:
    if name not in data.files:
        if not required:
            return None
        raise InputError(f"{path}: no array '{name}' (has: {', '.join(data.files) or 'none'})")
    try:
        arr = data[name]
    except ValueError as exc:
        raise InputError(f"{path}: array '{name}' cannot be read ({exc})") from None
    return arr


def npz_number(path: Path, data, names: tuple[str, ...]) -> float | None:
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
