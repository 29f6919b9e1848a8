"""A stream's bookkeeping (:class:`Stream`: samples seen, times, divergence) and its fast path
for short chunks (:class:`FastPath`: one C call per chunk)."""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.api.channels import UNSTABLE_BURST_S
from rlgdemod.api.checks import GRID_TOLERANCE_SAMPLES, MAX_GAP_SAMPLES, check_out
from rlgdemod.core.binding import BlockBuffers
from rlgdemod.core.counter import MAX_COUNT
from rlgdemod.errors import InputError
from rlgdemod.result import DemodResult, grid_anchor, grid_numbers

# --------------------------------------------------------------------------------------------------
# the stream


class Stream:
    """Where the stream is: the samples seen since the start (or reset), and whether a method has
    diverged, after which every chunk is refused with the same sample number until reset."""

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.samples_seen = 0
        self.last_number: int | None = None  # the last sample number seen (t), across chunks
        # times in seconds: the grid is the first time's, t_first + k / fs (a logger's clock
        # starts anywhere); the first time's sample number round(t_first fs), and what it leaves,
        # the grid's offset from k / fs (s, within half a sample)
        self.t_first: float | None = None
        self.n_first = 0
        self.time_offset_s = 0.0
        self.diverged: str | None = None

    def check_open(self, where: str) -> None:
        if self.diverged is not None:
            raise InputError(f"{where}: {self.diverged}; no further chunks: call reset() to start "
                             f"a new record")

    def advance(self, outs: list, channels: list, n: int, method: str, where: str,
                whole_record: bool, numbers: np.ndarray | None) -> None:
        """Count ``n`` samples; an InputError if a gyro's stripper kept blowing up (settings
        unstable for the record) or its angle is not finite: never hand out NaN as an angle."""
        # a whole record given at once: a burst over half of it is not one bad sample either
        whole = n if (whole_record and self.samples_seen == 0) else None
        for i, ch in enumerate(channels):
            k = ch.unstable_since(whole)
            if k is not None:  # not one bad sample: the settings, for this record
                self.samples_seen += n
                self.diverged = (f"method {method!r} diverged (gyro {i}): its stripper kept "
                                 f"blowing up, re-initialised from the data "
                                 f"{ch.settings['recoveries']} times in a burst of more than "
                                 f"{UNSTABLE_BURST_S:g} s (or half the record) from sample {k}")
                raise InputError(f"{where}: {self.diverged}; its settings are unstable for this "
                                 f"record")
        for i, o in enumerate(outs):
            bad = ~np.isfinite(o[0])
            if bad.any():
                k = self.samples_seen + int(np.argmax(bad))
                self.samples_seen += n  # the state has moved on (to NaN)
                self.diverged = (f"method {method!r} gave a non-finite output at sample {k} "
                                 f"(gyro {i}: zero_lag is not finite from there)")
                raise InputError(f"{where}: {self.diverged}; the core should have re-initialised "
                                 f"it (please report this, with the record)")
        self.samples_seen += n
        if numbers is not None and numbers.size:
            self.last_number = int(numbers[-1])

    def check_times(self, t, n: int, where: str, fs: float):
        """``t`` as (samples missing before each sample, int64; the sample numbers), or (None, None)."""
        if t is None:
            if self.last_number is not None:
                raise InputError(f"{where}: the stream's earlier chunks had times (t); give them "
                                 f"with every chunk")
            return None, None
        if self.samples_seen and self.last_number is None:
            raise InputError(f"{where}: times (t) given from the middle of a stream; give them "
                             f"from its first chunk on (or reset() first)")
        arr = np.asarray(t)
        if arr.ndim != 1 or arr.shape[0] != n:
            raise InputError(f"{where}: t has shape {arr.shape}, the counts {n} samples: one time "
                             f"per sample")
        first = self.samples_seen
        if arr.dtype.kind in "iu":
            numbers = arr.astype(np.int64)
        elif arr.dtype.kind == "f":
            bad = ~np.isfinite(arr)
            if bad.any():
                raise InputError(f"{where}: sample {first + int(np.argmax(bad))}: time t is not "
                                 f"finite")
            arr = arr.astype(np.float64)
            if self.t_first is None and self.last_number is None and n:
                self.t_first = float(arr[0])
                self.n_first, self.time_offset_s = grid_anchor(self.t_first, fs)
            t_first = 0.0 if self.t_first is None else self.t_first
            numbers, miss = grid_numbers(arr, t_first, self.n_first, fs)
            # a time is only as exact as float64 holds it (a Unix time: 0.24 us)
            tol = GRID_TOLERANCE_SAMPLES + 2.0 * fs * np.spacing(
                max(abs(t_first), float(np.max(np.abs(arr)))) if n else 0.0)
            off = np.abs(miss) > tol
            if off.any():
                i = int(np.argmax(off))
                raise InputError(f"{where}: sample {first + i}: time {float(arr[i]):.9g} s is "
                                 f"{miss[i]:+.3f} samples off the sample grid "
                                 f"t0 + k / fs (t0 = {t_first:.9g} s, the first sample's time; "
                                 f"fs = {fs:g} Hz): irregular sampling is not bridged (times "
                                 f"rounded coarser than {GRID_TOLERANCE_SAMPLES:g} sample on a "
                                 f"steady sample clock: give sample numbers instead)")
        else:
            raise InputError(f"{where}: t must be times in seconds (floats) or sample numbers "
                             f"(integers), got dtype {arr.dtype}")
        step = np.diff(numbers) if self.last_number is None else np.diff(
            np.concatenate([[self.last_number], numbers]))
        gaps = np.zeros(n, dtype=np.int64)
        if step.size:
            if (step < 1).any():
                i = int(np.argmax(step < 1)) + (1 if self.last_number is None else 0)
                raise InputError(f"{where}: sample {first + i}: time does not increase (sample "
                                 f"number {int(numbers[i])} after {int(numbers[i - 1]) if i else self.last_number})")
            if (step - 1 > MAX_GAP_SAMPLES).any():
                i = int(np.argmax(step - 1 > MAX_GAP_SAMPLES))
                j = i + (1 if self.last_number is None else 0)
                raise InputError(f"{where}: sample {first + j}: {int(step[i]) - 1} samples are "
                                 f"missing before it, more than the {MAX_GAP_SAMPLES} bridged by "
                                 f"prediction")
            gaps[n - step.size:] = step - 1
        return np.ascontiguousarray(gaps), numbers



# --------------------------------------------------------------------------------------------------
# the fast path: a short chunk in one C call

#: Chunks of up to this many samples go through a gyro's kept buffers (one C call on addresses
#: taken once); longer ones take the general path, whose fixed cost is small beside their own.
SMALL_CHUNK = 4096

# Up to this many samples a chunk's checks run on a Python list: a NumPy reduction has a fixed
# cost of about a microsecond, a short list's min() and max() a fraction of it.
_LIST_CHECK = 32

_INT64 = np.dtype(np.int64)
_FLOAT64 = np.dtype(np.float64)


# The block new results of the fast path are cut from, bytes (a result keeps its block alive).
_RESULT_BLOCK_BYTES = 32768


class ResultRows:
    """New results' arrays for chunks of ``n`` samples, cut from one block of many at a time.

    The block holds ``rows`` results, each laid out as :class:`BlockBuffers` lays out one chunk
    (zero_lag, fir, stripped, gains, rejected), and each field's arrays are views made for the
    whole block at once, so that a result's arrays are one index each (a slice, a reshape and a
    view cost several times more) and the core writes its outputs straight into its row: no copy.
    A result keeps its block alive (at most :data:`_RESULT_BLOCK_BYTES`, or one result).
    """

    def __init__(self, n: int):
        self.n, self.words = n, BlockBuffers.words(n)
        self.rows = max(1, _RESULT_BLOCK_BYTES // (8 * self.words))
        self.next = self.rows  # the first take() cuts a block

    def _cut(self) -> None:
        n, rows = self.n, self.rows
        block = np.empty((rows, self.words))
        self.zero_lag, self.fir, self.stripped = block[:, :n], block[:, n:2 * n], block[:, 2 * n:3 * n]
        self.gains = block[:, 3 * n:5 * n].reshape(rows, n, 2)
        self.rejected = block.view(np.bool_)[:, 40 * n:41 * n]
        self.flat = memoryview(block).cast("B").cast("d")  # for the finite check
        self.base, self.next = block.ctypes.data, 0

    def take(self) -> tuple[int, tuple]:
        """The next row, and where its zero_lag, fir, stripped, gains and rejected go."""
        if self.next == self.rows:
            self._cut()
        i = self.next
        self.next = i + 1
        b, n = self.base + 8 * self.words * i, self.n
        return i, (b, b + 8 * n, b + 16 * n, b + 24 * n, b + 40 * n)


class FastPath:
    """:meth:`Demodulator.process` for the common case, at the cost of one C call: one gyro (its
    readings unwrapped first with ``counter_bits``), a well-formed chunk (a 1-D int64 NumPy array of 1 to :data:`SMALL_CHUNK` counts within
    +-2^53, a finite float64 pickoff of its shape when the method takes one, no ``t``) on a
    stream that has started, has not diverged and has no times.

    The counts (and pickoff) are copied into the gyro's kept buffers
    (:class:`rlgdemod.core.binding.BlockBuffers`) and run by the core's block function bound to
    their addresses; the outputs go straight into a new result's row of a block
    (:class:`ResultRows`) or into an ``out=`` result's arrays (their addresses taken once for that
    result). The checks
    that the general path makes on every chunk are made here too, on what costs least for a short
    chunk; what fails one of them, and anything else, returns None *before* the core has moved:
    the general path then takes the chunk, and says what is wrong with it. After the call, a
    non-finite output or a recovery goes through the general path's bookkeeping
    (:meth:`Stream.advance`), which names the sample.
    """

    def __init__(self, channel, stream: Stream, result: dict, pickoff: bool,
                 capacity: int = SMALL_CHUNK):
        self.channel, self.stream, self.pickoff = channel, stream, pickoff
        self.buffers = BlockBuffers(capacity)
        self.capacity = capacity
        self.run = channel.core.block_call(self.buffers, pickoff)
        # a wrapping counter's readings unwrapped as the general path does (after the checks)
        self.unwrap = None if channel.unwrapper is None else channel.unwrapper.process
        self.bound = None  # (out, n, the addresses of its arrays): the last out= written into
        self.rows = ResultRows(1)  # for the chunk size of the latest call
        self.tracks = (channel.settings, [channel.settings])
        r = result
        self.fixed = (r["fs"], r["delay"], r["method"], tuple(r["gain_names"]))

    def process(self, chunk: np.ndarray, pickoff, out, where: str):
        """The chunk's DemodResult, or None (nothing done): the general path's case."""
        stream, buf = self.stream, self.buffers
        n = chunk.shape[0]
        if (chunk.dtype != _INT64 or chunk.ndim != 1 or not 0 < n <= self.capacity
                or stream.diverged is not None or stream.last_number is not None):
            return None
        if n <= _LIST_CHECK:
            v = chunk.tolist()
            if max(v) >= MAX_COUNT or min(v) <= -MAX_COUNT:
                return None
        elif chunk.max() >= MAX_COUNT or chunk.min() <= -MAX_COUNT:
            return None
        if self.pickoff:
            if not (type(pickoff) is np.ndarray and pickoff.dtype == _FLOAT64
                    and pickoff.shape == chunk.shape and math.isfinite(pickoff.sum())):
                return None
            buf.pickoff[:n] = pickoff
        elif pickoff is not None:
            return None
        if out is None:
            rows = self.rows
            if rows.n != n:
                rows = self.rows = ResultRows(n)
            row, at = rows.take()
        else:
            bound = self.bound
            if bound is None or bound[0] is not out or bound[1] != n or any(
                    getattr(out, k) is not a for k, a in bound[3]):
                bound = self._bind(out, n, where)
            at = bound[2]
        buf.counts[:n] = chunk if self.unwrap is None else self.unwrap(chunk)
        self.run(n, *at)
        ch = self.channel
        settings, listed = self.tracks
        ch.core.block_done(n, buf, settings)
        if out is None:
            first = row * rows.words
            total = sum(rows.flat[first:first + n]) if n <= _LIST_CHECK else rows.zero_lag[row].sum()
        else:
            total = sum(bound[4]) if n <= _LIST_CHECK else out.zero_lag.sum()
        if not math.isfinite(total) or ch.core.recoveries() != settings["recoveries"]:
            ch.count_recoveries()  # a sum of finite outputs is finite: this is rare
            zero_lag = rows.zero_lag[row] if out is None else out.zero_lag
            stream.advance([(zero_lag,)], [ch], n, self.fixed[2], where, False, None)
        else:
            stream.samples_seen += n
        if out is not None:
            out.settings, out.sample_numbers, out.time_offset_s = list(listed), None, 0.0
            return out
        fs, delay, method, gain_names = self.fixed
        return DemodResult(rows.zero_lag[row], rows.fir[row], rows.stripped[row], rows.gains[row],
                           fs, delay, method, list(listed), gain_names, rows.rejected[row], None)

    def _bind(self, out, n: int, where: str) -> tuple:
        """Check ``out`` and take its arrays' addresses, once for as long as it is reused."""
        check_out(out, (n,), where)
        arrays = [(k, getattr(out, k)) for k in ("zero_lag", "fir", "stripped", "gains",
                                                 "rejected")]
        self.bound = (out, n, tuple(a.ctypes.data for _, a in arrays), tuple(arrays),
                      memoryview(out.zero_lag))
        return self.bound
