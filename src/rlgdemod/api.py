"""demodulate() and Demodulator: the zero-latency demodulator from Python.

A :class:`Demodulator` is a few small pieces: the input checks (:func:`check_sample_rate`,
:func:`_check_chunk`, :func:`_check_pickoff`), the user's settings split per gyro
(:func:`split_per_gyro`), the configuration from the data (:class:`_Configurator`: the dither
frequency found in the first chunk, the filters for it), one :class:`_GyroChannel` per gyro (its
design, compiled core and counter unwrapper) and the stream's bookkeeping (:class:`_Stream`:
samples seen, divergence).
"""

from __future__ import annotations

import warnings

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod.core.counter import MAX_AXES, CounterUnwrapper, as_counts, check_layout
from rlgdemod.design import autoconfig as _autoconfig
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS, FilterDesign, design_filters
from rlgdemod.errors import CoreError, InputError
from rlgdemod.methods import registry as _methods
from rlgdemod.result import DemodResult

#: Methods this module computes (the registry in rlgdemod.methods.registry; docs/methods.md and
#: docs/zero_latency_estimator.md describe them). "kalman" is an alias of "kalman-paper".
METHODS = tuple(_methods.REGISTRY)

#: The method used when none is given: the resonator-IQ estimator, which beats the paper's method
#: on every simulated scenario (docs/zero_latency_estimator.md).
DEFAULT_METHOD = "kalman-iq"

#: The keywords of demodulate() and Demodulator that are not settings (offered as close matches
#: of a mistyped keyword too).
API_KEYWORDS = ("fs", "method", "n_gyros", "fir_combination", "pickoff", "whole_record", "settings",
                "t")

#: The longest gap of missing samples (``t=``) bridged by prediction, samples; a longer one is an
#: input error (docs/zero_latency_estimator.md, section 8).
MAX_GAP_SAMPLES = 50

#: How far a time (``t=`` in seconds) may sit from the sample grid ``k / fs``, samples.
GRID_TOLERANCE_SAMPLES = 0.01

# Far above any pulse counter's sample rate (RLG electronics sample at kHz to a few hundred kHz);
# beyond it a second of record (what configuration reads) is no longer an int64 count of samples
# that fits in memory, and --fs 1e308 overflowed to an internal error.
MAX_SAMPLE_RATE_HZ = 1e9

# A stripper that keeps blowing up for this long (recoveries never more than ~1 s apart) has
# settings unstable for the record: an error, not a note. One glitch makes a shorter burst, while
# the band-pass reference rings down below what the stripper can follow (with the default
# settings at 4 kHz: a 2^20-pulse jump 0.2 s, 2^30 0.8 s, 2^40 1.4 s).
UNSTABLE_BURST_S = 2.0

#: What asking for the design before the first chunk gets, when the first chunk designs it.
_NO_DITHER_YET = ("without dither_hz the dither frequency is found in the first chunk: call "
                  "process() (or configure()) first, or give dither_hz")


def check_sample_rate(fs) -> float:
    """``fs`` as a float, or an :class:`InputError`: a sample rate is a finite number of Hz > 0, at
    most :data:`MAX_SAMPLE_RATE_HZ` (1 GHz), and there is no default (a record's rate is part of
    the record)."""
    if fs is None:
        raise InputError("fs is required: give the sample rate of the counts in Hz (fs=4000.0)")
    value = _settings.positive("fs", fs, what="a positive sample rate in Hz")
    if value > MAX_SAMPLE_RATE_HZ:
        raise InputError(f"fs {value:g} Hz is beyond any counter's sample rate (at most "
                         f"{MAX_SAMPLE_RATE_HZ:g} Hz)")
    return value


def _deprecated(old: str, new: str) -> None:
    warnings.warn(f"{old} is deprecated: use {new}", DeprecationWarning, stacklevel=4)


def _renamed(keywords: dict, given, old: str, new: str):
    """The value of a renamed keyword: ``given`` (the new name's), or the old name's with a
    DeprecationWarning; both at once is an error."""
    if old not in keywords:
        return given
    value = keywords.pop(old)
    if given is not None:
        raise InputError(f"{old}= and {new}= are the same thing: give {new}= only")
    _deprecated(f"{old}=", f"{new}=")
    return value


# --------------------------------------------------------------------------------------------------
# input checks


def _check_chunk(chunk, where: str, first_sample: int) -> np.ndarray:
    """A chunk of counts as int64, shape (n,) or (n, gyros), or an InputError saying what is wrong
    and at which sample of the record."""
    arr = np.asarray(chunk)
    if arr.ndim not in (1, 2):
        raise InputError(f"{where}: counts must be 1-D (samples) or 2-D (samples x gyros), "
                         f"got shape {arr.shape}")
    return as_counts(arr, where=where, first_sample=first_sample)


def _check_pickoff(pickoff, shape: tuple, where: str, expected: bool,
                   first_sample: int) -> np.ndarray | None:
    """The pickoff of a chunk of counts of ``shape``: required when ``expected``, refused when not,
    numeric, of the counts' shape and finite."""
    if pickoff is None:
        if expected:
            raise InputError(f"{where}: this demodulator takes a pickoff with every chunk "
                             f"(made with pickoff=True), none was given")
        return None
    if not expected:
        raise InputError(f"{where}: a pickoff was given, but the demodulator was made without "
                         f"pickoff=True")
    try:
        pk = np.asarray(pickoff, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{where}: pickoff must be numeric") from None
    if pk.shape != shape:
        raise InputError(f"{where}: pickoff has shape {pk.shape}, the counts {shape}")
    bad = ~np.isfinite(pk)
    if bad.any():
        i = int(np.argmax(bad.reshape(shape[0], -1).any(axis=1)))
        raise InputError(f"{where}: pickoff sample {first_sample + i} is not finite")
    return pk


def _check_n_gyros(n_gyros) -> int | None:
    if n_gyros is not None and (isinstance(n_gyros, (bool, np.bool_)) or
                                not isinstance(n_gyros, (int, np.integer)) or n_gyros < 1):
        raise InputError(f"n_gyros must be a whole number >= 1, got {n_gyros!r}")
    return None if n_gyros is None else int(n_gyros)


def _columns(a: np.ndarray | None, n: int) -> list:
    """One 1-D column per gyro of ``a`` (None: None for each)."""
    if a is None:
        return [None] * n
    return [a] if a.ndim == 1 else [a[:, i] for i in range(n)]


# --------------------------------------------------------------------------------------------------
# settings, per gyro


def _is_per_gyro(value) -> bool:
    return isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, str)


def split_per_gyro(settings: dict, n_gyros: int, method: str) -> list[dict]:
    """One complete settings dict per gyro (defaults filled in); a list/tuple value gives each gyro
    its own. An unknown setting is an InputError naming it and its close matches."""
    spec = _methods.get(method)
    own = {k: v[0] for k, v in spec.settings.items()}
    common = {**DEFAULT_FILTER_SETTINGS, **_settings.defaults(_settings.InputSettings)}
    _settings.check_known(settings, method, valid=(*common, *own), extra=API_KEYWORDS)
    per_gyro = []
    for gyro in range(n_gyros):
        s = {**DEFAULT_FILTER_SETTINGS, **own, **_settings.defaults(_settings.InputSettings)}
        for key, value in settings.items():
            if _is_per_gyro(value):
                if len(value) != n_gyros:
                    raise InputError(f"setting {key} has {len(value)} values for {n_gyros} gyros")
                value = value[gyro]
                if isinstance(value, np.generic):
                    value = value.item()
            s[key] = value
        per_gyro.append(s)
    return per_gyro


def method_settings(method: _methods.Method, s: dict, gyro: int) -> dict:
    """The method's own settings of ``s`` (one gyro's), each checked."""
    return {key: check(key, s[key], gyro) for key, (_, check) in method.settings.items()}


class _Configurator:
    """The user's settings, and what the first chunk configures: each gyro's dither frequency
    (found in its first second when ``dither_hz`` is not given) and the filters designed for it;
    the other gyros' frequencies as each one's coupled tones."""

    def __init__(self, fs: float, method: str, settings: dict):
        self.fs, self.method = fs, method
        self.settings = settings
        self.given = frozenset(settings)

    @property
    def finds_dither(self) -> bool:
        return "dither_hz" not in self.given

    def per_gyro(self, n_gyros: int) -> list[dict]:
        return split_per_gyro(self.settings, n_gyros, self.method)

    def configure(self, n_gyros: int, counts: np.ndarray | None = None):
        """``[(settings, autoconfig report or None, coupled_hz)]``, one per gyro."""
        if not 1 <= n_gyros <= MAX_AXES:
            raise InputError(f"n_gyros must be 1 to {MAX_AXES}, got {n_gyros} (counts are samples "
                             f"x gyros)")
        per_gyro = self.per_gyro(n_gyros)
        autos: list[dict] = [{} for _ in range(n_gyros)]
        if self.finds_dither:
            if counts is None:
                raise InputError(_NO_DITHER_YET)
            autos = self._find_dither(per_gyro, counts)
        hz = [float(s["dither_hz"]) for s in per_gyro]
        coupled = [tuple(h for j, h in enumerate(hz) if j != i) for i in range(n_gyros)]
        if n_gyros > 1:  # the other gyros' dither, seen through the mechanical coupling
            for a, c in zip(autos, coupled):
                a["coupled_hz"] = list(c)
        return [(s, a or None, c) for s, a, c in zip(per_gyro, autos, coupled)]

    def _find_dither(self, per_gyro: list[dict], counts: np.ndarray) -> list[dict]:
        """Fill each gyro's dither_hz and the filter settings not given from its first second."""
        z = counts if counts.ndim == 2 else counts[:, None]
        z = np.stack([z[:, i] if s["counter_bits"] is None else
                      CounterUnwrapper(s["counter_bits"]).process(z[:, i])
                      for i, s in enumerate(per_gyro)], axis=1)
        autos = []
        for s, found in zip(per_gyro, _autoconfig.detect_dither(z, self.fs)):
            f = found["dither_hz"]
            for key, value in _autoconfig.filter_settings(self.fs, f).items():
                if key not in self.given:
                    s[key] = value
            autos.append({"dither_hz_found": f,
                          "dither_amplitude_pulses": found["amplitude_pulses"],
                          "dither_peak_db": found["peak_db"],
                          "detect_samples": found["samples_used"],
                          "fs_notes": _autoconfig.check_fs(self.fs, f),
                          **_autoconfig.integer_period_samples(self.fs, f)})
        return autos

    def needs_data(self, n_gyros: int) -> bool:
        """Whether the first chunk configures something (see :attr:`Demodulator.needs_data`)."""
        if self.finds_dither:
            return True
        spec = _methods.get(self.method)
        return any(spec.needs_data({k: s[k] for k in spec.settings}, self.given)
                   for s in self.per_gyro(n_gyros))

    def delay(self, n_gyros: int) -> int:
        """The FIR's delay from the settings alone (``dither_hz`` given)."""
        s = self.per_gyro(n_gyros)[0]
        return design_filters(self.fs, **{k: s[k] for k in DEFAULT_FILTER_SETTINGS}).delay_samples


# --------------------------------------------------------------------------------------------------
# one gyro


class _GyroChannel:
    """Everything one gyro needs: its filter design, its compiled core (built now, or from the first
    chunk when a setting is measured or tuned on the data), its counter unwrapper, and every
    setting it uses (``settings``)."""

    def __init__(self, fs: float, s: dict, gyro: int, method: _methods.Method,
                 fir_combination: bool, pickoff: bool, given: frozenset = frozenset(),
                 coupled_hz: tuple = (), auto: dict | None = None):
        filt = {k: s[k] for k in DEFAULT_FILTER_SETTINGS}
        try:
            self.design: FilterDesign = design_filters(fs, **filt)
        except InputError as e:
            raise InputError(f"gyro {gyro}: {e}" if gyro else str(e)) from None
        own = method_settings(method, s, gyro)
        precision = s["precision"]
        if precision not in ("double", "float"):
            raise InputError(f"precision must be 'double' or 'float', got {precision!r}")
        guard = s["guard"]
        if not isinstance(guard, (bool, np.bool_)):
            raise InputError(f"guard must be True or False, got {guard!r}")
        self.ctx = _methods.AxisContext(fs=fs, design=self.design,
                                        settings={**self.design.settings, **own}, precision=precision,
                                        fir_combination=fir_combination, pickoff=pickoff,
                                        coupled_hz=tuple(coupled_hz), given=frozenset(given),
                                        guard=bool(guard))
        self.method = method
        self.built_from_data = method.needs_data(own, frozenset(given))
        self.core = None if self.built_from_data else self._build_core()
        self.unwrapper = CounterUnwrapper(s["counter_bits"]) if s["counter_bits"] is not None else None
        self.settings = {**self.design.settings, **own, "counter_bits": s["counter_bits"],
                         "precision": precision, "guard": bool(guard), "fs_hz": fs,
                         "delay_samples": self.design.delay_samples,
                         "method": method.name, "fir_combination": fir_combination,
                         "pickoff": pickoff, "gain_names": list(method.gain_names),
                         "fir_report": self.design.fir_report,
                         "bandpass_report": self.design.bandpass_report}
        self.settings["recoveries"] = 0  # a blown-up stripper re-initialised (_count_recoveries)
        if auto:
            self.settings["autoconfig"] = auto
        self._report()

    def _build_core(self):
        """The method's compiled core; a configuration the core or the design refuses is the
        user's settings' fault: an InputError that names the method."""
        try:
            return self.method.build(self.ctx)
        except (CoreError, ArithmeticError, ValueError, np.linalg.LinAlgError) as e:
            if isinstance(e, InputError):
                if str(e).startswith("setting "):  # one the core refused (binding._blame)
                    raise InputError(f"method {self.method.name!r} cannot run with these "
                                     f"settings: {e}") from None
                raise
            raise InputError(f"method {self.method.name!r} cannot run with these settings "
                             f"({type(e).__name__}: {e}); check the values given") from None

    def _report(self) -> None:
        """Merge what the core chose or measured (tuning, the tracked frequency) into settings."""
        if self.core is not None:
            self.settings.update(getattr(self.core, "report", {}))

    def reset(self) -> None:
        if self.core is not None:
            self.core.reset()
        if self.unwrapper is not None:
            self.unwrapper.reset()
        self.settings["recoveries"] = 0

    def _build_from(self, z: np.ndarray, gaps: np.ndarray | None = None) -> None:
        """Build the core from the record's first chunk ``z`` (unwrapped counts; ``gaps``: the
        samples missing before each, or None)."""
        self.ctx.first_chunk = z
        self.ctx.first_chunk_gaps = gaps
        self.core = self._build_core()
        self.ctx.first_chunk = None
        self.ctx.first_chunk_gaps = None
        if "period_samples_used" in self.ctx.settings:
            self.settings["period_samples_used"] = self.ctx.settings["period_samples_used"]
        self._report()

    def configure(self, counts: np.ndarray, gaps: np.ndarray | None = None) -> None:
        """Build the core from the record's start ``counts`` as :meth:`process` would from them,
        leaving the stream's unwrapper where it is (at the start)."""
        if self.core is None:
            bits = self.settings["counter_bits"]
            z = CounterUnwrapper(bits).process(counts) if bits is not None else counts
            self._build_from(np.ascontiguousarray(z, dtype=np.int64), gaps)

    def process(self, counts: np.ndarray, pickoff: np.ndarray | None,
                gaps: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        z = self.unwrapper.process(counts) if self.unwrapper is not None else counts
        z = np.ascontiguousarray(z, dtype=np.int64)
        if self.core is None:
            self._build_from(z, gaps)
        n = z.shape[0]
        zl, fir, st = np.empty(n), np.empty(n), np.empty(n)
        gains = np.empty((n, 2))
        rejected = np.zeros(n, dtype=np.uint8)
        pk = None if pickoff is None else np.ascontiguousarray(pickoff, dtype=np.float64)
        if getattr(self.core, "guarded", False):
            self.core.process(z, pk, zl, fir, st, gains, gaps=gaps, rejected=rejected)
        elif gaps is not None and gaps.any():
            raise InputError(f"method {self.method.name!r} cannot bridge missing samples (its core "
                             f"takes no gaps)")
        else:  # a registered method of its own, without the guard
            self.core.process(z, pk, zl, fir, st, gains)
        self._report()
        self._count_recoveries()
        return zl, fir, st, gains, rejected.astype(bool)

    def _count_recoveries(self) -> None:
        """The core's count of a stripper (or estimator) that blew up and was re-initialised from
        the data (rlgd_*_step: a dither estimate not finite or beyond 2^30 pulses, from one absurd
        sample or settings unstable for the data), kept in settings["recoveries"]."""
        count = self.core.recoveries() if hasattr(self.core, "recoveries") else 0
        self.settings["recoveries"] = int(count)

    def unstable_since(self, record_samples: int | None = None) -> int | None:
        """The sample from which the stripper keeps blowing up (a burst of recoveries longer than
        UNSTABLE_BURST_S, or than half of a whole record of ``record_samples``: settings unstable
        for the data, not one bad sample), or None."""
        if not self.settings.get("recoveries") or not hasattr(self.core, "recovery_burst"):
            return None
        first, last = self.core.recovery_burst()
        limit = UNSTABLE_BURST_S * self.settings["fs_hz"]
        if record_samples is not None:
            limit = min(limit, 0.5 * record_samples)
        return first if first >= 0 and last - first >= limit else None




# --------------------------------------------------------------------------------------------------
# the stream


class _Stream:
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


class Demodulator:
    """Streaming zero-latency demodulator: feed chunks, get the same output as one pass.

    Parameters
    ----------
    fs : float
        Sample rate, Hz. Required: there is no default rate.
    method : str
        One of :data:`METHODS`. ``"kalman-iq"`` (the default): the resonator-IQ Kalman estimator
        (docs/zero_latency_estimator.md): the dither as a phasor with its own amplitude and phase
        dynamics, its 3rd and 5th harmonics and the other gyros' coupled dither as tones, the body
        angle with rate, acceleration and jerk; zero latency by construction; its noise parameters
        tuned on the record. ``"kalman-paper"`` (alias ``"kalman"``): the seed paper's combination
        as published (FIR + two-tap Kalman stripper over the last D samples). The peers
        (docs/methods.md): ``"fir"`` (the FIR alone: its ``zero_lag`` is the delayed FIR output),
        ``"integer-period"`` (a moving average over one dither period), ``"lms"``, ``"rls"``
        (adaptive strippers), ``"notch"`` (an adaptive notch, then the FIR).
    n_gyros : int, optional
        Number of gyros (columns of the counts); by default taken from the settings (a per-gyro
        list) or the first chunk, never from reading :attr:`delay` or :attr:`settings`. Every
        chunk must have that many. (``n_axes=``: its deprecated name.)
    fir_combination : bool, optional
        For the strippers (kalman-paper, lms, rls, notch): True puts the stripper inside the
        paper's FIR combination ``zl(k) = L(k) + s(k) - s(k - D)``; False gives the stripper's own
        output (kalman-paper, lms, rls: the stripped angle, zero lag; notch: the FIR of the
        notched angle, D samples late). Default: True for kalman-paper, False for the others.
        kalman-iq, fir and integer-period have no stripper to combine (kalman-iq is zero-lag by
        itself): True is refused. (``zero_lag=``: its deprecated name.)
    pickoff : bool
        The reference of kalman-paper, lms or rls is an external dither pickoff, given with each
        chunk (``process(chunk, pickoff=...)``), instead of the band-pass of the counts.
    whole_record : bool
        The first chunk is the whole record (as in :func:`demodulate`): kalman-iq's tuning may then
        look at all of it, not only its start.
    settings : settings object or sequence of them, optional
        Typed settings (:mod:`rlgdemod.settings`: ``FilterSettings``, ``KalmanSettings``,
        ``KalmanIQSettings``, ``LmsSettings``, ``RlsSettings``, ``NotchSettings``,
        ``IntegerPeriodSettings``, ``InputSettings``); their fields left at None are not given.
    **keywords
        The same settings as keywords (``dither_hz=343.0``, ``q3=0.05``...; the table in README.md
        and docs/methods.md, :data:`rlgdemod.settings.SETTINGS`). A list or tuple gives each gyro
        its own value. An unknown name is an :class:`InputError` naming it and its close matches.

    Notes
    -----
    Configuration from the data: without ``dither_hz``, each gyro's dither frequency is found in
    its first second (the first chunk must hold at least 0.1 s) and the filters are designed for it
    (:mod:`rlgdemod.design.autoconfig`); with ``tune`` (the default) "kalman-iq" also picks its noise
    parameters on the first chunk (up to 4 s of it; at least 1 s + the FIR delay, else its defaults,
    as ``settings["tuning"]`` says), scoring each candidate against the time-aligned FIR. What was
    found is in :attr:`settings` (``autoconfig``, ``tuning``, ``dither_hz_tracked``). Any split of a
    record whose first chunk holds the first 4 s gives exactly one :func:`demodulate` call's output;
    with ``dither_hz`` given and ``tune=False`` (or the ``iq_q_*`` values), any split at all does.

    A Demodulator deep-copies (``copy.deepcopy``) and pickles at any point of a stream, its C state
    included (plain bytes), and the copy continues bit for bit, in another process too (the
    library is loaded there again; a state from a core build of another size is refused).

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
    >>> whole.gain_names                               # kalman-iq's "gains": its dither phasor
    ('phasor_i', 'phasor_q')
    >>> auto = demodulate(counts, fs=4000.0)          # everything configured from the record
    >>> round(auto.settings[0]["autoconfig"]["dither_hz_found"], 1)
    343.0
    """

    def __init__(self, fs: float, method: str = DEFAULT_METHOD, *, n_gyros: int | None = None,
                 fir_combination: bool | None = None, pickoff: bool = False,
                 whole_record: bool = False, settings=None, **keywords):
        self.fs = check_sample_rate(fs)
        spec = _methods.get(method)
        fir_combination = _renamed(keywords, fir_combination, "zero_lag", "fir_combination")
        n_gyros = _renamed(keywords, n_gyros, "n_axes", "n_gyros")
        if fir_combination is not None and not isinstance(fir_combination, (bool, np.bool_)):
            raise InputError(f"fir_combination must be True, False or None, got {fir_combination!r}")
        if fir_combination and not spec.strips:
            why = " (it is zero-lag by itself)" if method == "kalman-iq" else ""
            raise InputError(f"fir_combination=True needs a stripper; method {method!r} has "
                             f"none{why} (strippers: "
                             f"{', '.join(m.name for m in _methods.REGISTRY.values() if m.strips)})")
        if pickoff and not spec.takes_pickoff:
            raise InputError(f"method {method!r} takes no pickoff reference (those that do: "
                             f"{', '.join(m.name for m in _methods.REGISTRY.values() if m.takes_pickoff)})")
        self.method = method
        self._spec = spec
        self.fir_combination = bool(spec.fir_combination_default if fir_combination is None
                                    else fir_combination)
        self.pickoff = bool(pickoff)
        objects = _settings.as_keywords(settings)
        twice = sorted(set(objects) & set(keywords))
        if twice:
            raise InputError(f"setting(s) {', '.join(twice)} given both in settings= and as "
                             f"keywords")
        # a setting given as None is not given: found in the data, tuned, or its default
        given = {k: v for k, v in {**objects, **keywords}.items() if v is not None}
        self._config = _Configurator(self.fs, method, given)
        lengths = {len(v) for v in given.values() if _is_per_gyro(v)}
        if len(lengths) > 1:
            raise InputError(f"per-gyro settings disagree on the number of gyros: {sorted(lengths)}")
        n_gyros = _check_n_gyros(n_gyros)
        if n_gyros is None and lengths:
            n_gyros = lengths.pop()
        # the number of gyros: given (n_gyros, per-gyro settings), else the first chunk's
        self._n_gyros = n_gyros
        self._channels: list[_GyroChannel] | None = None
        self._stream = _Stream()
        self._whole_record = bool(whole_record)
        if self._n_gyros is not None and not self._config.finds_dither:
            self._build(self._n_gyros)  # the filters designed, and checked, now
        else:
            split_per_gyro(given, self._n_gyros or 1, method)  # an unknown setting: say so now

    @property
    def zero_lag(self) -> bool:
        """Deprecated: :attr:`fir_combination`."""
        _deprecated("Demodulator.zero_lag", "Demodulator.fir_combination")
        return self.fir_combination

    @property
    def gain_names(self) -> tuple:
        """The names of the two gains of the results (``()`` for a method without gains)."""
        return tuple(self._spec.gain_names)

    @property
    def needs_data(self) -> bool:
        """True while the first chunk configures something, so that it matters where a record is
        split: without ``dither_hz`` each gyro's dither frequency is found in it; kalman-iq with
        ``tune`` (and none of ``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor`` given) is tuned on
        it; integer-period with ``period_samples="measure"`` measures its period in it. Give that
        chunk to :meth:`process` or :meth:`configure`; False once they have configured. False from
        the start when the settings say everything: then any split of a record, from its first
        sample on, gives exactly one :func:`demodulate` call's output."""
        if self._channels is not None:
            return any(c.core is None for c in self._channels)
        return self._config.needs_data(self._n_gyros or 1)

    @property
    def n_gyros(self) -> int | None:
        """How many gyros, when known before the first chunk (``n_gyros=`` or per-gyro settings);
        None until the first chunk says."""
        return self._n_gyros

    def configure(self, chunk, where: str | None = None, t=None) -> None:
        """Configure from the start of a record without demodulating it, as :meth:`process` would
        with the same first chunk: the dither frequency, kalman-iq's tuning, a measured period
        (see :attr:`needs_data`). Then :meth:`process` the record from its first sample; nothing
        is done when nothing needs the data. ``where`` (e.g. the file) starts error messages;
        ``t``: the chunk's times, as :meth:`process` takes them."""
        counts = as_counts(np.asarray(chunk), where=where or "counts")
        n_gyros = self._chunk_gyros(counts, where or "counts")
        gaps, _ = self._stream.check_times(t, counts.shape[0], where or "counts", self.fs)
        try:
            self._start(n_gyros, counts)
            for ch, col in zip(self._channels, _columns(counts, n_gyros)):
                ch.configure(col, gaps)
        except InputError as e:  # e.g. no dither found: say in which file
            raise InputError(f"{where}: {e}" if where else str(e)) from None

    def _chunk_gyros(self, counts: np.ndarray, where: str) -> int:
        """The number of gyros of ``counts``, which must be the demodulator's when that is known."""
        n = 1 if counts.ndim == 1 else counts.shape[1]
        have = len(self._channels) if self._channels is not None else self._n_gyros
        if have is not None and n != have:
            raise InputError(f"{where}: {n} gyros (columns) given, the demodulator has {have}")
        return n

    def _build(self, n_gyros: int, counts: np.ndarray | None = None) -> None:
        given = self._config.given
        self._channels = [
            _GyroChannel(self.fs, s, i, self._spec, self.fir_combination, self.pickoff,
                         given=given, coupled_hz=coupled, auto=auto)
            for i, (s, auto, coupled) in enumerate(self._config.configure(n_gyros, counts))]

    def _start(self, n_gyros: int, counts: np.ndarray) -> None:
        """Build the channels (from ``counts``, the first chunk, when it configures them) and tell
        them, at the record's start, whether that chunk is the whole record."""
        if self._channels is None:
            self._build(n_gyros, counts)
        if self._stream.samples_seen == 0:  # demodulate(): the first chunk is the whole record
            for ch in self._channels:
                ch.ctx.whole_record = self._whole_record

    @property
    def delay(self) -> int:
        """The FIR's delay, samples (gyro 0).

        Known before the first chunk when ``dither_hz`` is given: it is designed from the settings
        alone, without deciding the number of gyros (which the first chunk may still set). Without
        ``dither_hz`` the FIR is designed for the dither found in the first chunk: an
        :class:`InputError` until then.
        """
        if self._channels is not None:
            return self._channels[0].design.delay_samples
        if self._config.finds_dither:
            raise InputError(_NO_DITHER_YET)
        return self._config.delay(self._n_gyros or 1)

    @property
    def settings(self) -> list[dict]:
        """Every setting used, one dict per gyro.

        Before the first chunk: known when the number of gyros is (``n_gyros``, or a per-gyro
        setting) and ``dither_hz`` is given; otherwise an :class:`InputError` says what is missing
        (reading a property never decides the number of gyros). What the data configures
        (``autoconfig``, ``tuning``) is there once a chunk has been seen.
        """
        if self._channels is None:
            if self._config.finds_dither:
                raise InputError(_NO_DITHER_YET)
            if self._n_gyros is None:
                raise InputError("the settings are per gyro, and the number of gyros is not known "
                                 "before the first chunk: give n_gyros, or read them after "
                                 "process() (or configure())")
            self._build(self._n_gyros)
        return [c.settings for c in self._channels]

    def reset(self) -> None:
        """Forget the past: the next chunk starts a new record (at sample 0; a divergence is
        forgotten too). What was configured from the data (the dither frequency found,
        kalman-iq's tuning) is forgotten too, and found again in the next record's first chunk."""
        if self._channels is not None:
            if self._config.finds_dither or any(c.built_from_data for c in self._channels):
                self._channels = None
            else:
                for c in self._channels:
                    c.reset()
        self._stream.reset()

    def process(self, chunk, *, pickoff=None, t=None, where: str = "counts") -> DemodResult:
        """Demodulate the next chunk: shape (n,) or (n, gyros); returns n output samples.

        ``pickoff``: the dither pickoff sampled with the counts, same shape (float, in pulses of
        dither angle or any scale the method's settings are tuned for); required when the
        demodulator was made with ``pickoff=True``, refused otherwise.

        ``t``: each sample's time, shape (n,): seconds (floats, on the grid ``k / fs``) or sample
        numbers (integers), for a record with missing samples. A gap of up to
        :data:`MAX_GAP_SAMPLES` is bridged by prediction (the estimator steps through the missing
        samples, keeping the dither's phase); the output is one sample for each given one, at its
        own time. Across chunks the times go on from the previous chunk's last. Time that does not
        increase, a gap longer than that or a time off the sample grid is an :class:`InputError`
        naming the first such sample. Once a stream has had ``t``, every chunk needs it.

        A stripper whose state blows up (one absurd sample, a counter glitch of 2^20 pulses, or
        settings unstable for the data) is re-initialised from the data by the core and goes on;
        each gyro's ``settings["recoveries"]`` counts those events (the output around them is not
        stripped). Should an output still not be finite, an :class:`InputError` names the gyro and
        the sample of the record (counted over every chunk since the start or :meth:`reset`) from
        which it is not; that chunk's output is not returned, and every later chunk is refused with
        the same sample number until :meth:`reset` starts a new record: nothing is dropped or made
        up between the chunks a stream has given it.
        """
        self._stream.check_open(where)
        counts = _check_chunk(chunk, where, self._stream.samples_seen)
        n_gyros = self._chunk_gyros(counts, where)
        gaps, numbers = self._stream.check_times(t, counts.shape[0], where, self.fs)
        if self._channels is None:
            self._build(n_gyros, counts)
        pk = _check_pickoff(pickoff, counts.shape, where, self.pickoff, self._stream.samples_seen)
        if gaps is not None and pk is not None and gaps.any():
            raise InputError(f"{where}: samples are missing (t) and the method takes a pickoff: a "
                             f"pickoff reference cannot be bridged; give the samples without gaps")
        self._start(n_gyros, counts)
        outs = [ch.process(c, p, gaps) for ch, c, p in
                zip(self._channels, _columns(counts, n_gyros), _columns(pk, n_gyros))]
        self._stream.advance(outs, self._channels, counts.shape[0], self.method, where,
                             self._whole_record, numbers)
        zl, fir, st, gains, rejected = (np.stack([o[j] for o in outs], axis=1)
                                        if counts.ndim == 2 else outs[0][j] for j in range(5))
        return DemodResult(zero_lag=zl, fir=fir, stripped=st, gains=gains, fs=self.fs,
                           delay=self._channels[0].design.delay_samples, method=self.method,
                           settings=[c.settings for c in self._channels],
                           gain_names=self.gain_names, rejected=rejected,
                           sample_numbers=numbers)


def demodulate(counts, fs: float, method: str = DEFAULT_METHOD, *,
               fir_combination: bool | None = None, pickoff=None, t=None, settings=None,
               **keywords) -> DemodResult:
    """Demodulate a whole record with zero latency.

    Parameters
    ----------
    counts : array_like
        The accumulated pulse counter, pulses: shape (n,) for one gyro or (n, gyros). Integers, or
        floats holding whole numbers; finite. With ``counter_bits`` set, the raw wrapping readings.
    fs : float
        Sample rate, Hz. Required: there is no default rate.
    method : str
        One of :data:`METHODS`; see :class:`Demodulator`.
    fir_combination : bool, optional
        Put the method's stripper inside the paper's FIR combination; see :class:`Demodulator`.
        (``zero_lag=``: its deprecated name.)
    pickoff : array_like, optional
        An external dither pickoff sampled with the counts, same shape: the reference of
        kalman-paper, lms and rls instead of the band-pass of the counts.
    t : array_like, optional
        Each sample's time, seconds (floats) or sample numbers (integers), for a record with missing
        samples: gaps of up to :data:`MAX_GAP_SAMPLES` are bridged by prediction, the output is
        given at the input's own times (see :meth:`Demodulator.process`).
    settings : settings object or sequence of them, optional
        See :class:`Demodulator`.
    **keywords
        The settings as keywords; see :class:`Demodulator`. ``guard`` (default True): the
        read-error guard in front of the method (docs/zero_latency_estimator.md, section 8);
        False lets every count in as read.

    Returns
    -------
    DemodResult
        ``.zero_lag`` (the method's real-time angle), ``.fir`` (the FIR of the counts, D samples
        late: the common yardstick), ``.stripped`` (pulses; for fir and integer-period the same as
        ``.zero_lag``) and ``.gains`` (the method's two coefficients, named by ``.gain_names``: w1,
        w2 for kalman-paper, lms and rls, c, rho for notch, kalman-iq's dither phasor; NaN for fir
        and integer-period), one sample per input sample, ``.rejected`` (True where the read-error
        guard held the sample's count: its output is the prediction) and ``.settings`` with the
        filters' reports and each gyro's guard counters (``settings[gyro]["read_error_guard"]``).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod import demodulate
    >>> k = np.arange(8000)
    >>> truth = 0.5 * k                                    # a slow constant rate, pulses
    >>> counts = np.round(truth + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    >>> out = demodulate(counts, fs=4000.0)
    >>> rms = lambda e: float(np.sqrt(np.mean(e[4000:] ** 2)))
    >>> rms(out.zero_lag - truth) < 0.5                   # sub-pulse, and no lag
    True
    >>> round(rms(out.fir - truth))                        # the FIR alone: 40 samples late
    20
    >>> demodulate(counts, fs=4000.0, method="kalman-paper", q33=0.1)
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: unknown setting q33 (did you mean q3?) for method 'kalman-paper'; ...
    """
    arr = np.asarray(counts)
    check_sample_rate(fs)
    if arr.size == 0 or (arr.ndim >= 1 and arr.shape[0] == 0):
        raise InputError("counts: the record is empty")
    check_layout(arr.shape, "counts")  # before building one filter set per (mistaken) gyro
    n_gyros = 1 if arr.ndim == 1 else (arr.shape[1] if arr.ndim == 2 else None)
    fir_combination = _renamed(keywords, fir_combination, "zero_lag", "fir_combination")
    demod = Demodulator(fs=fs, method=method, n_gyros=n_gyros, fir_combination=fir_combination,
                        pickoff=pickoff is not None, whole_record=True, settings=settings,
                        **keywords)
    return demod.process(arr, pickoff=pickoff, t=t)
