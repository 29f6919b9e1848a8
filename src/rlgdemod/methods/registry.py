"""The registry of demodulation methods: what each one is called, its own settings and how its
compiled core is built.

A method is a :class:`Method`; :data:`REGISTRY` maps its name to it, and :func:`register` adds one.
Adding a method takes a :class:`Method` with a ``build`` function returning an object with
``process(counts, pickoff, zero_lag, fir, stripped, gains)`` and ``reset()`` (see :class:`_PipelineCore`
for a three-line adapter), and a ``register(...)`` call below; ``demodulate``, ``Demodulator``, the
comparison and the command line pick it up from here.

The registry only dispatches: each method's settings (all per gyro) are its group in
:mod:`rlgdemod.settings` (types, defaults, units, checks: kalman ``KalmanSettings``, lms
``LmsSettings``, rls ``RlsSettings``, notch ``NotchSettings``, integer-period
``IntegerPeriodSettings``, kalman-iq ``KalmanIQSettings``), kalman-iq's design and tuning are in
:mod:`rlgdemod.methods.kalman_iq`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod.core import binding as _core
from rlgdemod.design.autoconfig import detect_dither
from rlgdemod.errors import InputError
from rlgdemod.methods import kalman_iq, kalman_iq_tuning
from rlgdemod.settings import (IntegerPeriodSettings, KalmanIQSettings, KalmanSettings,
                               LmsSettings, NotchSettings, RlsSettings)

#: Defaults of the LMS and RLS strippers' settings (from rlgdemod.settings, where the C core's
#: rlgd_lms/rls_default_config are held against them; docs/methods.md says what they were tuned on).
DEFAULT_LMS = _settings.defaults(LmsSettings)
DEFAULT_RLS = _settings.defaults(RlsSettings)
#: Defaults of the adaptive notch (its centre starts at ``dither_hz``).
DEFAULT_NOTCH = _settings.defaults(NotchSettings)
#: Default of the integer-period moving average.
DEFAULT_INTEGER_PERIOD = _settings.defaults(IntegerPeriodSettings)


def own_settings(group: type) -> dict:
    """A method's own settings, as :attr:`Method.settings` holds them: name -> (default, check)."""
    return {name: (_settings.SETTINGS[name].default, _settings.SETTINGS[name].check)
            for name in _settings.names(group)}


@dataclass(frozen=True)
class Method:
    """One demodulation method.

    Attributes
    ----------
    name : str
        What ``method=`` takes.
    summary : str
        One line for tables and ``--help``.
    settings : dict
        The method's own settings: name -> (default, check(name, value, gyro) -> value), from its
        group in :mod:`rlgdemod.settings` (:func:`own_settings`).
    strips : bool
        It has a dither estimate d(k): ``fir_combination=True`` puts it into the FIR combination.
    fir_combination_default : bool
        ``fir_combination`` when not given.
    takes_pickoff : bool
        It can use an external dither pickoff as its reference.
    build : callable
        ``build(ctx) -> core``: ``ctx`` is an :class:`AxisContext`; the core has ``process(counts,
        pickoff, zero_lag, fir, stripped, gains)`` and ``reset()``.
    gains : str
        What ``DemodResult.gains`` holds for it, in words.
    gain_names : tuple of str
        The two gains' names (``DemodResult.gain_names``, the output files' columns): ``()`` for a
        method without gains (its gains are NaN).
    gain_labels : tuple of str
        The gains as the figures label them (default: their names).
    gain_unit : str
        Their unit ("" for dimensionless coefficients).
    lag : str
        The latency of its ``zero_lag`` output, in words.
    """

    name: str
    summary: str
    settings: dict
    strips: bool
    fir_combination_default: bool
    takes_pickoff: bool
    build: Callable
    gains: str = "NaN (no gains)"
    gain_names: tuple = ()
    gain_labels: tuple = ()
    gain_unit: str = ""
    lag: str = "0"
    #: ``needs_data(own_settings, given) -> bool``: build from the first chunk (a setting is
    #: measured or tuned on it); ``given``: the names of the settings the user gave.
    needs_data: Callable = lambda own, given: own.get("period_samples") == "measure"

    def __post_init__(self):
        if not self.gain_labels:
            object.__setattr__(self, "gain_labels", tuple(self.gain_names))

    def __reduce__(self):
        # a method's functions are closures (not picklable): a copy or a pickle refers to the
        # registered method by its name
        return get, (self.name,)


@dataclass
class AxisContext:
    """What a method's ``build`` gets for one axis."""

    fs: float
    design: object          # rlgdemod.design.filters.FilterDesign
    settings: dict          # every setting, validated (filter + method + counter_bits, precision)
    precision: str
    fir_combination: bool   # the stripper inside the paper's FIR combination
    pickoff: bool
    yardstick: bool = True  # also compute .fir when the method does not need it
    coupled_hz: tuple = ()  # the other gyros' dither frequencies, Hz (several axes)
    given: frozenset = frozenset()  # the setting names the user gave
    first_chunk: np.ndarray | None = field(default=None, repr=False)  # unwrapped counts
    first_chunk_gaps: np.ndarray | None = field(default=None, repr=False)  # samples missing before each
    whole_record: bool = False  # the first chunk is the whole record (demodulate())
    guard: bool = True  # the read-error guard in front of the method (rlgd_guard)
    # kalman-iq: the iq_q_* given were chosen by tuning in an earlier run (a settings file): the
    # design is a tuned one, for the guard too
    tuned_before: bool = False
    gyro: int = 0  # which gyro (messages name it)


REGISTRY: dict[str, Method] = {}


def register(method: Method) -> Method:
    """Add ``method`` to the registry (replacing one of the same name) and return it."""
    REGISTRY[method.name] = method
    return method


def gain_labels(name: str) -> tuple:
    """How the figures label method ``name``'s two gains (its ``gain_labels`` with the unit): one
    source for every figure; ("w1", "w2") for a method without gains or not registered."""
    spec = REGISTRY.get(name)
    if spec is None or not spec.gain_names:
        return ("w1", "w2")
    return tuple(f"{label}, {spec.gain_unit}" if spec.gain_unit else label
                 for label in spec.gain_labels)


def get(name) -> Method:
    """The registered method ``name``, or an InputError listing the valid ones."""
    if not isinstance(name, str) or name not in REGISTRY:
        raise InputError(f"unknown method {name!r}; valid: {', '.join(REGISTRY)}")
    return REGISTRY[name]


# --------------------------------------------------------------------------------------------------
# the dither frequency, measured


def measure_dither_hz(counts, fs: float) -> float:
    """The dither frequency of a counter record, Hz, from its first second (one axis).

    The same detector that configures every method from the data
    (:func:`rlgdemod.design.autoconfig.detect_dither`).

    Examples
    --------
    >>> import numpy as np
    >>> k = np.arange(4000)
    >>> z = np.floor(500 * np.sin(2 * np.pi * 343.3 * k / 4000) + 0.2 * k).astype(np.int64)
    >>> round(measure_dither_hz(z, 4000.0), 1)
    343.3
    """
    z = np.asarray(counts, dtype=np.int64)
    if z.ndim != 1:
        raise InputError(f"measuring the dither frequency needs a 1-D record, got shape {z.shape}")
    return detect_dither(z, fs)[0]["dither_hz"]


# --------------------------------------------------------------------------------------------------
# builders


def _side_guard(ctx: AxisContext):
    """The read-error guard of a method without a dither-aware prediction of its own: a kalman-iq
    predictor (the untuned, manoeuvre-safe design for this dither) runs beside it. With the guard
    off it still runs, disabled: every count passes, and it bridges missing samples."""
    predictor = kalman_iq.design_iqkf(ctx.fs, ctx.settings["dither_hz"], coupled_hz=ctx.coupled_hz)
    return _core.Guard(math.sqrt(predictor.innovation_var), ctx.design.delay_samples, ctx.fs,
                       predictor=predictor, precision=ctx.precision, enabled=bool(ctx.guard),
                       settings={"k_sigma": _core.K_SIGMA_UNTUNED})


class _GuardedCore:
    """What every built-in core shares: the guard's counters in ``report["read_error_guard"]``."""

    guarded = True  # process() takes gaps= and rejected=

    def reset(self):
        self._p.reset()
        self._guard_report()

    def recoveries(self) -> int:
        return self._p.recoveries()

    def recovery_burst(self) -> tuple[int, int]:
        return self._p.recovery_burst()

    def _guard_report(self) -> None:
        """The guard's settings and counters, in one dict kept from call to call (updated in
        place: a streaming call builds no new dict)."""
        rep = self.report.get("read_error_guard")
        if rep is None:
            rep = self.report["read_error_guard"] = self._guard_rep = dict(self._p.guard.settings)
        self._p.guard.update_stats(rep)

    def block_call(self, buffers: _core.BlockBuffers, pickoff: bool):
        """The core's block function bound to ``buffers`` (the streaming fast path,
        rlgdemod.api): ``run(n, zero_lag, fir, stripped, gains, rejected)`` on addresses runs
        ``buffers.counts[:n]`` (and ``buffers.pickoff[:n]`` when ``pickoff``)."""
        return self._p.block_call(buffers.counts_at, buffers.pickoff_at if pickoff else None,
                                  buffers.omega_at)

    def block_done(self, n: int, buffers: _core.BlockBuffers, settings: dict) -> None:
        """After ``run(n)``: what :meth:`process` reports, in ``report`` and in ``settings`` (the
        gyro's, which holds the report)."""
        self._guard_report()


class _PipelineCore(_GuardedCore):
    """rlgd_pipeline behind the registry's process signature (the paper's method, as before),
    behind the read-error guard."""

    def __init__(self, ctx: AxisContext):
        kal = {k: ctx.settings[k] for k in _settings.names(KalmanSettings)}
        self._p = _core.Pipeline(ctx.design.fir_taps, ctx.design.bandpass_sos, kal,
                                 precision=ctx.precision, guard=_side_guard(ctx))
        self.report: dict = {}
        self._guard_report()

    def process(self, counts, pickoff, zero_lag, fir, stripped, gains, gaps=None, rejected=None):
        self._p.process(counts, zero_lag, fir, stripped, gains, gaps=gaps, rejected=rejected)
        self._guard_report()


class _DemodCore(_GuardedCore):
    """rlgd_demod (any peer method) behind the registry's process signature and the guard."""

    def __init__(self, name, ctx: AxisContext, sos, settings):
        self._p = _core.Demod(name, ctx.design.fir_taps, sos, settings, precision=ctx.precision,
                              guard=_side_guard(ctx))
        self.report: dict = {}
        self._guard_report()

    def process(self, counts, pickoff, zero_lag, fir, stripped, gains, gaps=None, rejected=None):
        self._p.process(counts, pickoff, zero_lag, fir, stripped, gains, gaps=gaps,
                        rejected=rejected)
        self._guard_report()


def demod_settings(ctx: AxisContext) -> dict:
    s = dict(ctx.settings)
    s.update(zero_lag=ctx.fir_combination, pickoff=ctx.pickoff, yardstick=ctx.yardstick)
    if "hp_hz" in s:
        s["hp_pole"] = math.exp(-2.0 * math.pi * s["hp_hz"] / ctx.fs)
        if not 0.0 <= s["hp_pole"] < 1.0:
            raise InputError(f"hp_hz {s['hp_hz']:g} Hz gives no usable high-pass at fs {ctx.fs:g} Hz")
    s.update(notch_fs_hz=ctx.fs, notch_dither_hz=ctx.settings["dither_hz"])
    return s


def _build_demod(name: str):
    def build(ctx: AxisContext):
        if name == "kalman" and ctx.fir_combination and not ctx.pickoff and ctx.yardstick:
            return _PipelineCore(ctx)  # bit-identical to rlgd_demod's KALMAN (tested)
        s = demod_settings(ctx)
        if name == "integer-period":
            period = s["period_samples"]
            if period is None:
                period = ctx.fs / s["dither_hz"]
            elif period == "measure":
                if ctx.first_chunk is None:
                    raise InputError("period_samples='measure' needs the first chunk")
                period = ctx.fs / measure_dither_hz(ctx.first_chunk, ctx.fs)
            if not 2.0 <= period <= 1024.0:
                raise InputError(f"the dither period is {period:g} samples; the moving average "
                                 f"takes 2 to 1024 (fs {ctx.fs:g} Hz, dither {s['dither_hz']:g} Hz)")
            s["period_samples"] = period
            ctx.settings["period_samples_used"] = float(period)
        needs_sos = name in ("kalman", "lms", "rls") and not ctx.pickoff
        return _DemodCore(name, ctx, ctx.design.bandpass_sos if needs_sos else None, s)
    return build


_W = ("w1", "w2")  # the strippers' two gains on the reference a(k), a(k-1)

register(Method(
    name="kalman", summary="the seed paper: FIR + Kalman stripper over the FIR's delay",
    settings=own_settings(KalmanSettings), strips=True, fir_combination_default=True, takes_pickoff=True,
    build=_build_demod("kalman"), gains="w1, w2 on the reference a(k), a(k-1)", gain_names=_W,
    lag="0 (fir_combination=False: 0, the stripped angle)"))
register(Method(
    name="fir", summary="high-rate sampling + the linear-phase FIR low-pass alone",
    settings={}, strips=False, fir_combination_default=False, takes_pickoff=False,
    build=_build_demod("fir"), lag="(taps - 1) / 2 samples (40 at the defaults)"))
register(Method(
    name="integer-period", summary="moving average over exactly one dither period (classical)",
    settings=own_settings(IntegerPeriodSettings), strips=False, fir_combination_default=False,
    takes_pickoff=False, build=_build_demod("integer-period"), lag="half a period"))
register(Method(
    name="lms", summary="LMS stripper on the high-passed increment (Widrow; Honeywell US 7440109)",
    settings=own_settings(LmsSettings),
    strips=True, fir_combination_default=False, takes_pickoff=True, build=_build_demod("lms"),
    gains="w1, w2 on the reference a(k), a(k-1)", gain_names=_W))
register(Method(
    name="rls", summary="RLS stripper with a forgetting factor, same error and reference as lms",
    settings=own_settings(RlsSettings),
    strips=True, fir_combination_default=False, takes_pickoff=True, build=_build_demod("rls"),
    gains="w1, w2 on the reference a(k), a(k-1)", gain_names=_W))
register(Method(
    name="notch", summary="adaptive notch on the dither, then the FIR (Zhang Di 2022)",
    settings=own_settings(NotchSettings),
    strips=True, fir_combination_default=False, takes_pickoff=False, build=_build_demod("notch"),
    gains="the lattice's c = -cos(2 pi f_notch / fs) and rho (bandwidth)", gain_names=("c", "rho"),
    lag="(taps - 1) / 2 samples (fir_combination=True: 0)"))

register(replace(REGISTRY["kalman"], name="kalman-paper",
                 summary="the seed paper's method as published (alias: kalman)"))


# --------------------------------------------------------------------------------------------------
# kalman-iq: the resonator-IQ estimator (docs/zero_latency_estimator.md)

#: Settings of kalman-iq that tuning from the data chooses; giving any of them turns tuning off.
IQ_TUNED_KEYS = ("iq_q_body", "iq_q_envelope", "iq_q_phasor")


def _check_lines(lines: list, ctx: AxisContext) -> None:
    """The user's vibration lines (iq_vibration_hz, already numbers > 0) against the sample rate:
    each below fs/2 (a line above would be seen at its alias: give that instead)."""
    for f in lines:
        if not f < ctx.fs / 2:
            raise InputError(f"setting iq_vibration_hz (gyro {ctx.gyro}): the line {f:g} Hz is not "
                             f"below fs/2 = {ctx.fs / 2:g} Hz (each must be in (0, fs/2))")


def _check_modes_kept(design, ctx: AxisContext) -> None:
    """Each line the user gave is a mode of the design: one that the design had to leave out
    (within MIN_TONE_SEPARATION_HZ of 0 Hz, of Nyquist, of the dither, a modelled harmonic, a
    coupled gyro's dither or another line) is an error, not a silent drop."""
    for note in design.dropped:
        if note.startswith("vibration mode "):
            line, why = note[len("vibration mode "):].split(": ", 1)
            others = design.tones_hz[:len(design.tones_hz) - len(design.body_tones_hz)]
            tones = f", tones at {', '.join(f'{f:g}' for f in others)} Hz" if others else ""
            raise InputError(f"setting iq_vibration_hz (gyro {ctx.gyro}): the line {line} is "
                             f"{why} (the model: the dither at {design.dither_hz:g} Hz{tones}); "
                             f"leave that line out")


class _IQCore(_GuardedCore):
    """rlgd_iqpipe behind the registry's process signature and the read-error guard (predicting
    with the estimator's own state); ``report`` says what it chose (the tuning itself is
    kalman_iq_tuning.tune_for_stream's)."""

    def __init__(self, ctx: AxisContext):
        s = ctx.settings
        iq = {k: s[k] for k in _settings.names(KalmanIQSettings) if k != "tune"}
        self.report: dict = {}
        # the vibration lines given (even none): tuning does not look for lines, the user knows
        lines_given = "iq_vibration_hz" in ctx.given
        if lines_given:  # before tuning, which would run its candidates without a bad line
            _check_lines(iq["iq_vibration_hz"], ctx)
            # which tones the model holds depends on fs, the dither, the harmonics and the
            # coupled tones only: the design with these settings says (cached, reused untuned)
            _check_modes_kept(kalman_iq.design_iqkf(ctx.fs, s["dither_hz"],
                                                    coupled_hz=ctx.coupled_hz, **iq), ctx)
        if s["tune"] and not set(IQ_TUNED_KEYS) & set(ctx.given):
            self.report["tuning"] = kalman_iq_tuning.tune_for_stream(
                ctx.first_chunk, ctx.fs, s["dither_hz"], ctx.design.fir_taps,
                coupled_hz=ctx.coupled_hz, precision=ctx.precision,
                whole_record=ctx.whole_record, guard=bool(ctx.guard),
                gaps=ctx.first_chunk_gaps, mode_search=not lines_given, **iq)
            # the three iq_q_* and, when tuning took modes, iq_vibration_hz and iq_q_vibration
            iq.update(self.report["tuning"].get("chosen", {}))
        elif ctx.tuned_before:  # what an earlier run's tuning chose, given back (settings file)
            self.report["tuning"] = {"from_settings": True,
                                     "chosen": {k: iq[k] for k in IQ_TUNED_KEYS}}
        self.design = kalman_iq.design_iqkf(ctx.fs, s["dither_hz"], coupled_hz=ctx.coupled_hz,
                                            **iq)
        guard = {"enabled": bool(ctx.guard)}  # off: it still bridges missing samples
        if "chosen" not in self.report.get("tuning", {}):  # the untuned design
            guard["k_sigma"] = _core.K_SIGMA_UNTUNED
            guard["step"] = False  # its innovations stray from its design's: no step detector
        else:  # nor, untuned, a lower agility spike, the rewind: the design's own agility
            self.design = kalman_iq.tuned_agility(self.design)
        self._p = _core.IQPipeline(ctx.design.fir_taps, self.design, precision=ctx.precision,
                                   guard=guard, fs=ctx.fs)
        self._fs = ctx.fs
        self._agile = self.design.agility is not None
        self._guard_report()
        # the modes the design holds (those tuning found, less any too close to another tone):
        # what a settings file keeps, to give the same design back
        self.report.update({**iq, "iq_tones_hz": list(self.design.tones_hz),
                            "iq_vibration_hz": list(self.design.body_tones_hz),
                            "iq_dropped": list(self.design.dropped),
                            "iq_states": self.design.num_states,
                            "iq_innovation_var_pulses2": self.design.innovation_var,
                            "dither_hz_tracked": float(s["dither_hz"])})

    def reset(self):
        self._p.reset()
        self.report["dither_hz_tracked"] = float(self.design.dither_hz)
        if self.design.agility is not None:
            self.report["agile_episodes"] = self.report["agile_samples"] = 0
            self.report["agile_abandoned"] = 0
        self._guard_report()

    def process(self, counts, pickoff, zero_lag, fir, stripped, gains, gaps=None, rejected=None):
        omega = np.empty(counts.shape[0])
        self._p.process(counts, zero_lag, fir, stripped, gains, omega, gaps=gaps, rejected=rejected)
        self._track(omega, counts.shape[0], self.report)

    def block_done(self, n: int, buffers: _core.BlockBuffers, settings: dict) -> None:
        self._track(buffers.omega_items, n, settings)

    def _track(self, omega: np.ndarray, n: int, settings: dict) -> None:
        """The tracked frequency (of omega[n - 1], rad/sample), the agility counts and the guard's
        into ``report`` (and ``settings``, when it is another dict)."""
        report = self.report
        if n:
            hz = float(omega[n - 1]) * self._fs / (2 * math.pi)
            report["dither_hz_tracked"] = settings["dither_hz_tracked"] = hz
        if self._agile:
            e, s, a = self._p.agile_counts()
            report["agile_episodes"] = settings["agile_episodes"] = e
            report["agile_samples"] = settings["agile_samples"] = s
            report["agile_abandoned"] = settings["agile_abandoned"] = a
        self._p.guard.update_stats(self._guard_rep)


class _IQEstimatorCore:
    """kalman-iq's estimator alone, for the cost column (``ctx.yardstick`` False): rlgd_demod's
    KALMAN_IQ without the yardstick FIR and without the guard (and so without agility, which only
    rlgd_iqpipe carries: while quiet it costs one comparison a sample)."""

    def __init__(self, ctx: AxisContext, design):
        self.design, self.report = design, {}
        cfg = _core.iq_demod_config(design, ctx.fs, ctx.settings["iq_track_limit_hz"], False)
        self._p = _core.Demod("kalman-iq", None, None, {}, precision=ctx.precision, config=cfg)

    def reset(self):
        self._p.reset()

    def recoveries(self) -> int:
        return self._p.recoveries()

    def process(self, counts, pickoff, zero_lag, fir, stripped, gains, gaps=None, rejected=None):
        self._p.process(counts, None, zero_lag, fir, stripped, gains)


def _build_iq(ctx: AxisContext):
    core = _IQCore(ctx)
    return core if ctx.yardstick else _IQEstimatorCore(ctx, core.design)


register(Method(
    name="kalman-iq",
    summary="resonator-IQ Kalman: dither phasor + harmonics + body to jerk, tuned from the data",
    settings=own_settings(KalmanIQSettings), strips=False, fir_combination_default=False,
    takes_pickoff=False, build=_build_iq, gains="the dither phasor's in-phase and quadrature parts, pulses",
    gain_names=("phasor_i", "phasor_q"), gain_labels=("dither phasor I", "dither phasor Q"),
    gain_unit="pulses",
    # tuned on the first chunk unless tune is off or a tuned parameter is given
    needs_data=lambda own, given: bool(own.get("tune")) and not set(IQ_TUNED_KEYS) & set(given),
    lag="0"))
