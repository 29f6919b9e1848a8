"""The checks every reader here makes, with messages that name the file: it exists and is a
file, an array is finite numbers, a counter width is whole and from 2 to 64; and the plausibility
checks that turn a misread file into a clear error or warning instead of a wrong result: readings
a given counter width cannot hold (:func:`check_fits_width`), jumps of a counter's width in counts
said to be unwrapped (:func:`wrap_width`), steps no gyro makes (:func:`check_steps`), a detected
dither no gyro has (:func:`dither_findings`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError

__all__ = ["check_file", "float_array", "check_counter_bits", "check_fits_width", "wrap_width",
           "wrap_error", "check_steps", "dither_findings", "MAX_MEDIAN_STEP"]


def counter_bits_value(value, where: str) -> int:
    """A stored counter width (an .npz's ``counter_bits``, a CSV's ``# counter_bits=`` comment) as
    an int, by the one rule of every reader: a whole number from 2 to 64 (``16``, ``16.0``, an
    integer array of one element); anything else, ``3.5``, ``inf``, ``99``, text, an InputError
    starting with ``where``.

    >>> counter_bits_value("16.0", "rec.csv")
    16
    >>> counter_bits_value(3.5, "rec.npz")
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: rec.npz: counter_bits must be a whole number from 2 to 64, got 3.5
    """
    v = value
    if isinstance(v, (str, bytes)):
        text = v.decode() if isinstance(v, bytes) else v
        try:
            v = int(text)
        except ValueError:
            try:
                v = float(text)
            except ValueError:
                v = text
    if isinstance(v, (float, np.floating)) and math.isfinite(v) and float(v).is_integer():
        v = int(v)
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) or not 2 <= v <= 64:
        shown = _number_text(value)
        raise InputError(f"{where}: counter_bits must be a whole number from 2 to 64, got {shown}")
    return int(v)


def _number_text(value) -> str:
    if isinstance(value, (float, np.floating)):
        return repr(float(value)) if math.isfinite(value) else str(float(value))
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value) if isinstance(value, str) else repr(value)


def check_counter_bits(bits, path) -> None:
    if isinstance(bits, bool) or not isinstance(bits, (int, np.integer)) or not 2 <= bits <= 64:
        raise InputError(f"{path}: counter_bits must be a whole number from 2 to 64, got {bits!r}")


def check_file(path: Path) -> None:
    """InputError unless ``path`` is an existing file (not a folder)."""
    if not path.exists():
        raise InputError(f"{path}: no such file")
    if path.is_dir():
        raise InputError(f"{path}: is a directory, expected a file")


def float_array(path: Path, what: str, arr: np.ndarray, *, finite: bool = True) -> np.ndarray:
    """``arr`` as float64; InputError naming ``path`` and ``what`` (and with ``finite``, the first
    non-finite sample and axis) if it is not numbers."""
    if arr.dtype.kind not in "biuf":
        raise InputError(f"{path}: {what} is not numeric (dtype {arr.dtype})")
    arr = arr.astype(np.float64)
    if not finite:
        return arr
    bad = ~np.isfinite(arr)
    if bad.any():
        flat = bad.reshape(arr.shape[0], -1) if arr.ndim else bad.reshape(1, 1)
        i = int(np.flatnonzero(flat.any(axis=1))[0])
        where = f"sample {i}"
        if arr.ndim == 2:
            where += f", axis {int(np.flatnonzero(flat[i])[0])}"
        raise InputError(f"{path}: {what} has a non-finite value at {where}")
    return arr


# --------------------------------------------------------------------------------------------------
# plausibility: what no gyro's counter does, said before it becomes a silent wrong result

#: No gyro's counter moves this many pulses a sample, typically (the median step): 1e5 pulses at
#: 0.466 arcsec and 2 kHz is 26 000 deg/s.
MAX_MEDIAN_STEP = 1e5

#: Real gyros' dither (/work/shared/DOMAIN.md: 260-450 Hz in open firmware, small gyros up to about
#: 800 Hz; 100-500 arcsec peak, some hundreds of pulses): outside these, a detected "dither" is
#: most likely a misread file. Hz, Hz, pulses, pulses.
DITHER_MIN_HZ, DITHER_MAX_HZ = 200.0, 1000.0
DITHER_MAX_PULSES, DITHER_MIN_PULSES = 1e5, 1.0


def counter_range(bits: int) -> tuple[int, int]:
    """The readings a ``bits``-wide counter gives, signed or unsigned: -2^(bits-1) to 2^bits-1."""
    return -(1 << (bits - 1)), (1 << bits) - 1


def check_fits_width(raw: np.ndarray, bits: int, why: str, where: str, first_sample: int) -> None:
    """InputError when a reading is outside what a ``bits``-wide counter can give (``why``: where
    the width comes from, e.g. "counter_bits given")."""
    if bits >= 64 or raw.size == 0:
        return
    lo, hi = counter_range(bits)
    bad = (raw < lo) | (raw > hi)
    if not bad.any():
        return
    flat = bad.reshape(raw.shape[0], -1)
    i = int(np.flatnonzero(flat.any(axis=1))[0])
    v = int(raw.reshape(raw.shape[0], -1)[i][flat[i]][0])
    need = _bits_for(int(raw.min()), int(raw.max()))
    article = "an" if str(bits)[0] == "8" or bits in (11, 18) else "a"
    raise InputError(f"{where}: sample {first_sample + i} is {v}, which {article} {bits}-bit "
                     f"counter cannot read ({lo} to {hi}; {why}): these counts need at least "
                     f"{need} bits; give the counter's real width with --counter-bits, or "
                     f"--counter-bits 64 if they are already unwrapped")


def _bits_for(lo: int, hi: int) -> int:
    """The fewest bits whose counter (signed or unsigned) reads every value from lo to hi."""
    for b in range(2, 64):
        r = counter_range(b)
        if (lo >= 0 and hi <= r[1]) or (lo >= r[0] and hi < (1 << (b - 1))):
            return b
    return 64


def wrap_width(raw: np.ndarray, previous: np.ndarray | None) -> tuple[int, int, int] | None:
    """``(bits, sample, jump)`` when readings that were not unwrapped look like a ``bits``-wide
    counter that wraps: every value fits in ``bits`` (8 or more), some step is at least half that
    counter's range, and modulo 2^bits every step is below a quarter of it; else None.
    ``previous``: the reading before ``raw[0]`` (from the chunk before), or None."""
    if raw.shape[0] + (previous is not None) < 2:
        return None
    z = raw.reshape(raw.shape[0], -1).astype(np.int64)
    if previous is not None:
        z = np.concatenate([np.asarray(previous, np.int64).reshape(1, -1), z])
    bits = _bits_for(int(z.min()), int(z.max()))
    if not 8 <= bits < 64:
        return None
    steps = np.diff(z, axis=0)
    big = np.abs(steps) >= (1 << (bits - 1))
    if not big.any():
        return None
    shift = 64 - bits
    wrapped = (steps << shift) >> shift
    if np.abs(wrapped).max() >= (1 << (bits - 2)):
        return None
    i = int(np.flatnonzero(big.any(axis=1))[0])
    return bits, i + (previous is None), int(steps[i][big[i]][0])


def wrap_error(where: str, found: tuple[int, int, int], first_sample: int) -> InputError:
    bits, i, jump = found
    article = "an" if str(bits)[0] == "8" or bits in (11, 18) else "a"
    return InputError(f"{where}: the counts jump by {jump} at sample {first_sample + i - 1} to "
                      f"{first_sample + i}, and every value fits in {bits} bits: {article} "
                      f"{bits}-bit counter that wraps; give --counter-bits {bits} (or --counter-bits 64 if "
                      f"the jumps are real)")


def check_steps(counts: np.ndarray, where: str, raw_dump: bool) -> None:
    """InputError when the counts' median step is beyond :data:`MAX_MEDIAN_STEP` on some axis:
    not one gyro counter's readings (axes interleaved, the wrong word size or byte order, the
    wrong column)."""
    z = counts.reshape(counts.shape[0], -1)
    if z.shape[0] < 3:
        return
    med = np.median(np.abs(np.diff(z, axis=0)), axis=0)
    if not (med > MAX_MEDIAN_STEP).any():
        return
    j = int(np.argmax(med > MAX_MEDIAN_STEP))
    axis = f" (axis {j})" if z.shape[1] > 1 else ""
    hint = ("several axes interleaved (--axes N), or the wrong word size or byte order "
            "(--format, --byte-order)?" if raw_dump else "the right column or variable "
            "(--column, --variable)? several axes in one column?")
    raise InputError(f"{where}{axis}: the counts step by a median of {med[j]:.3g} pulses a sample, "
                     f"which no gyro's counter does (under {MAX_MEDIAN_STEP:.0e}): is the file "
                     f"read right: {hint}")


def _interleaved_axes(hz: float, fs: float) -> int | None:
    """N when ``hz`` is fs/N (3 <= N <= 8, to 0.2 %) and faster than the small gyros' 800 Hz:
    what N axes read as one show (their dither steps alternate every N samples)."""
    for n in range(3, 9):
        if abs(hz - fs / n) <= 0.002 * fs / n and hz > 800.0:
            return n
    return None


def dither_findings(settings: list, where: str, *, raw_dump: bool = False) -> list[str]:
    """Check each gyro's detected dither (``settings[i]["autoconfig"]``) against what real gyros
    have: in a raw dump, a frequency of fs/N (N = 3 to 8, above 800 Hz: N axes read as one) is an
    InputError that names ``--axes N``; an amplitude beyond :data:`DITHER_MAX_PULSES` is an InputError; a frequency outside
    :data:`DITHER_MIN_HZ` .. :data:`DITHER_MAX_HZ` or an amplitude under
    :data:`DITHER_MIN_PULSES` is a warning, returned (one line each). Settings without a
    detection (``--dither-hz`` given) are not checked: that is the override.

    >>> dither_findings([{"autoconfig": {"dither_hz_found": 1333.3,
    ...                   "dither_amplitude_pulses": 400.0}}], "rec.i32")
    ['rec.i32: the dither found at 1333.3 Hz (400 pulses) is faster than gyros dither (200 to 1000 Hz): is the file read right? is --column the counts? if it is, give --dither-hz 1333.3 to say so']
    """
    out = []
    for i, s in enumerate(settings):
        auto = s.get("autoconfig") if isinstance(s, dict) else None
        if not auto or "dither_hz_found" not in auto:
            continue
        hz, amp = float(auto["dither_hz_found"]), float(auto["dither_amplitude_pulses"])
        gyro = f" (gyro {i})" if len(settings) > 1 else ""
        found = f"{where}{gyro}: the dither found at {hz:.5g} Hz ({amp:.3g} pulses)"
        hint = ("are several axes interleaved (--axes N), or the word size or byte order wrong "
                "(--format, --byte-order)?" if raw_dump else "is --column the counts?")
        fs = s.get("fs_hz")
        axes = _interleaved_axes(hz, fs) if raw_dump and fs else None
        if axes is not None:
            raise InputError(f"{found} is fs/{axes} ({fs:g}/{axes} Hz), the mark of {axes} axes "
                             f"interleaved in one dump: give --axes {axes} (or, if it is one "
                             f"gyro's dither, --dither-hz {hz:.5g})")
        if amp > DITHER_MAX_PULSES:
            raise InputError(f"{found} is larger than any gyro's ({DITHER_MAX_PULSES:.0e} pulses "
                             f"at most): is the file read right? {hint} if it is, give "
                             f"--dither-hz {hz:.5g}")
        if not DITHER_MIN_HZ <= hz <= DITHER_MAX_HZ:
            side = "faster" if hz > DITHER_MAX_HZ else "slower"
            out.append(f"{found} is {side} than gyros dither ({DITHER_MIN_HZ:g} to "
                       f"{DITHER_MAX_HZ:g} Hz): is the file read right? {hint} if it is, give "
                       f"--dither-hz {hz:.5g} to say so")
        elif amp < DITHER_MIN_PULSES:
            out.append(f"{found} is smaller than a gyro's mechanical dither (a pulse or more): "
                       f"is it the dither? give --dither-hz to say so")
    return out
