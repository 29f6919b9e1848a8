"""Counter input: validation of counts and unwrapping of a fixed-width counter, streaming."""

from __future__ import annotations

import numpy as np

from .errors import InputError


class CounterUnwrapper:
    """Undo a ``bits``-wide two's-complement counter's wrap-around, chunk by chunk.

    Consecutive readings are differenced modulo ``2**bits`` into the signed range (so each step must
    be below half the counter's range, as in every gyro readout) and summed into a 64-bit count that
    starts at the first reading.

    Examples
    --------
    >>> u = CounterUnwrapper(16)
    >>> u.process(np.array([32766, 32767, -32768, -32767])).tolist()
    [32766, 32767, 32768, 32769]
    >>> u.process(np.array([-32766])).tolist()
    [32770]
    >>> CounterUnwrapper(8).process(np.array([[126, 0], [-128, -1], [-126, 1]])).tolist()
    [[126, 0], [128, -1], [130, 1]]
    """

    def __init__(self, bits: int):
        try:
            whole = not isinstance(bits, bool) and float(bits).is_integer()
        except (TypeError, ValueError, OverflowError):
            whole = False
        if not whole or not 2 <= int(bits) <= 64:
            raise InputError(f"counter_bits must be a whole number from 2 to 64, got {bits!r}")
        self.bits = int(bits)
        self.reset()

    def reset(self) -> None:
        self._last_raw: np.ndarray | None = None  # previous reading, per axis
        self._total: np.ndarray | None = None     # previous unwrapped count, per axis

    def process(self, raw: np.ndarray) -> np.ndarray:
        """Unwrap the next readings, shape (n,) or (n, axes); state carries to the next call."""
        raw = np.asarray(raw, dtype=np.int64)
        if raw.shape[0] == 0 or self.bits == 64:
            return raw.copy()
        shift = 64 - self.bits
        prev = np.empty_like(raw)
        prev[0] = raw[0] if self._last_raw is None else self._last_raw
        prev[1:] = raw[:-1]
        # The difference's low `bits` bits, sign-extended: the signed step in [-2**(bits-1),
        # 2**(bits-1)). Shifts rather than % 2**bits, which does not fit in int64 at 63 bits.
        step = ((raw - prev) << shift) >> shift
        start = raw[0] if self._total is None else self._total
        out = np.cumsum(step, axis=0) + start
        self._last_raw = raw[-1].copy()
        self._total = out[-1].copy()
        return out


#: Largest count magnitude accepted: outputs are absolute float64 angles, exact to the pulse below it.
MAX_COUNT = 2**53


def _check_range(a: np.ndarray, where: str, first_sample: int) -> None:
    if a.size and (a.max() >= MAX_COUNT or a.min() <= -MAX_COUNT):
        big = np.abs(a.astype(np.float64)) >= MAX_COUNT
        i = int(np.argmax(big.reshape(len(a), -1).any(axis=1)))
        raise InputError(f"{where}: sample {first_sample + i} is beyond +-2^53 pulses, where the "
                         f"float64 output cannot hold whole pulses; subtract an offset first")


def as_counts(values, *, where: str = "counts", first_sample: int = 0) -> np.ndarray:
    """Validate an array of counter samples and return it as int64, same shape.

    Counts must be numeric, finite and whole pulses (an interpolating counter's fractions should be
    scaled to integer units first). ``where`` names the source in messages; ``first_sample`` is the
    index of values[0] in the whole record, so that messages name the sample in the record.
    """
    a = np.asarray(values)
    if a.dtype.kind in "iu":
        if a.dtype.itemsize == 8:
            _check_range(a, where, first_sample)
        return a.astype(np.int64, copy=False)
    if a.dtype.kind == "b" or a.dtype.kind not in "f":
        raise InputError(f"{where}: counts must be numbers (integer or float), got dtype {a.dtype}")
    bad = ~np.isfinite(a)
    if bad.any():
        flat = int(np.argmax(bad.reshape(len(a), -1).any(axis=1))) if a.ndim > 1 else int(np.argmax(bad))
        value = a[flat] if a.ndim == 1 else a[flat][~np.isfinite(a[flat])][0]
        raise InputError(f"{where}: sample {first_sample + flat} is {value} (counts must be finite)")
    _check_range(a, where, first_sample)
    frac = a != np.floor(a)
    if frac.any():
        flat = int(np.argmax(frac.reshape(len(a), -1).any(axis=1))) if a.ndim > 1 else int(np.argmax(frac))
        raise InputError(f"{where}: sample {first_sample + flat} is not a whole number of pulses "
                         f"({a[flat]!r}); scale an interpolating counter to integer units first")
    return a.astype(np.int64)


def truth_on_counter_scale(truth: np.ndarray, first_counts: np.ndarray, bits: int | None) -> np.ndarray:
    """Shift a truth by whole counter turns (2**bits) onto the scale of unwrapped counts.

    Unwrapping starts from the first (wrapped) reading, so a simulated truth, which is not wrapped,
    can lie a whole number of turns away; ``first_counts`` is the unwrapped first sample (per axis).

    Examples
    --------
    >>> truth_on_counter_scale(np.array([70000.25, 70001.0]), np.array(4464), 16).tolist()
    [4464.25, 4465.0]
    """
    truth = np.asarray(truth, dtype=np.float64)
    if not bits or bits >= 64:
        return truth
    turn = float(2 ** int(bits))
    return truth - np.round((truth[:1] - np.asarray(first_counts, dtype=np.float64)) / turn) * turn
