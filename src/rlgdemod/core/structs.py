"""ctypes mirrors of the C core's configuration structs (csrc/rlgd_*.h), and the flat settings
turned into ``rlgd_demod_config``.

Every mirror is checked field by field against the library's own layout table when it is loaded
(:func:`rlgdemod.core.library.check_build`), so a mirror that drifts from its C struct is an
ImportError, never a silent misreading.
"""

from __future__ import annotations

import ctypes

from rlgdemod import settings as _settings


class KalmanConfig(ctypes.Structure):
    """Mirror of ``rlgd_kalman_config`` (csrc/rlgd_kalman.h)."""

    _fields_ = [(name, ctypes.c_double) for name in ("q1", "q2", "q3", "r", "p_gain", "p3", "p4")]


class LmsConfig(ctypes.Structure):
    """Mirror of ``rlgd_lms_config`` (csrc/rlgd_lms.h)."""

    _fields_ = [("mu", ctypes.c_double), ("hp_pole", ctypes.c_double)]


class RlsConfig(ctypes.Structure):
    """Mirror of ``rlgd_rls_config`` (csrc/rlgd_rls.h)."""

    _fields_ = [("lambda_", ctypes.c_double), ("p0", ctypes.c_double), ("hp_pole", ctypes.c_double)]


class NotchConfig(ctypes.Structure):
    """Mirror of ``rlgd_notch_config`` (csrc/rlgd_notch.h)."""

    _fields_ = [(name, ctypes.c_double)
                for name in ("fs_hz", "dither_hz", "bandwidth_hz", "mu", "track_hz")]


class MovingAverageConfig(ctypes.Structure):
    """Mirror of ``rlgd_moving_average_config`` (csrc/rlgd_moving_average.h)."""

    _fields_ = [("period_samples", ctypes.c_double)]


#: The compiled capacity of extra tones (csrc/rlgd_types.h, RLGD_IQ_MAX_TONES), and so of
#: kalman-iq's states: checked against the library's build info at load.
MAX_IQ_TONES = 8
MAX_IQ_STATES = 8 + 2 * MAX_IQ_TONES


class IQKFConfig(ctypes.Structure):
    """Mirror of ``rlgd_iqkf_config`` (csrc/rlgd_iqkf.h)."""

    _fields_ = [("omega", ctypes.c_double), ("body_order", ctypes.c_int),
                ("num_tones", ctypes.c_int), ("tone_mult", ctypes.c_double * MAX_IQ_TONES),
                ("tone_omega", ctypes.c_double * MAX_IQ_TONES), ("track_gain", ctypes.c_double),
                ("track_block", ctypes.c_int), ("track_limit", ctypes.c_double),
                ("num_body_tones", ctypes.c_int)]


class GuardConfig(ctypes.Structure):
    """Mirror of ``rlgd_guard_config`` (csrc/rlgd_guard.h)."""

    _fields_ = [("sigma", ctypes.c_double), ("k_sigma", ctypes.c_double), ("floor", ctypes.c_double),
                ("rms_samples", ctypes.c_double), ("arm_samples", ctypes.c_int),
                ("delay", ctypes.c_int), ("enabled", ctypes.c_int)]



class DemodLmsSettings(ctypes.Structure):
    """Mirror of ``rlgd_demod_lms_settings`` (csrc/rlgd_demod.h): step, high-pass corner in Hz."""

    _fields_ = [("mu", ctypes.c_double), ("hp_hz", ctypes.c_double)]


class DemodRlsSettings(ctypes.Structure):
    """Mirror of ``rlgd_demod_rls_settings`` (csrc/rlgd_demod.h)."""

    _fields_ = [("lambda_", ctypes.c_double), ("p0", ctypes.c_double), ("hp_hz", ctypes.c_double)]


class DemodNotchSettings(ctypes.Structure):
    """Mirror of ``rlgd_demod_notch_settings`` (csrc/rlgd_demod.h)."""

    _fields_ = [(name, ctypes.c_double) for name in ("bandwidth_hz", "mu", "track_hz")]


class DemodMovingAverageSettings(ctypes.Structure):
    """Mirror of ``rlgd_demod_moving_average_settings`` (csrc/rlgd_demod.h)."""

    _fields_ = [("period_s", ctypes.c_double)]


class DemodIQKFSettings(ctypes.Structure):
    """Mirror of ``rlgd_demod_iqkf_settings`` (csrc/rlgd_demod.h): frequencies in Hz."""

    _fields_ = [("body_order", ctypes.c_int), ("num_tones", ctypes.c_int),
                ("num_body_tones", ctypes.c_int), ("tone_mult", ctypes.c_double * MAX_IQ_TONES),
                ("tone_hz", ctypes.c_double * MAX_IQ_TONES), ("track_gain", ctypes.c_double),
                ("track_interval_s", ctypes.c_double), ("track_limit_hz", ctypes.c_double),
                ("num_gains", ctypes.c_int), ("gain", ctypes.c_double * MAX_IQ_STATES)]


class DemodConfig(ctypes.Structure):
    """Mirror of ``rlgd_demod_config`` (csrc/rlgd_demod.h): settings in Hz, s, pulses, fs once."""

    _fields_ = [("method", ctypes.c_int), ("zero_lag", ctypes.c_int), ("pickoff", ctypes.c_int),
                ("yardstick", ctypes.c_int), ("fs_hz", ctypes.c_double),
                ("dither_hz", ctypes.c_double), ("kalman", KalmanConfig),
                ("lms", DemodLmsSettings), ("rls", DemodRlsSettings),
                ("notch", DemodNotchSettings), ("moving_average", DemodMovingAverageSettings),
                ("iqkf", DemodIQKFSettings)]


#: ``rlgd_method`` codes (csrc/rlgd_demod.h).
C_METHODS = {"fir": 0, "integer-period": 1, "kalman": 2, "lms": 3, "rls": 4, "notch": 5,
             "kalman-iq": 6}

#: The C configuration structs this binding mirrors, by their C name.
MIRRORS = {"rlgd_kalman_config": KalmanConfig, "rlgd_lms_config": LmsConfig,
           "rlgd_rls_config": RlsConfig, "rlgd_notch_config": NotchConfig,
           "rlgd_moving_average_config": MovingAverageConfig, "rlgd_demod_config": DemodConfig,
           "rlgd_iqkf_config": IQKFConfig, "rlgd_demod_lms_settings": DemodLmsSettings,
           "rlgd_demod_rls_settings": DemodRlsSettings,
           "rlgd_demod_notch_settings": DemodNotchSettings,
           "rlgd_demod_moving_average_settings": DemodMovingAverageSettings,
           "rlgd_demod_iqkf_settings": DemodIQKFSettings, "rlgd_guard_config": GuardConfig}


def demod_config(method: str, settings: dict) -> DemodConfig:
    """The ``rlgd_demod_config`` of ``method`` from the flat settings :class:`Demod` takes (also what
    ``rlgdemod export-c`` writes); missing ones are 1 (never read by a method that does not use
    them). The high-pass is its corner ``hp_hz`` (Hz), the moving average's period
    ``period_samples`` is passed in seconds; fs is ``fs_hz`` (or ``notch_fs_hz``)."""
    g = lambda k: float(settings.get(k, 1.0))  # noqa: E731
    fs = float(settings.get("fs_hz", settings.get("notch_fs_hz", 1.0)))
    period = settings.get("period_samples")
    return DemodConfig(
        method=C_METHODS[method], zero_lag=int(bool(settings.get("zero_lag"))),
        pickoff=int(bool(settings.get("pickoff"))),
        yardstick=int(bool(settings.get("yardstick", True))),
        fs_hz=fs, dither_hz=float(settings.get("dither_hz", settings.get("notch_dither_hz", 1.0))),
        kalman=KalmanConfig(**{k: g(k) for k, _ in KalmanConfig._fields_}),
        lms=DemodLmsSettings(mu=g("lms_mu"), hp_hz=g("hp_hz")),
        rls=DemodRlsSettings(lambda_=g("rls_lambda"), p0=g("rls_p0"), hp_hz=g("hp_hz")),
        notch=DemodNotchSettings(bandwidth_hz=g("notch_bandwidth_hz"), mu=g("notch_mu"),
                                 track_hz=g("notch_track_hz")),
        moving_average=DemodMovingAverageSettings(
            period_s=0.0 if period is None else float(period) / fs))




#: The member of ``rlgd_demod_config`` each method's settings are in (kalman-iq's are filled from
#: its design, rlgdemod.export).
METHOD_PARTS = {"kalman": "kalman", "lms": "lms", "rls": "rls", "notch": "notch",
                "integer-period": "moving_average"}


def _demod_part_of_struct() -> dict:
    """``{C struct name: the rlgd_demod_config member holding it}`` (kalman -> rlgd_kalman_config...)."""
    names = {cls: name for name, cls in MIRRORS.items()}
    return {names[cls]: member for member, cls in DemodConfig._fields_ if cls in names}


def _demod_parts() -> dict:
    """What :data:`DEMOD_PARTS` holds, from the settings registry: each setting with a field in a
    method's part of ``rlgd_demod_config``, and its default as that field holds it."""
    part_of = _demod_part_of_struct()
    out: dict = {}
    for method, part in METHOD_PARTS.items():
        for name in _settings.names(_settings.METHOD_GROUP[method]):
            s = _settings.SETTINGS[name]
            for f in s.c_fields:
                struct, member = f.split(".")
                if part_of.get(struct) != part:
                    continue
                label = name if f not in s.to_c else f"{name} (as {member})"
                out.setdefault(method, []).append(
                    (part_of[struct], member + "_" if member == "lambda" else member, label,
                     float(s.c_value(field=f))))
    return out


#: The settings of each method's part of ``rlgd_demod_config``: (member, field, the setting's
#: name, its default as the field holds it), for naming a setting an init refuses
#: (rlgdemod.core.binding); taken from the settings registry.
DEMOD_PARTS: dict = _demod_parts()

#: rlgd_demod_config's own fs and dither frequency, (None, field, name, the C defaults' value).
DEMOD_COMMON = [(None, "dither_hz", "dither_hz", _settings.C_REFERENCE["dither_hz"]),
                (None, "fs_hz", "fs", _settings.C_REFERENCE["fs"])]


def iq_config(design) -> IQKFConfig:
    """An ``rlgd_iqkf_config`` from a design's ``config`` dict."""
    c = design.config
    cfg = IQKFConfig(omega=c["omega"], body_order=c["body_order"], num_tones=c["num_tones"],
                     track_gain=c["track_gain"], track_block=c["track_block"],
                     track_limit=c["track_limit"], num_body_tones=c.get("num_body_tones", 0))
    for h in range(c["num_tones"]):
        cfg.tone_mult[h] = c["tone_mult"][h]
        cfg.tone_omega[h] = c["tone_omega"][h]
    return cfg



def iq_demod_config(design, fs: float, track_limit_hz: float, yardstick: bool) -> DemodConfig:
    """kalman-iq's ``rlgd_demod_config`` from its design (rlgdemod.methods.kalman_iq.IQDesign):
    what ``rlgdemod export-c`` writes, and the FIR-less core the cost column times."""
    c = design.config
    cfg = DemodConfig(method=C_METHODS["kalman-iq"], zero_lag=1, pickoff=0,
                      yardstick=int(yardstick), fs_hz=float(fs), dither_hz=float(design.dither_hz))
    cfg.iqkf.body_order = int(c["body_order"])
    cfg.iqkf.num_tones = int(c["num_tones"])
    cfg.iqkf.num_body_tones = int(c.get("num_body_tones", 0))  # the vibration modes: the last
    for h in range(int(c["num_tones"])):
        cfg.iqkf.tone_mult[h] = float(c["tone_mult"][h])
        cfg.iqkf.tone_hz[h] = float(design.tones_hz[h])
    cfg.iqkf.track_gain = float(c["track_gain"])
    cfg.iqkf.track_interval_s = int(c["track_block"]) / float(fs)
    cfg.iqkf.track_limit_hz = float(track_limit_hz)
    gain = [float(v) for v in design.gain]
    cfg.iqkf.num_gains = len(gain)
    for i, v in enumerate(gain):
        cfg.iqkf.gain[i] = v
    return cfg
