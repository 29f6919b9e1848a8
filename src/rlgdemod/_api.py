"""demodulate() and Demodulator: the zero-latency demodulator from Python."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import _core
from ._counter import CounterUnwrapper, as_counts
from ._result import DemodResult
from .design import DEFAULT_FILTER_SETTINGS, FilterDesign, design_filters
from .errors import InputError
from .reference import DEFAULT_KALMAN

#: Methods this module computes.
METHODS = ("kalman", "fir")

_OTHER_SETTINGS = {"counter_bits": None, "precision": "double"}


def _is_per_axis(value) -> bool:
    return isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, str)


def _split_settings(settings: dict, n_axes: int) -> list[dict]:
    """One complete settings dict per axis; a list/tuple value gives each axis its own."""
    valid = set(DEFAULT_FILTER_SETTINGS) | set(DEFAULT_KALMAN) | set(_OTHER_SETTINGS)
    unknown = sorted(set(settings) - valid)
    if unknown:
        raise InputError(f"unknown setting(s) {', '.join(unknown)}; valid settings: "
                         f"{', '.join(sorted(valid))}")
    per_axis = []
    for axis in range(n_axes):
        s = {**DEFAULT_FILTER_SETTINGS, **DEFAULT_KALMAN, **_OTHER_SETTINGS}
        for key, value in settings.items():
            if _is_per_axis(value):
                if len(value) != n_axes:
                    raise InputError(f"setting {key} has {len(value)} values for {n_axes} axes")
                value = value[axis]
                if isinstance(value, np.generic):
                    value = value.item()
            s[key] = value
        per_axis.append(s)
    return per_axis


def _kalman_settings(s: dict, axis: int) -> dict:
    out = {}
    for key in DEFAULT_KALMAN:
        try:
            v = float(s[key])
        except (TypeError, ValueError):
            raise InputError(f"setting {key} (axis {axis}) must be a number, got {s[key]!r}") from None
        if not (np.isfinite(v) and v > 0):
            raise InputError(f"setting {key} (axis {axis}) must be positive and finite, got {s[key]!r}")
        out[key] = v
    return out


class _Axis:
    """Everything one gyro axis needs: design, compiled state, unwrapper."""

    def __init__(self, fs: float, s: dict, axis: int):
        filt = {k: s[k] for k in DEFAULT_FILTER_SETTINGS}
        try:
            self.design: FilterDesign = design_filters(fs, **filt)
        except InputError as e:
            raise InputError(f"axis {axis}: {e}" if axis else str(e)) from None
        self.kalman = _kalman_settings(s, axis)
        precision = s["precision"]
        if precision not in ("double", "float"):
            raise InputError(f"precision must be 'double' or 'float', got {precision!r}")
        self.pipeline = _core.Pipeline(self.design.fir_taps, self.design.bandpass_sos, self.kalman,
                                       precision=precision)
        self.unwrapper = CounterUnwrapper(s["counter_bits"]) if s["counter_bits"] is not None else None
        self.settings = {**self.design.settings, **self.kalman, "counter_bits": s["counter_bits"],
                         "precision": precision, "fs_hz": fs,
                         "delay_samples": self.design.delay_samples,
                         "fir_report": self.design.fir_report,
                         "bandpass_report": self.design.bandpass_report}

    def reset(self) -> None:
        self.pipeline.reset()
        if self.unwrapper is not None:
            self.unwrapper.reset()

    def process(self, counts: np.ndarray) -> tuple[np.ndarray, ...]:
        z = self.unwrapper.process(counts) if self.unwrapper is not None else counts
        z = np.ascontiguousarray(z, dtype=np.int64)
        n = z.shape[0]
        zl, fir, st = np.empty(n), np.empty(n), np.empty(n)
        gains = np.empty((n, 2))
        self.pipeline.process(z, zl, fir, st, gains)
        return zl, fir, st, gains


class Demodulator:
    """Streaming zero-latency demodulator: feed chunks, get the same output as one pass.

    Parameters
    ----------
    fs : float
        Sample rate, Hz (default 4000).
    method : {"kalman", "fir"}
        ``"kalman"``: the seed paper's zero-latency combination (FIR + Kalman stripper over the last
        D samples). ``"fir"``: the FIR alone (its ``zero_lag`` is the delayed FIR output).
    n_axes : int, optional
        Number of gyro axes (columns); by default taken from the settings or the first chunk.
    **settings
        Filter settings (``dither_hz``, ``fir_taps``, ``fir_pass_hz``, ``fir_stop_hz``,
        ``bp_pass_width_hz``, ``bp_stop_width_hz``, ``bp_pass_db``, ``bp_stop_db``, ``bp_order``),
        Kalman settings (``q1``, ``q2``, ``q3``, ``r``, ``p_gain``, ``p3``, ``p4``),
        ``counter_bits`` (the input is a wrapping counter of that width: unwrapped here) and
        ``precision`` (``"double"`` or ``"float"``: which build of the C core computes).
        A list or tuple gives each axis its own value.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import Demodulator, demodulate
    >>> k = np.arange(4000)
    >>> counts = np.floor(400 * np.sin(2 * np.pi * 343 * k / 4000) + 0.3 * k).astype(np.int64)
    >>> demod = Demodulator(fs=4000.0)
    >>> parts = [demod.process(c) for c in np.array_split(counts, 7)]
    >>> whole = demodulate(counts, fs=4000.0)
    >>> bool(np.array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag))
    True
    """

    def __init__(self, fs: float = 4000.0, method: str = "kalman", n_axes: int | None = None,
                 **settings):
        try:
            self.fs = float(fs)
        except (TypeError, ValueError):
            raise InputError(f"fs must be a number of Hz, got {fs!r}") from None
        if not (np.isfinite(self.fs) and self.fs > 0):
            raise InputError(f"fs must be a positive sample rate in Hz, got {fs!r}")
        if method not in METHODS:
            raise InputError(f"unknown method {method!r}; valid: {', '.join(METHODS)}")
        self.method = method
        self._settings = dict(settings)
        lengths = {len(v) for v in settings.values() if _is_per_axis(v)}
        if len(lengths) > 1:
            raise InputError(f"per-axis settings disagree on the number of axes: {sorted(lengths)}")
        if n_axes is None and lengths:
            n_axes = lengths.pop()
        self._axes: list[_Axis] | None = None
        self._samples_seen = 0
        if n_axes is not None:
            self._build(int(n_axes))

    def _build(self, n_axes: int) -> None:
        if n_axes < 1:
            raise InputError(f"n_axes must be at least 1, got {n_axes}")
        per_axis = _split_settings(self._settings, n_axes)
        self._axes = [_Axis(self.fs, s, i) for i, s in enumerate(per_axis)]

    @property
    def delay(self) -> int:
        """The FIR's delay, samples (axis 0)."""
        if self._axes is None:
            self._build(1)
        return self._axes[0].design.delay_samples

    @property
    def settings(self) -> list[dict]:
        """Every setting used, one dict per axis."""
        if self._axes is None:
            self._build(1)
        return [a.settings for a in self._axes]

    def reset(self) -> None:
        """Forget the past: the next chunk starts a new record."""
        if self._axes is not None:
            for a in self._axes:
                a.reset()
        self._samples_seen = 0

    def process(self, chunk, *, where: str = "counts") -> DemodResult:
        """Demodulate the next chunk: shape (n,) or (n, axes); returns n output samples."""
        arr = np.asarray(chunk)
        if arr.ndim not in (1, 2):
            raise InputError(f"{where}: counts must be 1-D (samples) or 2-D (samples x axes), "
                             f"got shape {arr.shape}")
        counts = as_counts(arr, where=where, first_sample=self._samples_seen)
        n_axes = 1 if counts.ndim == 1 else counts.shape[1]
        if self._axes is None:
            self._build(n_axes)
        if n_axes != len(self._axes):
            raise InputError(f"{where}: {n_axes} axes (columns) given, the demodulator has "
                             f"{len(self._axes)}")
        cols = [counts] if counts.ndim == 1 else [counts[:, i] for i in range(n_axes)]
        outs = [ax.process(c) for ax, c in zip(self._axes, cols)]
        self._samples_seen += counts.shape[0]
        zl, fir, st, gains = (np.stack([o[j] for o in outs], axis=1) if counts.ndim == 2
                              else outs[0][j] for j in range(4))
        if self.method == "fir":
            zl = fir.copy()
        return DemodResult(zero_lag=zl, fir=fir, stripped=st, gains=gains, fs=self.fs,
                           delay=self._axes[0].design.delay_samples, method=self.method,
                           settings=[a.settings for a in self._axes])


def demodulate(counts, fs: float = 4000.0, method: str = "kalman", **settings) -> DemodResult:
    """Demodulate a whole record with zero latency.

    Parameters
    ----------
    counts : array_like
        The accumulated pulse counter, pulses: shape (n,) for one gyro or (n, axes). Integers, or
        floats holding whole numbers; finite. With ``counter_bits`` set, the raw wrapping readings.
    fs : float
        Sample rate, Hz.
    method : {"kalman", "fir"}
        See :class:`Demodulator`.
    **settings
        See :class:`Demodulator`.

    Returns
    -------
    DemodResult
        ``.zero_lag``, ``.fir``, ``.stripped`` (pulses) and ``.gains`` (w1, w2), one sample per input
        sample, and ``.settings`` with the filters' reports.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import demodulate
    >>> k = np.arange(8000)
    >>> truth = 0.5 * k                                    # a slow constant rate, pulses
    >>> counts = np.floor(truth + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    >>> out = demodulate(counts, fs=4000.0)
    >>> err = out.zero_lag[4000:] - truth[4000:]
    >>> bool(np.sqrt(np.mean((err - err.mean()) ** 2)) < 1.0)   # sub-pulse, zero lag
    True
    """
    arr = np.asarray(counts)
    if arr.size == 0 or (arr.ndim >= 1 and arr.shape[0] == 0):
        raise InputError("counts: the record is empty")
    n_axes = 1 if arr.ndim == 1 else (arr.shape[1] if arr.ndim == 2 else None)
    demod = Demodulator(fs=fs, method=method, n_axes=n_axes, **settings)
    return demod.process(arr)
