"""The result of a demodulation: one output sample for every input sample."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from rlgdemod.methods import registry as _methods

#: The gains' names of a result whose method is not registered (a file from elsewhere).
UNKNOWN_GAIN_NAMES = ("gain_1", "gain_2")


def grid_anchor(t_first: float, fs: float) -> tuple[int, float]:
    """Where times in seconds put a record on the sample grid: the first sample's number,
    ``round(t_first fs)``, and what that leaves of ``t_first``, the grid's offset from ``k / fs``
    (``DemodResult.time_offset_s``, s, within half a sample). One rule for the stream that reads
    the times and for an output read back (:func:`rlgdemod.io.load_result`).

    >>> grid_anchor(12.0003, 4000.0)[0], round(grid_anchor(12.0003, 4000.0)[1], 9)
    (48001, 5e-05)
    """
    n_first = int(round(t_first * fs))
    return n_first, t_first - n_first / fs


def grid_numbers(t: np.ndarray, t_first: float, n_first: int,
                 fs: float) -> tuple[np.ndarray, np.ndarray]:
    """The sample numbers of times ``t`` (s) on the grid ``t_first + k / fs`` whose first
    sample is number ``n_first`` (:func:`grid_anchor`): ``n_first + round((t - t_first) fs)``,
    int64, and how far each time lies off its grid point, samples."""
    k = (np.asarray(t, dtype=np.float64) - t_first) * fs
    steps = np.round(k)
    return steps.astype(np.int64) + n_first, k - steps


def gain_names(method: str) -> tuple:
    """The names of ``method``'s two gains: ("w1", "w2") for kalman-paper, lms and rls, ("c",
    "rho") for notch, ("phasor_i", "phasor_q") for kalman-iq, () for fir and integer-period (their
    gains are NaN); :data:`UNKNOWN_GAIN_NAMES` for a method that is not registered."""
    spec = _methods.REGISTRY.get(method)
    return UNKNOWN_GAIN_NAMES if spec is None else tuple(spec.gain_names)


@dataclass
class DemodResult:
    """Output of :func:`rlgdemod.demodulate` or one :meth:`rlgdemod.Demodulator.process` call.

    All angles are float64 in pulses, with the same number of samples as the input. For a 1-D input
    of ``n`` samples the angle arrays have shape ``(n,)`` and ``gains`` ``(n, 2)``; for a 2-D input of
    ``n`` samples x ``m`` gyros they have shape ``(n, m)`` and ``gains`` ``(n, m, 2)``.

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
        The method's two coefficients, named by :attr:`gain_names`: the stripper's gains w1, w2 on
        the reference a(k), a(k-1) (kalman-paper, lms, rls; dimensionless), the notch's lattice
        coefficients c, rho (notch), kalman-iq's dither phasor phasor_i, phasor_q (pulses); NaN for
        fir and integer-period, which have none.
    fs : float
        Sample rate, Hz.
    delay : int
        The FIR's group delay, samples.
    method : str
        The method that produced the result.
    settings : list of dict
        Every setting used, one dict per gyro, with units in the key names; the read-error guard's
        counters in ``settings[gyro]["read_error_guard"]``.
    gain_names : tuple of str
        The names of the two columns of ``gains`` (the same for every gyro; ``()`` when the method
        has no gains); by default the method's (:func:`gain_names`).
    rejected : ndarray of bool or None
        True where the read-error guard held the sample's count (it was not used: the output there
        is the prediction), shape as ``zero_lag``.
    sample_numbers : ndarray of int64 or None
        The sample number of each sample when times were given (``t=``), else None: the numbers
        given, or for times in seconds ``round(t0 fs) + round((t - t0) fs)``, ``t0`` the first
        sample's time.
    time_offset_s : float
        Times in seconds whose grid is not ``k / fs`` (a clock that started between samples):
        each sample's time is ``sample_numbers / fs + time_offset_s``, s (within half a sample);
        0 otherwise.
    """

    zero_lag: np.ndarray
    fir: np.ndarray
    stripped: np.ndarray
    gains: np.ndarray
    fs: float
    delay: int
    method: str
    settings: list = field(default_factory=list)
    gain_names: tuple | None = None
    rejected: np.ndarray | None = None
    sample_numbers: np.ndarray | None = None
    time_offset_s: float = 0.0

    def __post_init__(self):
        self.gain_names = (gain_names(self.method) if self.gain_names is None
                           else tuple(self.gain_names))

    def __len__(self) -> int:
        return int(self.zero_lag.shape[0])

    @property
    def n_rejected(self) -> list:
        """Samples the guard rejected, per gyro."""
        if self.rejected is None:
            return [0] * self.n_gyros
        r = self.rejected.reshape(len(self), -1)
        return [int(x) for x in r.sum(axis=0)]

    @property
    def n_gyros(self) -> int:
        """The number of gyros (1 for a 1-D result)."""
        return 1 if self.zero_lag.ndim == 1 else int(self.zero_lag.shape[1])

    @property
    def n_axes(self) -> int:
        """Deprecated: :attr:`n_gyros`."""
        warnings.warn("DemodResult.n_axes is deprecated: use DemodResult.n_gyros",
                      DeprecationWarning, stacklevel=2)
        return self.n_gyros
