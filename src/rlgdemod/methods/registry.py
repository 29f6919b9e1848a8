"""The registry of demodulation methods: what each one is called, its own settings and how its
compiled core is built.

A method is a :class:`Method`; :data:`REGISTRY` maps its name to it, and :func:`register` adds one.
Adding a method takes a :class:`Method` with a ``build`` function returning an object with
``process(counts, pickoff, zero_lag, fir, stripped, gains)`` and ``reset()`` (see :class:`_PipelineCore`
for a three-line adapter), and a ``register(...)`` call below; ``demodulate``, ``Demodulator``, the
comparison and the command line pick it up from here.

Method settings (all per axis; units in the names where they have one):

* ``kalman``: ``q1``, ``q2``, ``q3``, ``r``, ``p_gain``, ``p3``, ``p4`` (see :mod:`rlgdemod.methods.reference`).
* ``lms``: ``lms_mu`` (step, 1/pulses^2), ``hp_hz`` (corner of the high-pass on the increments, Hz).
* ``rls``: ``rls_lambda`` (forgetting factor), ``rls_p0`` (initial covariance, 1/pulses^2), ``hp_hz``.
* ``notch``: ``notch_bandwidth_hz``, ``notch_mu`` (frequency-tracking step, 0 = fixed notch),
  ``notch_track_hz`` (how far the notch may move from ``dither_hz``).
* ``integer-period``: ``period_samples`` (None: ``fs / dither_hz``; ``"measure"``: from the dither
  frequency measured on the data, see :func:`measure_dither_hz`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from rlgdemod.core import binding as _core
from rlgdemod.design.autoconfig import detect_dither
from rlgdemod.errors import InputError
from rlgdemod.methods import kalman_iq
from rlgdemod.methods.kalman_iq import DEFAULT_IQ, MANOEUVRE_ACCEL, Q_BODY_SAFE, fir_acceleration
from rlgdemod.methods.reference import DEFAULT_KALMAN

#: Defaults of the LMS and RLS strippers' settings (the C core's rlgd_lms/rls_default_config at
#: 4 kHz; docs/methods.md says what they were tuned on).
DEFAULT_LMS = {"lms_mu": 3e-6, "hp_hz": 70.0}
DEFAULT_RLS = {"rls_lambda": 0.95, "rls_p0": 1e-2, "hp_hz": 70.0}
#: Defaults of the adaptive notch (its centre starts at ``dither_hz``).
DEFAULT_NOTCH = {"notch_bandwidth_hz": 20.0, "notch_mu": 1e-2, "notch_track_hz": 20.0}
#: Default of the integer-period moving average.
DEFAULT_INTEGER_PERIOD = {"period_samples": None}


def _positive(name, v, axis):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"setting {name} (axis {axis}) must be a number, got {v!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"setting {name} (axis {axis}) must be positive and finite, got {v!r}")
    return x


def _non_negative(name, v, axis):
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"setting {name} (axis {axis}) must be a number, got {v!r}") from None
    if not (math.isfinite(x) and x >= 0):
        raise InputError(f"setting {name} (axis {axis}) must be >= 0 and finite, got {v!r}")
    return x


def _fraction(lo_open: bool, hi_open: bool):
    def check(name, v, axis):
        x = _non_negative(name, v, axis)
        if (x <= 0 if lo_open else x < 0) or (x >= 1 if hi_open else x > 1):
            rng = f"{'(' if lo_open else '['}0, 1{')' if hi_open else ']'}"
            raise InputError(f"setting {name} (axis {axis}) must be in {rng}, got {v!r}")
        return x
    return check


def _bounded(hi: float):
    """Positive and at most ``hi``: beyond it the method's arithmetic is no longer meaningful."""
    def check(name, v, axis):
        x = _positive(name, v, axis)
        if x > hi:
            raise InputError(f"setting {name} (axis {axis}) must be at most {hi:g}, got {v!r}")
        return x
    return check


def _period(name, v, axis):
    if v is None or v == "measure":
        return v
    x = _positive(name, v, axis)
    if not 2.0 <= x <= 1024.0:
        raise InputError(f"setting {name} (axis {axis}) must be 2 to 1024 samples (the core's "
                         f"capacity), None (fs / dither_hz) or 'measure', got {v!r}")
    return x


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
        The method's own settings: name -> (default, check(name, value, axis) -> value).
    strips : bool
        It has a dither estimate d(k): ``zero_lag=True`` puts it into the FIR combination.
    zero_lag_default : bool
        ``zero_lag`` when not given.
    takes_pickoff : bool
        It can use an external dither pickoff as its reference.
    build : callable
        ``build(ctx) -> core``: ``ctx`` is an :class:`AxisContext`; the core has ``process(counts,
        pickoff, zero_lag, fir, stripped, gains)`` and ``reset()``.
    gains : str
        What ``DemodResult.gains`` holds for it.
    lag : str
        The latency of its ``zero_lag`` output, in words.
    """

    name: str
    summary: str
    settings: dict
    strips: bool
    zero_lag_default: bool
    takes_pickoff: bool
    build: Callable
    gains: str = "NaN (no gains)"
    lag: str = "0"
    #: ``needs_data(own_settings, given) -> bool``: build from the first chunk (a setting is
    #: measured or tuned on it); ``given``: the names of the settings the user gave.
    needs_data: Callable = lambda own, given: own.get("period_samples") == "measure"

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
    zero_lag: bool
    pickoff: bool
    yardstick: bool = True  # also compute .fir when the method does not need it
    coupled_hz: tuple = ()  # the other gyros' dither frequencies, Hz (several axes)
    given: frozenset = frozenset()  # the setting names the user gave
    first_chunk: np.ndarray | None = field(default=None, repr=False)  # unwrapped counts
    first_chunk_gaps: np.ndarray | None = field(default=None, repr=False)  # samples missing before each
    whole_record: bool = False  # the first chunk is the whole record (demodulate())
    guard: bool = True  # the read-error guard in front of the method (rlgd_guard)


REGISTRY: dict[str, Method] = {}


def register(method: Method) -> Method:
    """Add ``method`` to the registry (replacing one of the same name) and return it."""
    REGISTRY[method.name] = method
    return method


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

    def recoveries(self) -> int:
        return self._p.recoveries()

    def recovery_burst(self) -> tuple[int, int]:
        return self._p.recovery_burst()

    def _guard_report(self) -> None:
        g = self._p.guard
        self.report["read_error_guard"] = {**g.settings, **g.stats()}


class _PipelineCore(_GuardedCore):
    """rlgd_pipeline behind the registry's process signature (the paper's method, as before),
    behind the read-error guard."""

    def __init__(self, ctx: AxisContext):
        kal = {k: ctx.settings[k] for k in DEFAULT_KALMAN}
        self._p = _core.Pipeline(ctx.design.fir_taps, ctx.design.bandpass_sos, kal,
                                 precision=ctx.precision, guard=_side_guard(ctx))
        self.report: dict = {}
        self._guard_report()

    def reset(self):
        self._p.reset()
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

    def reset(self):
        self._p.reset()
        self._guard_report()

    def process(self, counts, pickoff, zero_lag, fir, stripped, gains, gaps=None, rejected=None):
        self._p.process(counts, pickoff, zero_lag, fir, stripped, gains, gaps=gaps,
                        rejected=rejected)
        self._guard_report()


def demod_settings(ctx: AxisContext) -> dict:
    s = dict(ctx.settings)
    s.update(zero_lag=ctx.zero_lag, pickoff=ctx.pickoff, yardstick=ctx.yardstick)
    if "hp_hz" in s:
        s["hp_pole"] = math.exp(-2.0 * math.pi * s["hp_hz"] / ctx.fs)
        if not 0.0 <= s["hp_pole"] < 1.0:
            raise InputError(f"hp_hz {s['hp_hz']:g} Hz gives no usable high-pass at fs {ctx.fs:g} Hz")
    s.update(notch_fs_hz=ctx.fs, notch_dither_hz=ctx.settings["dither_hz"])
    return s


def _build_demod(name: str):
    def build(ctx: AxisContext):
        if name == "kalman" and ctx.zero_lag and not ctx.pickoff and ctx.yardstick:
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


_KALMAN_CHECKS = {k: (v, _positive) for k, v in DEFAULT_KALMAN.items()}

register(Method(
    name="kalman", summary="the seed paper: FIR + Kalman stripper over the FIR's delay",
    settings=_KALMAN_CHECKS, strips=True, zero_lag_default=True, takes_pickoff=True,
    build=_build_demod("kalman"), gains="w1, w2 on the reference a(k), a(k-1)",
    lag="0 (zero_lag=False: 0, the stripped angle)"))
register(Method(
    name="fir", summary="high-rate sampling + the linear-phase FIR low-pass alone",
    settings={}, strips=False, zero_lag_default=False, takes_pickoff=False,
    build=_build_demod("fir"), lag="(taps - 1) / 2 samples (40 at the defaults)"))
register(Method(
    name="integer-period", summary="moving average over exactly one dither period (classical)",
    settings={"period_samples": (None, _period)}, strips=False, zero_lag_default=False,
    takes_pickoff=False, build=_build_demod("integer-period"), lag="half a period"))
register(Method(
    name="lms", summary="LMS stripper on the high-passed increment (Widrow; Honeywell US 7440109)",
    settings={"lms_mu": (DEFAULT_LMS["lms_mu"], _positive), "hp_hz": (DEFAULT_LMS["hp_hz"], _positive)},
    strips=True, zero_lag_default=False, takes_pickoff=True, build=_build_demod("lms"),
    gains="w1, w2 on the reference a(k), a(k-1)"))
register(Method(
    name="rls", summary="RLS stripper with a forgetting factor, same error and reference as lms",
    settings={"rls_lambda": (DEFAULT_RLS["rls_lambda"], _fraction(True, False)),
              "rls_p0": (DEFAULT_RLS["rls_p0"], _bounded(1e3)), "hp_hz": (DEFAULT_RLS["hp_hz"], _positive)},
    strips=True, zero_lag_default=False, takes_pickoff=True, build=_build_demod("rls"),
    gains="w1, w2 on the reference a(k), a(k-1)"))
register(Method(
    name="notch", summary="adaptive notch on the dither, then the FIR (Zhang Di 2022)",
    settings={"notch_bandwidth_hz": (DEFAULT_NOTCH["notch_bandwidth_hz"], _positive),
              "notch_mu": (DEFAULT_NOTCH["notch_mu"], _fraction(False, True)),
              "notch_track_hz": (DEFAULT_NOTCH["notch_track_hz"], _non_negative)},
    strips=True, zero_lag_default=False, takes_pickoff=False, build=_build_demod("notch"),
    gains="the lattice's c = -cos(2 pi f_notch / fs) and rho (bandwidth)",
    lag="(taps - 1) / 2 samples (zero_lag=True: 0)"))

register(replace(REGISTRY["kalman"], name="kalman-paper",
                 summary="the seed paper's method as published (alias: kalman)"))


# --------------------------------------------------------------------------------------------------
# kalman-iq: the resonator-IQ estimator (docs/zero_latency_estimator.md)

def _iq_checks() -> dict:
    def whole(lo, hi):
        def check(name, v, axis):
            if isinstance(v, bool) or not float(v).is_integer() or not lo <= int(v) <= hi:
                raise InputError(f"setting {name} (axis {axis}) must be a whole number {lo} to "
                                 f"{hi}, got {v!r}")
            return int(v)
        return check

    def flag(name, v, axis):
        if not isinstance(v, (bool, np.bool_, int)) or v not in (0, 1):
            raise InputError(f"setting {name} (axis {axis}) must be True or False, got {v!r}")
        return bool(v)

    checks = {"iq_body_order": whole(2, 4), "iq_max_harmonic": whole(1, 15),
              "iq_track_gain": _fraction(False, False), "iq_track_block": whole(1, 1 << 20),
              "iq_track_limit_hz": _non_negative, "tune": flag, "iq_agile": flag}
    return {k: (v, checks.get(k, _positive)) for k, v in DEFAULT_IQ.items()}


#: Settings of kalman-iq that tuning from the data chooses; giving any of them turns tuning off.
IQ_TUNED_KEYS = ("iq_q_body", "iq_q_envelope", "iq_q_phasor")


class _IQCore(_GuardedCore):
    """rlgd_iqpipe behind the registry's process signature and the read-error guard (predicting
    with the estimator's own state); ``report`` says what it chose."""

    def __init__(self, ctx: AxisContext):
        s = ctx.settings
        iq = {k: s[k] for k in _iq_checks() if k != "tune"}
        self.report: dict = {}
        tuned_given = [k for k in IQ_TUNED_KEYS if k in ctx.given]
        if s["tune"] and not tuned_given:
            z = ctx.first_chunk
            need = int(round(1.0 * ctx.fs)) + ctx.design.delay_samples
            if z is not None and z.shape[0] >= need:
                self.report["tuning"] = self._tune(ctx, z, iq)
                iq.update(self.report["tuning"]["chosen"])
            else:
                have = 0 if z is None else z.shape[0]
                self.report["tuning"] = {"skipped": f"first chunk of {have} samples, tuning needs "
                                                    f"{need}: defaults used (iq_q_body "
                                                    f"{iq['iq_q_body']:g}, manoeuvre-safe)"}
        self.design = kalman_iq.design_iqkf(ctx.fs, s["dither_hz"], coupled_hz=ctx.coupled_hz, **iq)
        guard = {"enabled": bool(ctx.guard)}  # off: it still bridges missing samples
        if "chosen" not in self.report.get("tuning", {}):  # the untuned design
            guard["k_sigma"] = _core.K_SIGMA_UNTUNED
        self._p = _core.IQPipeline(ctx.design.fir_taps, self.design, precision=ctx.precision,
                                   guard=guard, fs=ctx.fs)
        self._fs = ctx.fs
        self._guard_report()
        self.report.update({**iq, "iq_tones_hz": list(self.design.tones_hz),
                            "iq_dropped": list(self.design.dropped),
                            "iq_states": self.design.num_states,
                            "iq_innovation_var_pulses2": self.design.innovation_var,
                            "dither_hz_tracked": float(s["dither_hz"])})

    @staticmethod
    def _tune(ctx: AxisContext, z: np.ndarray, iq: dict) -> dict:
        """Tune on the record's start and, for a whole record, on its most agile stretch too; on a
        start alone that held no manoeuvre, keep iq_q_body at the manoeuvre-safe floor."""
        fs, taps, seconds = ctx.fs, ctx.design.fir_taps, 4.0
        win = int(round(seconds * fs))
        to_si = fs * fs  # pulses/sample^2 -> pulses/s^2
        gaps = ctx.first_chunk_gaps
        scan = fir_acceleration
        if gaps is not None and np.any(gaps):
            # a gap's whole increment in one sample is no acceleration: scan the stretches between
            cuts = np.concatenate([[0], np.flatnonzero(gaps), [z.shape[0]]])

            def scan(x, h):
                best = (0.0, 0)
                for a, b in zip(cuts[:-1], cuts[1:]):
                    b = min(b, x.shape[0])
                    if b - a > 2 * len(h):
                        acc, where = fir_acceleration(x[a:b], h)
                        best = max(best, (acc, int(a) + where))
                return best
        a0, _ = scan(z[:win], taps)
        starts, note = [0], None
        if ctx.whole_record and z.shape[0] > win:
            a_all, where = scan(z, taps)
            if a_all >= MANOEUVRE_ACCEL and a_all > 1.5 * a0:
                starts.append(int(min(max(where - win // 2, 0), z.shape[0] - win)))
                note = (f"the record's most agile stretch (peak {a_all * to_si:.3g} pulses/s^2 at "
                        f"{where / fs:.2f} s) is later than the first {seconds:g} s (peak "
                        f"{a0 * to_si:.3g} pulses/s^2): tuned on both, worst window's score")
            else:
                note = (f"whole record scanned: peak acceleration {a_all * to_si:.3g} pulses/s^2, "
                        f"{'within' if a_all <= 1.5 * a0 or a_all < MANOEUVRE_ACCEL else 'beyond'} "
                        f"the first {seconds:g} s's {a0 * to_si:.3g}: tuned on the start")
        best, scores = kalman_iq.tune_iqkf(z, fs, ctx.settings["dither_hz"], taps,
                                           coupled_hz=ctx.coupled_hz, precision=ctx.precision,
                                           seconds=seconds, starts=starts, guard=bool(ctx.guard),
                                           gaps=ctx.first_chunk_gaps, **iq)
        best = dict(best)
        if not ctx.whole_record and a0 < MANOEUVRE_ACCEL and best["iq_q_body"] < Q_BODY_SAFE:
            note = (f"no motion in the tuning window (peak acceleration {a0 * to_si:.3g} pulses/s^2, "
                    f"below {MANOEUVRE_ACCEL * to_si:.3g}) and the rest of the stream unseen: "
                    f"iq_q_body kept >= {Q_BODY_SAFE:g} (tuning chose {best['iq_q_body']:g}) so later "
                    f"manoeuvres are followed (acceleration steps of 400 deg/s^2 at 0.466 arcsec/pulse "
                    f"= 8e5 pulses/s^2 tested)")
            best["iq_q_body"] = Q_BODY_SAFE
        rep = {"criterion": "rms + 0.1 max of zero_lag - aligned FIR, pulses (worst window), then "
                            "the innovations' likelihood for a more agile body (nll per sample)",
               "samples": int(min(z.shape[0], win)), "window_starts": [int(a) for a in starts],
               "accel_first_window_pulses_s2": a0 * to_si,
               "candidates": [{**c, "score_pulses": sc, "nll": nll} for c, sc, nll in scores],
               "chosen": best}
        if note:
            rep["guard"] = note
        return rep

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
        if counts.shape[0]:
            self.report["dither_hz_tracked"] = float(omega[-1] * self._fs / (2 * math.pi))
        if self.design.agility is not None:
            (self.report["agile_episodes"], self.report["agile_samples"],
             self.report["agile_abandoned"]) = self._p.agile_counts()
        self._guard_report()


register(Method(
    name="kalman-iq",
    summary="resonator-IQ Kalman: dither phasor + harmonics + body to jerk, tuned from the data",
    settings=_iq_checks(), strips=False, zero_lag_default=False, takes_pickoff=False,
    build=_IQCore, gains="the dither phasor's in-phase and quadrature parts, pulses",
    # tuned on the first chunk unless tune is off or a tuned parameter is given
    needs_data=lambda own, given: bool(own.get("tune")) and not set(IQ_TUNED_KEYS) & set(given),
    lag="0"))
