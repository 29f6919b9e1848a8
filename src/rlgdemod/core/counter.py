"""Counter input: validation of counts and unwrapping of a fixed-width counter, streaming."""

from __future__ import annotations

import numpy as np

from rlgdemod.errors import InputError


# Up to this many readings a 1-D chunk is unwrapped on Python integers (CounterUnwrapper).
_SHORT = 32
_INT64_HALF = 1 << 63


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
        if raw.ndim == 1 and raw.shape[0] <= _SHORT:
            return self._process_short(raw)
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

    def _process_short(self, raw: np.ndarray) -> np.ndarray:
        """:meth:`process` of a short 1-D chunk on Python integers (NumPy's fixed cost per
        operation, about a microsecond, is most of the time of a few samples): the same steps
        and the same int64 wrap-around of the total."""
        full = 1 << self.bits
        half, mask = full >> 1, full - 1
        v = raw.tolist()
        prev = v[0] if self._last_raw is None else int(self._last_raw)
        total = v[0] if self._total is None else int(self._total)
        out = []
        for r in v:
            d = (r - prev) & mask
            total += d - full if d >= half else d
            out.append(total)
            prev = r
        if not (-_INT64_HALF <= min(out) and max(out) < _INT64_HALF):  # int64 wraps, as cumsum
            out = [(x + _INT64_HALF) % (2 * _INT64_HALF) - _INT64_HALF for x in out]
        self._last_raw = raw[-1].copy()
        self._total = np.int64(out[-1])
        return np.array(out, dtype=np.int64)


#: Largest count magnitude accepted: outputs are absolute float64 angles, exact to the pulse below it.
MAX_COUNT = 2**53

#: Most gyro axes (columns) one record may have: a record stored axes x samples reads as thousands
#: of axes of a few samples, each with its own filters and state.
MAX_AXES = 64


def check_layout(shape: tuple, where: str, whole_record: bool = True) -> None:
    """Refuse a 2-D record that cannot be samples x axes: more than :data:`MAX_AXES` columns, or
    (``whole_record``) more columns than rows, i.e. most likely stored axes x samples.

    Examples
    --------
    >>> check_layout((24000, 3), "rec.npy")
    >>> check_layout((3, 24000), "rec.npy")
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: rec.npy: shape (3, 24000) reads as 24000 axes of 3 samples; counts are samples x axes: transpose it (arr.T)
    """
    if len(shape) != 2:
        return
    n, m = int(shape[0]), int(shape[1])
    if m > n and (whole_record or m > MAX_AXES):
        raise InputError(f"{where}: shape {tuple(shape)} reads as {m} axes of {n} samples; counts "
                         f"are samples x axes: transpose it (arr.T)")
    if m > MAX_AXES:
        raise InputError(f"{where}: shape {tuple(shape)} reads as {m} axes (columns); at most "
                         f"{MAX_AXES} gyro axes are demodulated together: give fewer columns")


def _first_bad(bad: np.ndarray) -> tuple[int, int | None]:
    """Row and (for 2-D) column of the first True in ``bad``, in sample order."""
    if bad.ndim == 1:
        return int(np.argmax(bad)), None
    rows = bad.reshape(len(bad), -1)
    i = int(np.argmax(rows.any(axis=1)))
    return i, int(np.argmax(rows[i]))


def _place(where: str, first_sample: int, i: int, j: int | None, axis_names) -> str:
    """'where: sample K' or 'where: sample K, axis J' (or the axis's own name)."""
    text = f"{where}: sample {first_sample + i}"
    if j is not None:
        text += ", " + (axis_names[j] if axis_names is not None else f"axis {j}")
    return text


def _number(v) -> str:
    """A value as Python writes it: 0.00025, 3.5, 12345678.0, nan (not numpy's np.float64(...))."""
    v = float(v)
    return repr(v) if np.isfinite(v) else str(v)


def _check_range(a: np.ndarray, where: str, first_sample: int, axis_names=None) -> None:
    # compared as Python numbers: 2^53 cast to a float16 array's type overflowed with a warning
    if a.size and (float(a.max()) >= MAX_COUNT or float(a.min()) <= -MAX_COUNT):
        i, j = _first_bad(np.abs(a.astype(np.float64)) >= MAX_COUNT)
        raise InputError(f"{_place(where, first_sample, i, j, axis_names)} is beyond +-2^53 pulses, "
                         f"where the float64 output cannot hold whole pulses; subtract an offset "
                         f"first")


def as_counts(values, *, where: str = "counts", first_sample: int = 0,
              axis_names=None) -> np.ndarray:
    """Validate an array of counter samples and return it as int64, same shape.

    Counts must be numeric, finite and whole pulses (an interpolating counter's fractions should be
    scaled to integer units first); float32 counts must lie within +-2^24 (float16: +-2^11), below
    which the type holds every whole number exactly. ``where`` names the source in messages;
    ``first_sample`` is the index of values[0] in the whole record, so that messages name the
    sample in the record; ``axis_names`` names the columns of a 2-D array in messages (default
    ``axis 0``, ``axis 1``...).

    Examples
    --------
    >>> as_counts(np.array([[1.0, 2.0], [3.0, np.inf]]), where="rec.npy")
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: rec.npy: sample 1, axis 1 is inf (counts must be finite)
    """
    a = np.asarray(values)
    if a.dtype.kind in "iu":
        if a.dtype.itemsize == 8:
            _check_range(a, where, first_sample, axis_names)
        return a.astype(np.int64, copy=False)
    if a.dtype.kind == "b" or a.dtype.kind not in "f":
        raise InputError(f"{where}: counts must be numbers (integer or float), got dtype {a.dtype}")
    bad = ~np.isfinite(a)
    if bad.any():
        i, j = _first_bad(bad)
        value = a[i] if j is None else a.reshape(len(a), -1)[i, j]
        raise InputError(f"{_place(where, first_sample, i, j, axis_names)} is {_number(value)} "
                         f"(counts must be finite)")
    exact_bits = np.finfo(a.dtype).nmant + 1  # float32: 24, float16: 11
    # From 2**exact_bits on, a value may be a neighbouring count rounded (2**24 + 1 reads 2**24).
    if exact_bits < 53 and a.size and (a.max() >= 2.0**exact_bits or a.min() <= -2.0**exact_bits):
        i, j = _first_bad(np.abs(a.astype(np.float64)) >= 2.0**exact_bits)
        value = a[i] if j is None else a.reshape(len(a), -1)[i, j]
        raise InputError(f"{_place(where, first_sample, i, j, axis_names)} is {_number(value)}, "
                         f"at or beyond +-2^{exact_bits} ({2**exact_bits}), where {a.dtype} no "
                         f"longer holds every whole number (the count may have been rounded); "
                         f"save the counts as int64 or float64")
    _check_range(a, where, first_sample, axis_names)
    frac = a != np.floor(a)
    if frac.any():
        i, j = _first_bad(frac)
        value = a[i] if j is None else a.reshape(len(a), -1)[i, j]
        raise InputError(f"{_place(where, first_sample, i, j, axis_names)} is not a whole number "
                         f"of pulses ({_number(value)}); scale an interpolating counter to integer "
                         f"units first")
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
    return truth - counter_turns(truth[:1], first_counts, bits)


def counter_turns(first_truth, first_counts, bits: int | None):
    """The whole counter turns (pulses) :func:`truth_on_counter_scale` takes off a truth whose
    first sample is ``first_truth``: for a truth shifted a block at a time. 0 for no width.

    >>> float(counter_turns(np.array(70000.25), np.array(4464), 16))
    65536.0
    """
    if not bits or bits >= 64:
        return 0.0
    turn = float(2 ** int(bits))
    return np.round((np.asarray(first_truth, dtype=np.float64)
                     - np.asarray(first_counts, dtype=np.float64)) / turn) * turn
