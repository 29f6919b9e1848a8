"""A stream's bookkeeping (:class:`Stream`: samples seen, times, divergence)."""

from __future__ import annotations

import numpy as np

from rlgdemod.api.channels import UNSTABLE_BURST_S
from rlgdemod.api.checks import GRID_TOLERANCE_SAMPLES, MAX_GAP_SAMPLES
from rlgdemod.errors import InputError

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
            k = arr.astype(np.float64) * fs
            numbers = np.round(k).astype(np.int64)
            off = np.abs(k - numbers) > GRID_TOLERANCE_SAMPLES
            if off.any():
                i = int(np.argmax(off))
                raise InputError(f"{where}: sample {first + i}: time {float(arr[i]):.9g} s is "
                                 f"{k[i] - numbers[i]:+.3f} samples off the sample grid k / fs "
                                 f"(fs = {fs:g} Hz): irregular sampling is not bridged")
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

