"""demodulate() and Demodulator: the zero-latency demodulator from Python."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from . import _autoconfig, _core
from ._counter import CounterUnwrapper, as_counts
from ._result import DemodResult
from .design import DEFAULT_FILTER_SETTINGS, FilterDesign, design_filters
from .errors import InputError
from .iqkf import DEFAULT_IQ, design_iqkf, tune_iqkf
from .reference import DEFAULT_KALMAN

#: Methods this module computes. "kalman-paper" is the seed paper's method as published ("kalman" is
#: its alias); "kalman-iq" the resonator-IQ Kalman estimator (docs/zero_latency_estimator.md).
METHODS = ("kalman", "fir", "kalman-paper", "kalman-iq")

#: The method used when none is given.
DEFAULT_METHOD = "kalman-iq"

#: Settings of the resonator-IQ estimator that tuning from data picks.
_TUNED_KEYS = ("iq_q_body", "iq_q_envelope", "iq_q_phasor")

_OTHER_SETTINGS = {"counter_bits": None, "precision": "double"}


def _is_per_axis(value) -> bool:
    return isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, str)


def _split_settings(settings: dict, n_axes: int) -> list[dict]:
    """One complete settings dict per axis; a list/tuple value gives each axis its own."""
    valid = (set(DEFAULT_FILTER_SETTINGS) | set(DEFAULT_KALMAN) | set(_OTHER_SETTINGS)
             | set(DEFAULT_IQ))
    unknown = sorted(set(settings) - valid)
    if unknown:
        raise InputError(f"unknown setting(s) {', '.join(unknown)}; valid settings: "
                         f"{', '.join(sorted(valid))}")
    per_axis = []
    for axis in range(n_axes):
        s = {**DEFAULT_FILTER_SETTINGS, **DEFAULT_KALMAN, **DEFAULT_IQ, **_OTHER_SETTINGS}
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

    def __init__(self, fs: float, s: dict, axis: int, method: str = "kalman", auto: dict | None = None,
                 first: np.ndarray | None = None):
        if method == "kalman-iq":
            self._init_iq(fs, s, axis, auto or {}, first)
            return
        self.kind = "paper"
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
        if auto:
            self.settings["autoconfig"] = {k: v for k, v in auto.items() if k != "given"}

    def _init_iq(self, fs: float, s: dict, axis: int, auto: dict, first) -> None:
        """The resonator-IQ estimator: FIR (for the record), design, optional tuning on `first`."""
        self.kind = "iq"
        filt = {k: s[k] for k in DEFAULT_FILTER_SETTINGS}
        where = f"axis {axis}: " if axis else ""
        try:
            self.design: FilterDesign = design_filters(fs, **filt)
        except InputError as e:
            raise InputError(f"{where}{e}") from None
        precision = s["precision"]
        if precision not in ("double", "float"):
            raise InputError(f"precision must be 'double' or 'float', got {precision!r}")
        iq = {k: s[k] for k in DEFAULT_IQ if k != "tune"}
        coupled = auto.get("coupled_hz", [])
        tuned = None
        if s["tune"] and first is not None and not any(k in auto.get("given", ()) for k in
                                                        _TUNED_KEYS):
            need = int(round(1.0 * fs)) + self.design.delay_samples
            if first.shape[0] >= need:
                best, scores = tune_iqkf(first, fs, s["dither_hz"], self.design.fir_taps,
                                         coupled_hz=coupled, precision=precision, **iq)
                iq.update(best)
                tuned = {"criterion": "rms of zero_lag - aligned FIR, pulses",
                         "samples": int(min(first.shape[0], round(4.0 * fs))),
                         "candidates": [{**c, "score_pulses": sc} for c, sc in scores],
                         "chosen": best}
            else:
                tuned = {"skipped": f"first chunk of {first.shape[0]} samples, tuning needs "
                                    f"{need}: defaults used"}
        try:
            self.iq = design_iqkf(fs, s["dither_hz"], coupled_hz=coupled, **iq)
        except InputError as e:
            raise InputError(f"{where}{e}") from None
        self.pipeline = _core.IQPipeline(self.design.fir_taps, self.iq, precision=precision)
        self.unwrapper = CounterUnwrapper(s["counter_bits"]) if s["counter_bits"] is not None else None
        self.settings = {**self.design.settings, **iq, "tune": bool(s["tune"]),
                         "counter_bits": s["counter_bits"], "precision": precision, "fs_hz": fs,
                         "delay_samples": self.design.delay_samples,
                         "fir_report": self.design.fir_report,
                         "iq_tones_hz": list(self.iq.tones_hz), "iq_dropped": list(self.iq.dropped),
                         "iq_states": self.iq.num_states,
                         "iq_innovation_var_pulses2": self.iq.innovation_var,
                         "dither_hz_tracked": float(s["dither_hz"])}
        if tuned is not None:
            self.settings["tuning"] = tuned
        if auto:
            self.settings["autoconfig"] = {k: v for k, v in auto.items() if k != "given"}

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
        if self.kind == "iq":
            omega = np.empty(n)
            self.pipeline.process(z, zl, fir, st, gains, omega)
            if n:
                self.settings["dither_hz_tracked"] = float(omega[-1] * self.design.fs / (2 * np.pi))
        else:
            self.pipeline.process(z, zl, fir, st, gains)
        return zl, fir, st, gains


class Demodulator:
    """Streaming zero-latency demodulator: feed chunks, get the same output as one pass.

    Parameters
    ----------
    fs : float
        Sample rate, Hz (default 4000).
    method : {"kalman-iq", "kalman-paper", "kalman", "fir"}
        ``"kalman-iq"`` (the default): the resonator-IQ Kalman estimator (:mod:`rlgdemod.iqkf`,
        docs/zero_latency_estimator.md): the dither modelled as a phasor with its own amplitude and
        phase dynamics, its 3rd and 5th harmonics and the other gyros' coupled dither as tones, the
        body angle with rate, angular acceleration and its rate; zero latency by construction.
        ``"kalman-paper"`` (alias ``"kalman"``): the seed paper's combination as published (FIR +
        two-tap Kalman stripper over the last D samples). ``"fir"``: the FIR alone (its ``zero_lag``
        is the delayed FIR output).
    n_axes : int, optional
        Number of gyro axes (columns); by default taken from the settings or the first chunk.
    **settings
        Filter settings (``dither_hz``, ``fir_taps``, ``fir_pass_hz``, ``fir_stop_hz``,
        ``bp_pass_width_hz``, ``bp_stop_width_hz``, ``bp_pass_db``, ``bp_stop_db``, ``bp_order``),
        the paper's Kalman settings (``q1``, ``q2``, ``q3``, ``r``, ``p_gain``, ``p3``, ``p4``), the
        resonator-IQ estimator's (``iq_*`` and ``tune``, see :data:`rlgdemod.iqkf.DEFAULT_IQ`),
        ``counter_bits`` (the input is a wrapping counter of that width: unwrapped here) and
        ``precision`` (``"double"`` or ``"float"``: which build of the C core computes).
        A list or tuple gives each axis its own value.

    Notes
    -----
    Configuration from the data: without ``dither_hz``, each axis's dither frequency is found in the
    first chunk (its first second; at least 0.1 s is needed) and the seed filters are designed for
    it (:mod:`rlgdemod._autoconfig`); with ``tune`` (the default) "kalman-iq" also picks its noise
    parameters on the first chunk (up to 4 s of it, at least 1 s + the FIR delay), scoring each
    candidate against the time-aligned FIR (:func:`rlgdemod.iqkf.tune_iqkf`). What was found is in
    :attr:`settings` (``autoconfig``, ``tuning``, ``dither_hz_tracked``). A stream whose first
    chunk is short should give ``dither_hz`` (and ``tune=False`` or the ``iq_q_*`` values).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import Demodulator, demodulate
    >>> k = np.arange(4000)
    >>> counts = np.floor(400 * np.sin(2 * np.pi * 343 * k / 4000) + 0.3 * k).astype(np.int64)
    >>> demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    >>> parts = [demod.process(c) for c in np.array_split(counts, 7)]
    >>> whole = demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    >>> bool(np.array_equal(np.concatenate([p.zero_lag for p in parts]), whole.zero_lag))
    True
    >>> auto = demodulate(counts, fs=4000.0)          # everything configured from the record
    >>> round(auto.settings[0]["autoconfig"]["dither_hz_found"], 1)
    343.0
    """

    def __init__(self, fs: float = 4000.0, method: str = DEFAULT_METHOD, n_axes: int | None = None,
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
        if n_axes is not None and not self.needs_data:
            self._build(int(n_axes))

    @property
    def needs_data(self) -> bool:
        """True while the demodulator waits for its first chunk to configure itself (the dither
        frequency is found in it when ``dither_hz`` is not given; "kalman-iq" tunes on it)."""
        if self._axes is not None:
            return False
        if "dither_hz" not in self._settings:
            return True
        return (self.method == "kalman-iq" and bool(self._settings.get("tune", DEFAULT_IQ["tune"]))
                and not any(k in self._settings for k in _TUNED_KEYS))

    def _build(self, n_axes: int, counts: np.ndarray | None = None) -> None:
        if n_axes < 1:
            raise InputError(f"n_axes must be at least 1, got {n_axes}")
        per_axis = _split_settings(self._settings, n_axes)
        given = set(self._settings)
        autos: list[dict] = [{"given": given} for _ in range(n_axes)]
        z = None
        if counts is not None:
            z = counts if counts.ndim == 2 else counts[:, None]
            bits = per_axis[0]["counter_bits"]
            if bits is not None:
                z = np.stack([CounterUnwrapper(s["counter_bits"]).process(z[:, i])
                              for i, s in enumerate(per_axis)], axis=1)
        if "dither_hz" not in given:
            if z is None:
                raise InputError("the dither frequency is found in the first chunk: call process() "
                                 "first, or give dither_hz")
            found = _autoconfig.detect_dither(z, self.fs)
            for i, (s, f) in enumerate(zip(per_axis, found)):
                filt = _autoconfig.filter_settings(self.fs, f["dither_hz"])
                for key, value in filt.items():
                    if key not in given:
                        s[key] = value
                autos[i].update({"dither_hz_found": f["dither_hz"],
                                 "dither_amplitude_pulses": f["amplitude_pulses"],
                                 "dither_peak_db": f["peak_db"],
                                 "detect_samples": f["samples_used"],
                                 "fs_notes": _autoconfig.check_fs(self.fs, f["dither_hz"]),
                                 **_autoconfig.integer_period_samples(self.fs, f["dither_hz"])})
        for i, s in enumerate(per_axis):
            if n_axes > 1:  # the other gyros' dither, seen through the mechanical coupling
                autos[i]["coupled_hz"] = [float(o["dither_hz"]) for j, o in enumerate(per_axis)
                                          if j != i]
        method = "kalman-iq" if self.method == "kalman-iq" else "kalman"
        self._axes = [_Axis(self.fs, s, i, method, autos[i] if len(autos[i]) > 1 else None,
                            None if z is None else z[:, i])
                      for i, s in enumerate(per_axis)]

    def configure(self, chunk) -> None:
        """Configure from a first chunk without demodulating it (as :meth:`process` would)."""
        if self._axes is None:
            counts = as_counts(np.asarray(chunk), where="counts")
            self._build(1 if counts.ndim == 1 else counts.shape[1], counts)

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
            self._build(n_axes, counts)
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


def demodulate(counts, fs: float = 4000.0, method: str = DEFAULT_METHOD, **settings) -> DemodResult:
    """Demodulate a whole record with zero latency.

    Parameters
    ----------
    counts : array_like
        The accumulated pulse counter, pulses: shape (n,) for one gyro or (n, axes). Integers, or
        floats holding whole numbers; finite. With ``counter_bits`` set, the raw wrapping readings.
    fs : float
        Sample rate, Hz.
    method : {"kalman-iq", "kalman-paper", "kalman", "fir"}
        See :class:`Demodulator` (default "kalman-iq").
    **settings
        See :class:`Demodulator`.

    Returns
    -------
    DemodResult
        ``.zero_lag``, ``.fir``, ``.stripped`` (pulses) and ``.gains`` (the paper's w1, w2; for
        "kalman-iq" the dither phasor's in-phase and quadrature parts, pulses), one sample per input
        sample, and ``.settings`` with the filters' reports and what was configured from the data.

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
