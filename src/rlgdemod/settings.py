"""Every demodulator setting, written once.

One :class:`Setting` per name (:data:`SETTINGS`): its type, default, unit, the methods that use
it, the C core's field it becomes (struct and member) and one line of help. Everything else is
derived from here, so that nothing can disagree:

* the command line's flags and their help (:func:`cli_help`; ``rlgdemod demod --help``);
* the Python defaults (``DEFAULT_FILTER_SETTINGS``, ``DEFAULT_KALMAN``, ``DEFAULT_IQ``,
  ``DEFAULT_LMS``...: :func:`defaults` of a group);
* the settings tables of README.md and docs/methods.md (:func:`markdown_table`; tests/test_api.py
  holds the files to it, ``python docs/settings_tables.py`` rewrites them);
* the C core's ``rlgd_*_default_config`` constants, which a test reads through the binding and
  holds against :attr:`Setting.default` at the C defaults' reference conditions
  (:data:`C_REFERENCE`).

The settings come in typed groups, one per part of a method, dataclasses whose fields map onto a
C config (:class:`FilterSettings`, :class:`KalmanSettings`, :class:`KalmanIQSettings`,
:class:`LmsSettings`, :class:`RlsSettings`, :class:`NotchSettings`,
:class:`IntegerPeriodSettings`, :class:`InputSettings`). :func:`rlgdemod.demodulate` and
:class:`rlgdemod.Demodulator` take them with ``settings=`` or, as before, their fields as
keywords. A field left at None is "not given": found or tuned from the data where the help says
so, else the default. A list (one value per gyro) works in a field as in a keyword (for
``iq_vibration_hz``, whose value is a list, a list of lists: :func:`per_gyro`).

This module is a bottom layer: it imports numpy and, of the package, :mod:`rlgdemod.errors` only.

Why this module is long (about 740 lines): it is the registry, one thing by design. Every setting
is written here once, with its check and its conversion to the C field, beside what is derived from
it (flags, help, defaults, the docs tables); split, the one place where a setting is read whole
would become several, which is what the registry exists to prevent.

Examples
--------
>>> from rlgdemod.settings import SETTINGS, KalmanSettings, defaults
>>> s = SETTINGS["lms_mu"]
>>> s.default, s.unit, s.methods, s.c_fields
(3e-06, '1/pulses^2', ('lms',), ('rlgd_lms_config.mu', 'rlgd_demod_lms_settings.mu'))
>>> defaults(KalmanSettings)["q3"]
0.05
>>> as_keywords(KalmanSettings(q3=0.1))["q3"]
0.1
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from rlgdemod.errors import InputError

#: The conditions the C core's ``rlgd_*_default_config`` constants are written for: the seed
#: paper's sample rate and dither frequency (the C configs hold a few settings in those terms:
#: the high-pass pole, the notch's rates, the moving average's period).
C_REFERENCE = {"fs": 4000.0, "dither_hz": 343.0}


# --------------------------------------------------------------------------------------------------
# checks: value -> value, an InputError naming the setting (and the gyro) otherwise


def _subject(name, gyro) -> str:
    """How a message names the value: a gyro's setting with its gyro, an argument by its name."""
    return name if gyro is None else f"setting {name} (gyro {gyro})"


def _number(name, v, gyro=None) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"{_subject(name, gyro)} must be a number, got {v!r}") from None
    if isinstance(v, bool):
        raise InputError(f"{_subject(name, gyro)} must be a number, got {v!r}")
    return x


def positive(name, v, gyro=None, *, what: str = "positive and finite") -> float:
    """A finite number > 0: the one positive-number check of the package (the settings', the
    sample rate's, the filter and estimator designs' arguments). ``gyro`` is None for an argument
    (the message names it alone); ``what`` is the message's word for the value.

    >>> positive("fs", "4e3")
    4000.0
    >>> positive("fs", 0, what="a positive sample rate in Hz")
    Traceback (most recent call last):
    ...
    rlgdemod.errors.InputError: fs must be a positive sample rate in Hz, got 0
    """
    x = _number(name, v, gyro)
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"{_subject(name, gyro)} must be {what}, got {v!r}")
    return x


def non_negative(name, v, gyro) -> float:
    """A finite number >= 0."""
    x = _number(name, v, gyro)
    if not (math.isfinite(x) and x >= 0):
        raise InputError(f"setting {name} (gyro {gyro}) must be >= 0 and finite, got {v!r}")
    return x


def fraction(lo_open: bool, hi_open: bool) -> Callable:
    """A number in [0, 1], each end open or closed."""
    def check(name, v, gyro):
        x = non_negative(name, v, gyro)
        if (x <= 0 if lo_open else x < 0) or (x >= 1 if hi_open else x > 1):
            rng = f"{'(' if lo_open else '['}0, 1{')' if hi_open else ']'}"
            raise InputError(f"setting {name} (gyro {gyro}) must be in {rng}, got {v!r}")
        return x
    return check


def bounded(hi: float) -> Callable:
    """Positive and at most ``hi``: beyond it the method's arithmetic is no longer meaningful."""
    def check(name, v, gyro):
        x = positive(name, v, gyro)
        if x > hi:
            raise InputError(f"setting {name} (gyro {gyro}) must be at most {hi:g}, got {v!r}")
        return x
    return check


def whole(lo: int, hi: int) -> Callable:
    """A whole number from ``lo`` to ``hi``."""
    def check(name, v, gyro):
        try:
            ok = not isinstance(v, bool) and float(v).is_integer() and lo <= int(v) <= hi
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            raise InputError(f"setting {name} (gyro {gyro}) must be a whole number {lo} to {hi}, "
                             f"got {v!r}")
        return int(v)
    return check


def flag(name, v, gyro) -> bool:
    """True or False (1 or 0, as the command line gives it)."""
    if not isinstance(v, (bool, np.bool_, int)) or v not in (0, 1):
        raise InputError(f"setting {name} (gyro {gyro}) must be True or False, got {v!r}")
    return bool(v)


def lines_hz(name, v, gyro):
    """A list of frequencies, each > 0 and finite, Hz (a number: a list of one; None or an empty
    list: none). Where they may lie (below fs/2, clear of the dither's tones) the design checks,
    knowing fs and the dither (rlgdemod.methods.registry)."""
    if v is None:
        return []
    values = list(v) if isinstance(v, (list, tuple, np.ndarray)) and not isinstance(v, str) else [v]
    out = []
    for x in values:
        try:
            f = float(x)
        except (TypeError, ValueError):
            f = float("nan")
        if isinstance(x, (bool, str)) or not (math.isfinite(f) and f > 0):
            raise InputError(f"{_subject(name, gyro)} must be a list of frequencies in Hz, each "
                             f"positive and finite, got {v!r}")
        out.append(f)
    return out


def period(name, v, gyro):
    """None (fs / dither_hz), "measure", or 2 to 1024 samples (the core's capacity)."""
    if v is None or (isinstance(v, str) and v == "measure"):
        return v
    x = positive(name, v, gyro)
    if not 2.0 <= x <= 1024.0:
        raise InputError(f"setting {name} (gyro {gyro}) must be 2 to 1024 samples (the core's "
                         f"capacity), None (fs / dither_hz) or 'measure', got {v!r}")
    return x


# --------------------------------------------------------------------------------------------------
# C conversions: (value, fs, dither_hz) -> the C field's value, where the C config holds it in
# other terms than the setting


def hp_pole(hp_hz, fs, dither_hz) -> float:
    """The high-pass corner, Hz -> its pole R = exp(-2 pi hp_hz / fs)."""
    return math.exp(-2.0 * math.pi * float(hp_hz) / fs)


def period_of(period_samples, fs, dither_hz) -> float:
    """None -> fs / dither_hz samples (one dither period); a number as it is."""
    return fs / dither_hz if period_samples is None else float(period_samples)


def period_s_of(period_samples, fs, dither_hz) -> float:
    """None -> 0 (rlgd_demod_config: one dither period); samples -> seconds."""
    return 0.0 if period_samples is None else float(period_samples) / fs


def seconds_of(samples, fs, dither_hz) -> float:
    """Samples -> seconds."""
    return float(samples) / fs


def count_of(values, fs, dither_hz) -> int:
    """A list -> how many it holds (the C config holds the count; the values are elsewhere)."""
    return len(values or ())


def rad_per_sample(hz, fs, dither_hz) -> float:
    """Hz -> rad/sample."""
    return 2.0 * math.pi * float(hz) / fs


# --------------------------------------------------------------------------------------------------
# the registry


@dataclass(frozen=True)
class Setting:
    """One demodulator setting.

    Attributes
    ----------
    name : str
        The keyword (``demodulate(..., name=value)``), the field of its group, and the flag
        ``--name-with-dashes``.
    type : str
        What it takes, in words (``"float"``, ``"int"``, ``"bool"``, ``"float, None or
        'measure'"``...).
    default : object
        The value used when it is not given (and, for a setting found or tuned from the data, when
        that does not happen: ``tune=False``, a ``dither_hz`` for the filters' design alone).
    unit : str
        Its unit ("" for a dimensionless number).
    methods : tuple of str
        The methods it acts on.
    c_fields : tuple of str
        The C core's fields it becomes, ``"struct.member"`` (empty: it designs something that is
        handed over, e.g. the FIR taps, or Python uses it alone).
    help : str
        One line.
    default_text : str
        The default as README, docs and ``--help`` state it (e.g. "found in the data").
    to_c : dict
        ``{field: (value, fs, dither_hz) -> the C field's value}`` for the fields that hold it in
        other terms (the LMS's pole, the moving average's period in s...); the others hold it as
        it is.
    check : callable or None
        ``(name, value, gyro) -> value`` (an InputError if it is wrong); None: the design checks it.
    cli : bool
        Whether ``rlgdemod demod`` and ``report`` have a ``--flag`` for it (``precision`` is
        Python's; ``--counter-bits`` is a reading option of its own).
    group : str
        The typed group it belongs to (its class name).
    listed : bool
        Its value is itself a list (one gyro's lines): a list of numbers is every gyro's, one value
        per gyro is a list of lists (:func:`per_gyro`).
    """

    name: str
    type: str
    default: Any
    unit: str
    methods: tuple
    c_fields: tuple
    help: str
    default_text: str
    to_c: dict
    check: Callable | None
    cli: bool
    group: str
    listed: bool = False

    @property
    def flag(self) -> str:
        """The command-line flag."""
        return "--" + self.name.replace("_", "-")

    def c_value(self, value=None, fs: float = C_REFERENCE["fs"],
                dither_hz: float = C_REFERENCE["dither_hz"], field: str | None = None):
        """``value`` (default: the default) as the C field ``field`` (default: the first) holds
        it, at ``fs`` and ``dither_hz``."""
        value = self.default if value is None and self.default is not None else value
        convert = self.to_c.get(field or (self.c_fields[0] if self.c_fields else ""))
        return value if convert is None else convert(value, fs, dither_hz)


def _setting(default, unit: str, help: str, *, type: str = "float", c=(), to_c=(), check=None,
             default_text: str | None = None, methods: tuple | None = None, cli: bool = True,
             from_data: bool = False, listed: bool = False):
    """A field of a settings group. ``from_data``: when not given it is found or tuned from the
    record, so the group's field is None ("not given") while the registry keeps ``default``.
    ``listed``: its value is a list (:attr:`Setting.listed`)."""
    meta = {"default": default, "unit": unit, "help": help, "type": type, "c": tuple(c),
            "to_c": dict(to_c), "check": check, "default_text": default_text, "methods": methods,
            "cli": cli, "listed": listed}
    return field(default=None if from_data else default, metadata=meta)


ALL_METHODS = ("kalman-iq", "kalman-paper", "kalman", "fir", "integer-period", "lms", "rls", "notch")
_BANDPASS_USERS = ("kalman-paper", "kalman", "lms", "rls")


@dataclass
class FilterSettings:
    """The FIR low-pass (every method's ``.fir`` yardstick) and the band-pass dither reference
    (kalman-paper, lms and rls without a pickoff); Python designs them, the C core gets the taps
    and sections (rlgdemod.design.filters)."""

    methods: ClassVar[tuple] = ALL_METHODS

    dither_hz: float | None = _setting(
        343.0, "Hz", "the dither frequency: the band-pass's centre, the notch's start, kalman-iq's "
        "resonator", c=("rlgd_notch_config.dither_hz", "rlgd_demod_config.dither_hz"),
        check=positive, from_data=True,
        default_text="found in the data (each gyro's, in its first second)")
    fir_taps: int = _setting(
        81, "taps", "FIR low-pass length, odd; its delay D = (taps - 1) / 2 samples", type="int",
        default_text="81 with dither_hz given; found in the data: the fewest from 81 for 100 dB "
        "at the dither")
    fir_pass_hz: float = _setting(30.0, "Hz", "FIR pass-band edge")
    fir_stop_hz: float = _setting(
        310.0, "Hz", "FIR stop-band edge (equiripple, Parks-McClellan)",
        default_text="310 (dither found in the data below 344 Hz: 0.9 times it)")
    bp_pass_width_hz: float = _setting(
        10.0, "Hz", "band-pass width between its -bp_pass_db points (338-348 Hz at 343 Hz)",
        methods=_BANDPASS_USERS)
    bp_stop_width_hz: float = _setting(
        60.0, "Hz", "band-pass distance between its stop edges (313/373 Hz at 343 Hz)",
        methods=_BANDPASS_USERS)
    bp_pass_db: float = _setting(3.0, "dB", "band-pass loss allowed at its pass edges",
                                 methods=_BANDPASS_USERS)
    bp_stop_db: float = _setting(60.0, "dB", "band-pass attenuation required at its stop edges",
                                 methods=_BANDPASS_USERS)
    bp_order: int | None = _setting(
        None, "sections", "band-pass Butterworth order", type="int or None",
        default_text="the smallest that meets the spec (4)", methods=_BANDPASS_USERS)


@dataclass
class KalmanSettings:
    """The seed paper's Kalman stripper (kalman-paper, alias kalman): ``rlgd_kalman_config``."""

    methods: ClassVar[tuple] = ("kalman-paper", "kalman")

    q1: float = _setting(3e-4, "1/sample", "random-walk std of the gain w1",
                         c=("rlgd_kalman_config.q1",), check=positive)
    q2: float = _setting(3e-4, "1/sample", "random-walk std of the gain w2",
                         c=("rlgd_kalman_config.q2",), check=positive)
    q3: float = _setting(0.05, "pulses", "random-walk std of the angle's second difference",
                         c=("rlgd_kalman_config.q3",), check=positive)
    r: float = _setting(0.1, "pulses^2", "measurement noise variance (quantisation alone: 1/12)",
                        c=("rlgd_kalman_config.r",), check=positive)
    p_gain: float = _setting(1.0, "", "initial variance of w1, w2",
                             c=("rlgd_kalman_config.p_gain",), check=positive)
    p3: float = _setting(1e4, "pulses^2", "initial variance of theta_k",
                         c=("rlgd_kalman_config.p3",), check=positive)
    p4: float = _setting(1e4, "pulses^2", "initial variance of theta_k-1",
                         c=("rlgd_kalman_config.p4",), check=positive)


@dataclass
class KalmanIQSettings:
    """The resonator-IQ estimator (kalman-iq): Python designs its model and steady-state gain
    (rlgdemod.methods.kalman_iq.design_iqkf), ``rlgd_iqkf_config`` gets the rest."""

    methods: ClassVar[tuple] = ("kalman-iq",)

    iq_body_order: int = _setting(
        4, "states", "body states: angle, rate, acceleration, jerk (2 to 4)", type="int",
        c=("rlgd_iqkf_config.body_order", "rlgd_demod_iqkf_settings.body_order"), check=whole(2, 4))
    iq_q_body: float | None = _setting(
        1e-3, "pulses/sample^(order-1)", "random-walk std of the highest body derivative",
        check=positive, from_data=True,
        default_text="tuned from the data (untuned: 1e-3, manoeuvre-safe)")
    iq_q_phasor: float | None = _setting(
        0.2, "pulses", "random-walk std of the dither phasor", check=positive, from_data=True,
        default_text="tuned from the data (untuned: 0.2)")
    iq_q_envelope: float | None = _setting(
        0.01, "pulses/sample", "random-walk std of the dither envelope rate", check=positive,
        from_data=True, default_text="tuned from the data (untuned: 0.01)")
    iq_q_tone: float = _setting(0.005, "pulses",
                                "random-walk std of each harmonic or coupled tone", check=positive)
    iq_r: float = _setting(1.0 / 12.0, "pulses^2", "measurement noise variance",
                           check=positive, default_text="1/12 (quantisation)")
    iq_max_harmonic: int = _setting(
        5, "", "highest odd dither harmonic modelled as a tone (1: none)", type="int",
        check=whole(1, 15))
    iq_track_gain: float = _setting(
        0.05, "", "dither-frequency tracking loop gain per update, 0 (off) to 1",
        c=("rlgd_iqkf_config.track_gain", "rlgd_demod_iqkf_settings.track_gain"),
        check=fraction(False, False))
    iq_track_block: int = _setting(
        32, "samples", "samples between frequency-tracking updates", type="int",
        c=("rlgd_iqkf_config.track_block", "rlgd_demod_iqkf_settings.track_interval_s"),
        to_c={"rlgd_demod_iqkf_settings.track_interval_s": seconds_of}, check=whole(1, 1 << 20))
    iq_track_limit_hz: float = _setting(
        20.0, "Hz", "how far the tracker may move from the start frequency",
        c=("rlgd_iqkf_config.track_limit", "rlgd_demod_iqkf_settings.track_limit_hz"),
        to_c={"rlgd_iqkf_config.track_limit": rad_per_sample}, check=non_negative)
    iq_vibration_hz: list | None = _setting(
        (), "Hz", "vibration lines of the body, each modelled as a mode whose in-phase part is angle "
        "(in the zero-lag output): a list, each in (0, fs/2) and 20 Hz clear of the dither's "
        "modelled tones (else an error); per gyro a list of lists (command line: a comma list, ';' "
        "between gyros, none); given, even empty, tuning still picks the iq_q_* with these modes "
        "but looks for no lines (C: their count; the lines are the last tones)",
        type="list of float", listed=True,
        c=("rlgd_iqkf_config.num_body_tones", "rlgd_demod_iqkf_settings.num_body_tones"),
        to_c={"rlgd_iqkf_config.num_body_tones": count_of,
              "rlgd_demod_iqkf_settings.num_body_tones": count_of},
        check=lines_hz, from_data=True,
        default_text="found by tuning (up to 3) when it picks a body of 1e-4 or more and the "
        "record shows lines (untuned, or no lines: none)")
    iq_q_vibration: float = _setting(
        0.003, "pulses", "random-walk std of each vibration mode (iq_vibration_hz)",
        check=positive)
    tune: bool = _setting(
        True, "", "pick iq_q_body, iq_q_envelope, iq_q_phasor on the record's first 4 s "
        "(1 or 0 on the command line); giving any of them turns it off", type="bool", check=flag,
        default_text="True (1)")
    iq_agile: bool = _setting(
        True, "", "agility: after a shock or manoeuvre the quiet model does not expect, a full Kalman "
        "filter until it is quiet again (1 or 0 on the command line)", type="bool", check=flag,
        default_text="True (1)")
    iq_agile_sigma: float = _setting(
        5.0, "sigma", "agility starts when the innovations summed over whole dither periods are "
        "beyond this many sigma", check=positive)


def _hp_hz():
    """One setting in two groups: the LMS's and the RLS's high-pass."""
    return _setting(70.0, "Hz", "corner of the high-pass on the increments the gains adapt on",
                    c=("rlgd_lms_config.hp_pole", "rlgd_rls_config.hp_pole",
                       "rlgd_demod_lms_settings.hp_hz", "rlgd_demod_rls_settings.hp_hz"),
                    to_c={"rlgd_lms_config.hp_pole": hp_pole, "rlgd_rls_config.hp_pole": hp_pole},
                    check=positive, methods=("lms", "rls"))


@dataclass
class LmsSettings:
    """The LMS stripper (lms): ``rlgd_lms_config``."""

    methods: ClassVar[tuple] = ("lms",)

    lms_mu: float = _setting(3e-6, "1/pulses^2", "LMS step size (stable while mu |x|^2 < 2)",
                             c=("rlgd_lms_config.mu", "rlgd_demod_lms_settings.mu"), check=positive)
    hp_hz: float = _hp_hz()


@dataclass
class RlsSettings:
    """The RLS stripper (rls): ``rlgd_rls_config``."""

    methods: ClassVar[tuple] = ("rls",)

    rls_lambda: float = _setting(0.95, "", "forgetting factor in (0, 1] (memory ~1/(1 - lambda))",
                                 c=("rlgd_rls_config.lambda", "rlgd_demod_rls_settings.lambda"),
                                 check=fraction(True, False))
    rls_p0: float = _setting(1e-2, "1/pulses^2", "initial covariance P(0) = p0 I",
                             c=("rlgd_rls_config.p0", "rlgd_demod_rls_settings.p0"),
                             check=bounded(1e3))
    hp_hz: float = _hp_hz()


@dataclass
class NotchSettings:
    """The adaptive notch, then the FIR (notch): ``rlgd_notch_config`` (its ``fs_hz`` is ``fs``,
    its ``dither_hz`` the filters' ``dither_hz``)."""

    methods: ClassVar[tuple] = ("notch",)

    notch_bandwidth_hz: float = _setting(20.0, "Hz", "-3 dB width of the notch",
                                         c=("rlgd_notch_config.bandwidth_hz",
                                            "rlgd_demod_notch_settings.bandwidth_hz"),
                                         check=positive)
    notch_mu: float = _setting(0.01, "", "frequency-tracking step in [0, 1) (0: a fixed notch)",
                               c=("rlgd_notch_config.mu", "rlgd_demod_notch_settings.mu"),
                               check=fraction(False, True))
    notch_track_hz: float = _setting(20.0, "Hz", "how far the notch may move from dither_hz",
                                     c=("rlgd_notch_config.track_hz",
                                        "rlgd_demod_notch_settings.track_hz"),
                                     check=non_negative)


@dataclass
class IntegerPeriodSettings:
    """The moving average over one dither period (integer-period): ``rlgd_moving_average_config``."""

    methods: ClassVar[tuple] = ("integer-period",)

    period_samples: float | str | None = _setting(
        None, "samples", "the averaging window; 'measure': fs over the dither frequency measured "
        "on the first chunk", type="float, None or 'measure'",
        c=("rlgd_moving_average_config.period_samples", "rlgd_demod_moving_average_settings.period_s"),
        to_c={"rlgd_moving_average_config.period_samples": period_of,
              "rlgd_demod_moving_average_settings.period_s": period_s_of}, check=period,
        default_text="fs / dither_hz")


@dataclass
class InputSettings:
    """How the counts are read and which build of the C core computes (every method)."""

    methods: ClassVar[tuple] = ALL_METHODS

    counter_bits: int | None = _setting(
        None, "bits", "the input is a counter wrapping at this width: unwrap it", type="int or None",
        default_text="none (the counts are already unwrapped)", cli=False)
    precision: str = _setting(
        "double", "", "which build of the C core computes: 'double' or 'float'", type="str",
        cli=False)
    guard: bool = _setting(
        True, "", "the read-error guard in front of the method (docs/zero_latency_estimator.md, "
        "section 8); False lets every count in as read", type="bool", check=flag, cli=False)


#: The typed groups, in the order the tables list them.
GROUPS = (FilterSettings, KalmanIQSettings, KalmanSettings, LmsSettings, RlsSettings,
          NotchSettings, IntegerPeriodSettings, InputSettings)

#: Each method's own group (the filters and input settings are everyone's); fir has none.
METHOD_GROUP: dict[str, type | None] = {
    "kalman-iq": KalmanIQSettings, "kalman-paper": KalmanSettings, "kalman": KalmanSettings,
    "fir": None, "integer-period": IntegerPeriodSettings, "lms": LmsSettings,
    "rls": RlsSettings, "notch": NotchSettings}


def _fields(group: type) -> list:
    return [f for f in group.__dataclass_fields__.values() if f._field_type is dataclasses._FIELD]


def format_value(x) -> str:
    """A default as the docs write it: 81, 0.05, 3e-4, 1e4, True, 'double', none."""
    if x is None:
        return "none"
    if isinstance(x, float):
        if x != 0 and not 1e-3 <= abs(x) < 1e4:
            m, e = f"{x:.6e}".split("e")
            return f"{m.rstrip('0').rstrip('.')}e{int(e)}"
        return f"{x:.6g}"
    return repr(x) if isinstance(x, str) else str(x)


def _build_registry() -> dict[str, Setting]:
    out: dict[str, Setting] = {}
    seen: dict[str, dict] = {}
    for group in GROUPS:
        for f in _fields(group):
            m = dict(f.metadata)
            if f.name in out:  # a shared field (hp_hz): one setting, so one description
                if m != seen[f.name]:
                    raise TypeError(f"setting {f.name} is described twice, differently")
                continue
            seen[f.name] = m
            methods = m["methods"] or group.methods
            default = m["default"]
            text = m["default_text"] or format_value(default)
            out[f.name] = Setting(name=f.name, type=m["type"], default=default, unit=m["unit"],
                                  methods=tuple(methods), c_fields=m["c"], help=m["help"],
                                  default_text=text, to_c=m["to_c"], check=m["check"],
                                  cli=m["cli"], group=group.__name__, listed=m["listed"])
    return out


#: Every setting, by name.
SETTINGS: dict[str, Setting] = _build_registry()


def names(group: type) -> tuple:
    """The settings of a group, in order."""
    return tuple(f.name for f in _fields(group))


def per_gyro(name: str, value) -> bool:
    """Whether ``value`` of setting ``name`` gives each gyro its own (a list, one value per gyro):
    any list, except for a :attr:`Setting.listed` setting, whose value is a list already: there
    only a list of lists (or of lists and numbers) is per gyro.

    >>> per_gyro("dither_hz", [343.0, 379.0]), per_gyro("iq_vibration_hz", [150.0])
    (True, False)
    >>> per_gyro("iq_vibration_hz", [[150.0], []])
    True
    """
    if not isinstance(value, (list, tuple, np.ndarray)) or isinstance(value, str):
        return False
    s = SETTINGS.get(name)
    if s is not None and s.listed:
        return any(isinstance(v, (list, tuple, np.ndarray)) for v in value)
    return True


def defaults(group: type) -> dict:
    """``{name: default}`` of a group: the Python defaults (``DEFAULT_KALMAN`` is
    ``defaults(KalmanSettings)``, ...)."""
    return {n: SETTINGS[n].default for n in names(group)}


def method_settings(method: str) -> tuple:
    """Every setting ``method`` accepts: the filters', its own group's, the input's."""
    group = METHOD_GROUP.get(method)
    own = names(group) if group is not None else ()
    return names(FilterSettings) + own + names(InputSettings)


def as_keywords(objects) -> dict:
    """Settings objects (one, or a sequence) as keywords: the fields that are not None."""
    if objects is None:
        return {}
    if dataclasses.is_dataclass(objects) and not isinstance(objects, type):
        objects = [objects]
    out: dict = {}
    for obj in objects:
        if not (dataclasses.is_dataclass(obj) and type(obj) in GROUPS):
            raise InputError(f"settings= takes settings objects ({', '.join(g.__name__ for g in GROUPS)}), "
                             f"got {obj!r}")
        for name in names(type(obj)):
            value = getattr(obj, name)
            if value is not None:
                if name in out:
                    raise InputError(f"setting {name} is given by two settings objects")
                out[name] = value
    return out


def c_config(obj, fs: float = C_REFERENCE["fs"],
             dither_hz: float = C_REFERENCE["dither_hz"]) -> dict:
    """A settings object as the C configs it maps onto: ``{struct: {member: value}}`` at ``fs``
    and ``dither_hz`` (its fields left at None take their defaults).

    Examples
    --------
    >>> c_config(LmsSettings(lms_mu=1e-6))["rlgd_lms_config"]
    {'mu': 1e-06, 'hp_pole': 0.8958737832166025}
    """
    out: dict = {}
    for name in names(type(obj)):
        s = SETTINGS[name]
        value = getattr(obj, name)
        for f in s.c_fields:
            struct, member = f.split(".")
            out.setdefault(struct, {})[member] = s.c_value(value, fs, dither_hz, field=f)
    return out


def _who(methods: tuple) -> str:
    """Methods in words: "all", or their names without the alias kalman."""
    return "all" if methods == ALL_METHODS else ", ".join(m for m in methods if m != "kalman")


def check_known(given: Iterable[str], method: str, valid: Iterable[str] | None = None,
                extra: Iterable[str] = ()) -> None:
    """An InputError naming each unknown setting with its close matches (among ``method``'s
    settings and the ``extra`` keywords, else every setting, saying whose it is), and listing the
    valid ones for ``method``."""
    valid = tuple(method_settings(method) if valid is None else valid)
    unknown = [k for k in given if k not in valid]
    if not unknown:
        return
    parts = []
    for k in unknown:
        if k in SETTINGS:
            parts.append(f"{k} (a setting of {_who(SETTINGS[k].methods)}, not of {method})")
            continue
        close = difflib.get_close_matches(k, (*valid, *extra), n=3, cutoff=0.6)
        if close:
            parts.append(f"{k} (did you mean {' or '.join(close)}?)")
            continue
        other = difflib.get_close_matches(k, SETTINGS, n=1, cutoff=0.6)
        parts.append(f"{k} (did you mean {other[0]}, a setting of "
                     f"{_who(SETTINGS[other[0]].methods)}?)" if other else k)
    raise InputError(f"unknown setting{'s' if len(parts) > 1 else ''} {'; '.join(parts)} for method "
                     f"{method!r}; its settings: {', '.join(valid)}")


# --------------------------------------------------------------------------------------------------
# what is derived: command-line help, docs tables


def cli_help(setting: Setting) -> str:
    """The flag's help: what it acts on, what it is, its unit and its default."""
    who = "" if setting.methods == ALL_METHODS else _who(setting.methods) + ": "
    unit = f", {setting.unit}" if setting.unit else ""
    return f"{who}{setting.help}{unit}; default {setting.default_text}"


def _md(text: str) -> str:
    return text.replace("|", "\\|")


def markdown_table(settings: Iterable[str]) -> str:
    """A Markdown table of the settings named: setting, default, unit, methods, C field, meaning."""
    rows = ["| setting | default | unit | methods | C field | meaning |", "|---|---|---|---|---|---|"]
    for name in settings:
        s = SETTINGS[name]
        methods = _who(s.methods)
        c = ", ".join(f"`{f}`" for f in s.c_fields) or "-"
        rows.append(f"| `{s.name}` | {_md(s.default_text)} | {_md(s.unit) or '-'} | {methods} | "
                    f"{c} | {_md(s.help)} |")
    return "\n".join(rows) + "\n"


#: The tables in the docs: (file, marker, the settings listed).
DOC_TABLES = (
    ("README.md", "settings", tuple(n for g in (FilterSettings, KalmanSettings, KalmanIQSettings,
                                                InputSettings) for n in names(g))),
    ("docs/methods.md", "peer settings", tuple(n for g in (LmsSettings, RlsSettings, NotchSettings,
                                                           IntegerPeriodSettings)
                                               for n in names(g) if g is not RlsSettings
                                               or n != "hp_hz")),
)


def table_markers(marker: str) -> tuple[str, str]:
    """The comment lines a generated table sits between."""
    return (f"<!-- {marker} table: generated from rlgdemod.settings "
            f"(python docs/settings_tables.py) -->", f"<!-- end of {marker} table -->")


def render_doc(text: str, marker: str, settings: Iterable[str]) -> str:
    """``text`` with the table between ``marker``'s comment lines regenerated."""
    start, end = table_markers(marker)
    i, j = text.find(start), text.find(end)
    if i < 0 or j < i:
        raise ValueError(f"no '{start}' ... '{end}' block")
    return text[:i + len(start)] + "\n" + markdown_table(settings) + text[j:]


def write_doc_tables(root=".") -> list:
    """Regenerate the settings tables of README.md and docs/methods.md under ``root`` (the
    repository); returns the files written. docs/settings_tables.py runs it."""
    written = []
    for path, marker, settings in DOC_TABLES:
        f = Path(root) / path
        f.write_text(render_doc(f.read_text(encoding="utf-8"), marker, settings), encoding="utf-8")
        written.append(str(f))
    return written
