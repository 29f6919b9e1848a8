"""The result of a demodulation: one output sample for every input sample."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class DemodResult:
    """Output of :func:`rlgdemod.demodulate` or one :meth:`rlgdemod.Demodulator.process` call.

    All angles are float64 in pulses, with the same number of samples as the input. For a 1-D input
    of ``n`` samples the angle arrays have shape ``(n,)`` and ``gains`` ``(n, 2)``; for a 2-D input of
    ``n`` samples x ``m`` axes they have shape ``(n, m)`` and ``gains`` ``(n, m, 2)``.

    Attributes
    ----------
    zero_lag : ndarray
        The method's real-time angle estimate at each sample, pulses (for ``method="fir"``, its
        delayed output).
    fir : ndarray
        The linear-phase FIR low-pass of the counts, pulses: the angle at sample ``k - delay``.
    stripped : ndarray
        Counts minus the dither estimate, pulses (zero latency, less exact).
    gains : ndarray
        The stripper's gains (w1, w2) on the reference y(k), y(k-1), dimensionless.
    fs : float
        Sample rate, Hz.
    delay : int
        The FIR's group delay, samples.
    method : str
        The method that produced the result.
    settings : list of dict
        Every setting used, one dict per axis, with units in the key names; the read-error guard's
        counters in ``settings[axis]["read_error_guard"]``.
    rejected : ndarray of bool or None
        True where the read-error guard held the sample's count (it was not used: the output there
        is the prediction), shape as ``zero_lag``.
    sample_numbers : ndarray of int64 or None
        The sample number of each sample when times were given (``t=``), else None.
    """

    zero_lag: np.ndarray
    fir: np.ndarray
    stripped: np.ndarray
    gains: np.ndarray
    fs: float
    delay: int
    method: str = "kalman"
    settings: list = field(default_factory=list)
    rejected: np.ndarray | None = None
    sample_numbers: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.zero_lag.shape[0])

    @property
    def n_rejected(self) -> list:
        """Samples the guard rejected, per axis."""
        if self.rejected is None:
            return [0] * self.n_axes
        r = self.rejected.reshape(len(self), -1)
        return [int(x) for x in r.sum(axis=0)]

    @property
    def n_axes(self) -> int:
        return 1 if self.zero_lag.ndim == 1 else int(self.zero_lag.shape[1])
