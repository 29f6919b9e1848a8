"""ctypes binding of the compiled C core (csrc/), built by ``pip install``.

Python validates and shapes; C computes. Each C object lives in a NumPy byte buffer that Python owns
(the C core never allocates, and no struct holds a pointer: every array a C object uses is inside
it), so a streaming state is plain bytes: :class:`Pipeline`, :class:`Demod` and :class:`IQPipeline`
copy and pickle as those bytes and reload the library on the other side (:class:`_CoreObject`).
Two builds are loaded: the double one that the package uses, and the float one that the tests check
against the double reference.
"""

from __future__ import annotations

import ctypes
import math
import os
import sys
from pathlib import Path

import numpy as np

from rlgdemod.errors import CoreError, InputError

_HERE = Path(__file__).resolve().parents[1]  # the package folder, where pip installs the libraries

_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_int64_p = ctypes.POINTER(ctypes.c_int64)
_c_uint8_p = ctypes.POINTER(ctypes.c_uint8)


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
                ("track_block", ctypes.c_int), ("track_limit", ctypes.c_double)]


class GuardConfig(ctypes.Structure):
    """Mirror of ``rlgd_guard_config`` (csrc/rlgd_guard.h)."""

    _fields_ = [("sigma", ctypes.c_double), ("k_sigma", ctypes.c_double), ("floor", ctypes.c_double),
                ("rms_samples", ctypes.c_double), ("arm_samples", ctypes.c_int),
                ("delay", ctypes.c_int), ("enabled", ctypes.c_int)]


#: The read-error guard's settings (csrc/rlgd_guard.h; docs/zero_latency_estimator.md, section 8):
#: a count is held when its innovation exceeds ``k_sigma`` innovation stds (the design's, or the
#: running RMS when larger, up to 4x), and at least ``floor_pulses``; the running RMS averages over
#: ``rms_seconds``; the guard acts after ``arm_seconds`` of innovations in a row within the threshold
#: (at the start, and again after a gap or a release).
GUARD_DEFAULTS = {"k_sigma": 7.0, "floor_pulses": 2.4, "rms_seconds": 1.0, "arm_seconds": 0.1}

#: ``k_sigma`` when the predictor is kalman-iq's untuned design (the side predictor of the other
#: methods, or kalman-iq with ``tune=False``): its innovations stray further from the design's std
#: than a tuned model's (up to 12.5 of them under strong noise injection at a 700 Hz dither).
K_SIGMA_UNTUNED = 15.0

#: What the guard's counters are called in ``settings["read_error_guard"]``.
GUARD_COUNTS = ("rejected", "read_errors", "jumps", "released", "bridged")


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
                ("tone_mult", ctypes.c_double * MAX_IQ_TONES),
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


class BuildInfo(ctypes.Structure):
    """Mirror of ``rlgd_build_info`` (csrc/rlgd_build.h); its own size is its first field."""

    _fields_ = ([(name, ctypes.c_int32) for name in
                 ("info_size", "version", "abi_version", "real_size", "fir_max_taps",
                  "sos_max_sections", "ma_max_period", "iq_max_tones")]
                + [("build_key", ctypes.c_uint64)]
                + [("sizeof_" + name, ctypes.c_int64) for name in
                   ("fir", "bandpass", "kalman", "lms", "rls", "notch", "moving_average",
                    "pipeline", "demod", "iqkf", "iqpipe", "unwrap")])


class LayoutEntry(ctypes.Structure):
    """Mirror of ``rlgd_layout_entry`` (csrc/rlgd_build.h)."""

    _fields_ = [("name", ctypes.c_char_p), ("offset", ctypes.c_int64), ("size", ctypes.c_int64)]


#: The C configuration structs this binding mirrors, by their C name.
MIRRORS = {"rlgd_kalman_config": KalmanConfig, "rlgd_lms_config": LmsConfig,
           "rlgd_rls_config": RlsConfig, "rlgd_notch_config": NotchConfig,
           "rlgd_moving_average_config": MovingAverageConfig, "rlgd_demod_config": DemodConfig,
           "rlgd_iqkf_config": IQKFConfig, "rlgd_demod_lms_settings": DemodLmsSettings,
           "rlgd_demod_rls_settings": DemodRlsSettings,
           "rlgd_demod_notch_settings": DemodNotchSettings,
           "rlgd_demod_moving_average_settings": DemodMovingAverageSettings,
           "rlgd_demod_iqkf_settings": DemodIQKFSettings, "rlgd_guard_config": GuardConfig}

#: The C core's ABI version this binding is written for (csrc/rlgd_types.h, RLGD_ABI_VERSION).
ABI_VERSION = 2


def check_build(lib: ctypes.CDLL, precision: str, where: str = "") -> BuildInfo:
    """Check the loaded library against this binding: its ABI, its scalar type, its capacities and
    every field of every mirrored configuration struct (offset and size, from the library's own
    layout table). Raises ImportError naming the first difference; returns the build info."""
    info_p = lib.rlgd_get_build_info()
    size = ctypes.cast(info_p, ctypes.POINTER(ctypes.c_int32))[0]
    what = f"rlgdemod's compiled core{(' ' + where) if where else ''}"
    if size != ctypes.sizeof(BuildInfo):
        raise ImportError(f"{what}: its build info is {size} bytes, this binding expects "
                          f"{ctypes.sizeof(BuildInfo)}: the library and the package are from "
                          f"different versions; reinstall the package")
    info = info_p.contents
    want_real = {"double": 8, "float": 4}[precision]
    problems = []
    if info.abi_version != ABI_VERSION:
        problems.append(f"ABI version {info.abi_version}, the binding's is {ABI_VERSION}")
    if info.real_size != want_real:
        problems.append(f"its scalar is {info.real_size} bytes, the {precision} build's is "
                        f"{want_real}")
    if info.iq_max_tones != MAX_IQ_TONES:
        problems.append(f"RLGD_IQ_MAX_TONES is {info.iq_max_tones}, the binding's {MAX_IQ_TONES}")
    count = ctypes.c_int(0)
    table = lib.rlgd_get_layout(ctypes.byref(count))
    seen = set()
    for i in range(count.value):
        e = table[i]
        name = e.name.decode()
        struct, _, field = name.partition(".")
        cls = MIRRORS.get(struct)
        if cls is None:
            continue
        if not field:
            have = (0, ctypes.sizeof(cls))
        else:
            desc = getattr(cls, field + "_" if field == "lambda" else field, None)
            if desc is None:
                problems.append(f"{name} has no mirror in {cls.__name__}")
                continue
            have = (desc.offset, desc.size)
        seen.add((cls, field))
        if have != (e.offset, e.size):
            problems.append(f"{name} is at offset {e.offset}, {e.size} bytes in C; the mirror "
                            f"{cls.__name__} has offset {have[0]}, {have[1]} bytes")
    for cls in MIRRORS.values():
        for fname, _ in cls._fields_:
            if (cls, fname.rstrip("_")) not in seen:
                problems.append(f"{cls.__name__}.{fname} is not in the library's layout table")
    if problems:
        raise ImportError(f"{what} does not match this binding: " + "; ".join(problems)
                          + ". Rebuild the core (pip install .) or set RLGDEMOD_CORE_DIR to a "
                          "build of this version")
    return info




def _library_names(stem: str) -> list[str]:
    if sys.platform == "win32":
        return [f"{stem}.dll", f"lib{stem}.dll"]
    if sys.platform == "darwin":
        return [f"lib{stem}.dylib", f"lib{stem}.so"]
    return [f"lib{stem}.so"]


def _load(stem: str, precision: str) -> ctypes.CDLL:
    for directory in [os.environ.get("RLGDEMOD_CORE_DIR"), _HERE]:
        if not directory:
            continue
        for name in _library_names(stem):
            path = Path(directory) / name
            if path.exists():
                lib = ctypes.CDLL(str(path))
                _declare(lib)
                lib.build_info = check_build(lib, precision, where=str(path))
                return lib
    raise ImportError(
        f"rlgdemod's compiled core ({_library_names(stem)[0]}) was not found in {_HERE}: install the "
        f"package with `pip install .` (it builds the C core with CMake), or set RLGDEMOD_CORE_DIR")


def _declare(lib: ctypes.CDLL) -> None:
    v, i, i64, p = None, ctypes.c_int, ctypes.c_int64, ctypes.c_void_p
    key, size = ctypes.c_uint64, ctypes.c_size_t
    sigs = {
        "rlgd_get_build_info": (ctypes.POINTER(BuildInfo), []),
        "rlgd_get_layout": (ctypes.POINTER(LayoutEntry), [ctypes.POINTER(ctypes.c_int)]),
        "rlgd_status_string": (ctypes.c_char_p, [i]),
        "rlgd_sizeof_pipeline": (i64, []),
        "rlgd_real_size": (i, []),
        # the checked inits: the library's build key (read at load) and the buffer's size
        "rlgd_pipeline_init_checked": (i, [key, size, p, _c_double_p, i, _c_double_p, i,
                                           ctypes.POINTER(KalmanConfig)]),
        "rlgd_pipeline_reset": (v, [p]),
        "rlgd_sizeof_demod": (i64, []),
        "rlgd_demod_init_checked": (i, [key, size, p, ctypes.POINTER(DemodConfig), _c_double_p,
                                        i, _c_double_p, i]),
        "rlgd_demod_reset": (v, [p]),
        "rlgd_demod_process": (v, [p, _c_int64_p, _c_double_p, i64, _c_double_p, _c_double_p,
                                   _c_double_p, _c_double_p]),
        "rlgd_sizeof_iqpipe": (i64, []),
        "rlgd_iqpipe_init_checked": (i, [key, size, p, _c_double_p, i,
                                         ctypes.POINTER(IQKFConfig), _c_double_p, i]),
        "rlgd_iqpipe_reset": (v, [p]),
        "rlgd_iqpipe_set_agility": (i, [p, i, _c_double_p, i, _c_double_p, _c_double_p,
                                        _c_double_p, i, ctypes.c_double, ctypes.c_double,
                                        ctypes.c_double, i, i, i, ctypes.c_double, i,
                                        ctypes.c_double]),
        "rlgd_iqpipe_agile_events": (i64, [p]),
        "rlgd_iqpipe_agile_samples": (i64, [p]),
        "rlgd_iqpipe_agile_aborts": (i64, [p]),
        "rlgd_iqpipe_process": (v, [p, _c_int64_p, i64, _c_double_p, _c_double_p, _c_double_p,
                                    _c_double_p, _c_double_p]),
        "rlgd_pipeline_process": (v, [p, _c_int64_p, i64, _c_double_p, _c_double_p, _c_double_p,
                                      _c_double_p]),
        "rlgd_pipeline_recoveries": (i64, [p]),
        "rlgd_demod_recoveries": (i64, [p]),
        "rlgd_iqpipe_recoveries": (i64, [p]),
        "rlgd_pipeline_recovery_burst": (v, [p, _c_int64_p, _c_int64_p]),
        "rlgd_demod_recovery_burst": (v, [p, _c_int64_p, _c_int64_p]),
        "rlgd_iqpipe_recovery_burst": (v, [p, _c_int64_p, _c_int64_p]),
        "rlgd_sizeof_guard": (i64, []),
        "rlgd_guard_init_checked": (i, [key, size, p, ctypes.POINTER(GuardConfig)]),
        "rlgd_guard_init_predictor_checked": (i, [key, size, p, ctypes.POINTER(GuardConfig),
                                                  ctypes.POINTER(IQKFConfig), _c_double_p, i]),
        "rlgd_guard_reset": (v, [p]),
        "rlgd_guard_stats": (v, [p, _c_int64_p, _c_int64_p, _c_int64_p, _c_int64_p, _c_int64_p]),
        "rlgd_guard_threshold": (ctypes.c_double, [p]),
        "rlgd_guard_iqpipe_process": (v, [p, p, _c_int64_p, _c_int64_p, i64, _c_double_p,
                                          _c_double_p, _c_double_p, _c_double_p, _c_double_p,
                                          _c_uint8_p]),
        "rlgd_guard_pipeline_process": (v, [p, p, _c_int64_p, _c_int64_p, i64, _c_double_p,
                                            _c_double_p, _c_double_p, _c_double_p, _c_uint8_p]),
        "rlgd_guard_demod_process": (v, [p, p, _c_int64_p, _c_double_p, _c_int64_p, i64,
                                         _c_double_p, _c_double_p, _c_double_p, _c_double_p,
                                         _c_uint8_p]),
    }
    for name, (restype, argtypes) in sigs.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes


_libs: dict[str, ctypes.CDLL] = {}


def library(precision: str = "double") -> ctypes.CDLL:
    """The loaded core: ``"double"`` (the package's) or ``"float"`` (for cross-checks)."""
    stem = {"double": "rlgdemod_core", "float": "rlgdemod_core_f32"}[precision]
    if stem not in _libs:
        _libs[stem] = _load(stem, precision)
    return _libs[stem]


def default_kalman_config(precision: str = "double") -> dict:
    """The C core's ``rlgd_kalman_default_config``, as a dict."""
    cfg = KalmanConfig.in_dll(library(precision), "rlgd_kalman_default_config")
    return {name: getattr(cfg, name) for name, _ in KalmanConfig._fields_}


def default_demod_config(precision: str = "double") -> dict:
    """The C core's defaults of the peer methods' settings (``rlgd_*_default_config``), flat."""
    lib = library(precision)
    out = {}
    for sym, cls, prefix in (("rlgd_lms_default_config", LmsConfig, "lms_"),
                             ("rlgd_rls_default_config", RlsConfig, "rls_"),
                             ("rlgd_notch_default_config", NotchConfig, "notch_")):
        cfg = cls.in_dll(lib, sym)
        for name, _ in cls._fields_:
            out[prefix + name.rstrip("_")] = getattr(cfg, name)
    return out


def _ptr(a: np.ndarray | None, ctype):
    if a is None:
        return None
    return a.ctypes.data_as(ctypes.POINTER(ctype))


def _burst(fn, address) -> tuple[int, int]:
    first, last = ctypes.c_int64(-1), ctypes.c_int64(-1)
    fn(address, ctypes.byref(first), ctypes.byref(last))
    return int(first.value), int(last.value)


def _check(lib: ctypes.CDLL, status: int, what: str, blame: str | None = None) -> None:
    if status != 0:
        if blame:  # a setting the core refuses: the user's value, named (an InputError)
            raise InputError(blame)
        raise CoreError(f"{what}: {lib.rlgd_status_string(status).decode()} (status {status})")


_RANGE = 2  # RLGD_ERR_RANGE


def _blame(lib, init, cfg, parts, precision: str) -> str | None:
    """Which setting an init refused: each (struct, field, name) of ``parts`` set back to its
    default in turn; the first that lets ``init(cfg)`` pass is named. The core's bounds stay the
    only rule (rlgd_*.h: a setting whose first steps overflow the build's type is refused).
    None when no single setting is to blame."""
    for struct_name, field_name, setting, default in parts:
        trial = type(cfg).from_buffer_copy(cfg)
        target = getattr(trial, struct_name) if struct_name else trial
        value = getattr(target, field_name)
        setattr(target, field_name, default)
        if init(trial) == 0:
            return (f"setting {setting}={value:g} is refused by the {precision} build of the core: "
                    f"outside the range its arithmetic holds (its first steps would overflow or "
                    f"make no sense; the bounds are in the C headers, csrc/rlgd_*.h)")
    return None


class _CoreObject:
    """What the three C objects share: a state buffer of ``sizeof`` bytes in a NumPy array.

    Copying or pickling keeps the buffer and the precision and drops the loaded library (a
    ``ctypes.CDLL``, which neither copies nor pickles); unpickling loads it again and checks that its
    object has the size the bytes were saved from, so a state never runs on a build it was not
    made by. The bytes are the whole C object (no pointers inside), so the copy continues the
    stream bit for bit.
    """

    _sizeof_name = ""  # the C function giving sizeof(object), e.g. "rlgd_sizeof_pipeline"

    def _alloc(self, precision: str) -> None:
        self._precision = precision
        self._lib = library(precision)
        self._size = int(getattr(self._lib, self._sizeof_name)())
        # float64 elements: NumPy aligns them for any C scalar the struct holds.
        self._state = np.zeros((self._size + 7) // 8, dtype=np.float64)

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_lib"]
        return state

    def __setstate__(self, state: dict) -> None:
        lib = library(state["_precision"])
        size = int(getattr(lib, self._sizeof_name)())
        if size != state["_size"]:
            raise CoreError(f"{type(self).__name__}: the saved state is a {state['_size']}-byte C "
                            f"object, this build's is {size} bytes (a different core build)")
        self.__dict__.update(state)
        self._lib = lib

    @property
    def _address(self) -> int:
        return self._state.ctypes.data

    def state_bytes(self) -> int:
        """Size of the C state, bytes."""
        return self._size


def _iq_config(design) -> IQKFConfig:
    """An ``rlgd_iqkf_config`` from a design's ``config`` dict."""
    c = design.config
    cfg = IQKFConfig(omega=c["omega"], body_order=c["body_order"], num_tones=c["num_tones"],
                     track_gain=c["track_gain"], track_block=c["track_block"],
                     track_limit=c["track_limit"])
    for h in range(c["num_tones"]):
        cfg.tone_mult[h] = c["tone_mult"][h]
        cfg.tone_omega[h] = c["tone_omega"][h]
    return cfg


class Guard(_CoreObject):
    """The read-error guard (``rlgd_guard``) of one axis, in a buffer owned by Python.

    Parameters
    ----------
    sigma : float
        The predictor's steady-state innovation std, pulses.
    delay : int
        The FIR's delay D, samples (the delayed output gets the offset of sample k - D).
    fs : float
        Sample rate, Hz (for ``rms_seconds`` and ``arm_seconds``).
    predictor : design, optional
        A kalman-iq design (its ``config`` and ``gain``) the guard runs as its own predictor, for
        methods without a dither-aware prediction; None: the method predicts (kalman-iq).
    enabled : bool
        False: every count passes (the guard still bridges missing samples).
    precision : {"double", "float"}
    settings : dict, optional
        Overrides of :data:`GUARD_DEFAULTS`.
    """

    _sizeof_name = "rlgd_sizeof_guard"

    def __init__(self, sigma: float, delay: int, fs: float, *, predictor=None, enabled: bool = True,
                 precision: str = "double", settings: dict | None = None):
        self._alloc(precision)
        s = {**GUARD_DEFAULTS, **(settings or {})}
        self.config = GuardConfig(sigma=float(sigma), k_sigma=float(s["k_sigma"]),
                                  floor=float(s["floor_pulses"]),
                                  rms_samples=max(1.0, float(s["rms_seconds"]) * fs),
                                  arm_samples=max(1, int(round(float(s["arm_seconds"]) * fs))),
                                  delay=int(delay), enabled=int(bool(enabled)))
        self.settings = {**s, "enabled": bool(enabled), "sigma_pulses": float(sigma),
                         "own_predictor": predictor is not None}
        key = self._lib.build_info.build_key
        if predictor is None:
            status = self._lib.rlgd_guard_init_checked(key, self._size, self._address,
                                                       ctypes.byref(self.config))
        else:
            self._gain = np.ascontiguousarray(predictor.gain, dtype=np.float64)
            status = self._lib.rlgd_guard_init_predictor_checked(
                key, self._size, self._address, ctypes.byref(self.config),
                ctypes.byref(_iq_config(predictor)), _ptr(self._gain, ctypes.c_double),
                len(self._gain))
        _check(self._lib, status, "rlgd_guard_init")

    def __getstate__(self) -> dict:
        state = super().__getstate__()
        state["config"] = {name: getattr(self.config, name) for name, _ in GuardConfig._fields_}
        return state

    def __setstate__(self, state: dict) -> None:
        state = dict(state)
        state["config"] = GuardConfig(**state["config"])
        super().__setstate__(state)

    @property
    def address(self) -> int:
        return self._address

    def reset(self) -> None:
        self._lib.rlgd_guard_reset(self._address)

    def stats(self) -> dict:
        """The guard's counters since the reset (:data:`GUARD_COUNTS`), and its threshold now."""
        vals = [ctypes.c_int64() for _ in GUARD_COUNTS]
        self._lib.rlgd_guard_stats(self._address, *[ctypes.byref(v) for v in vals])
        out = {k: int(v.value) for k, v in zip(GUARD_COUNTS, vals)}
        out["threshold_pulses"] = float(self._lib.rlgd_guard_threshold(self._address))
        return out


def _gaps_ptr(gaps):
    return None if gaps is None else _ptr(gaps, ctypes.c_int64)


class Pipeline(_CoreObject):
    """One axis of the zero-latency pipeline (``rlgd_pipeline``) in a buffer owned by Python.

    Parameters
    ----------
    fir_taps : ndarray
        Low-pass taps (odd count).
    sos : ndarray
        Band-pass sections, shape (sections, 6).
    kalman : dict
        The Kalman settings q1, q2, q3, r, p_gain, p3, p4.
    precision : {"double", "float"}
        Which build of the core computes.
    guard : Guard, optional
        The read-error guard in front of it (with its own predictor); None: counts go in as read.
    """

    _sizeof_name = "rlgd_sizeof_pipeline"

    def __init__(self, fir_taps: np.ndarray, sos: np.ndarray, kalman: dict,
                 precision: str = "double", guard: Guard | None = None):
        self.guard = guard
        self._alloc(precision)
        taps = np.ascontiguousarray(fir_taps, dtype=np.float64)
        sos = np.ascontiguousarray(sos, dtype=np.float64)
        cfg = KalmanConfig(**{k: float(kalman[k]) for k, _ in KalmanConfig._fields_})
        def init(c):
            return self._lib.rlgd_pipeline_init_checked(
                self._lib.build_info.build_key, self._size, self._address,
                _ptr(taps, ctypes.c_double), len(taps), _ptr(sos, ctypes.c_double), sos.shape[0],
                ctypes.byref(c))

        status = init(cfg)
        blame = None
        if status == _RANGE:
            dflt = KalmanConfig.in_dll(self._lib, "rlgd_kalman_default_config")
            blame = _blame(self._lib, init, cfg,
                           [(None, k, k, getattr(dflt, k)) for k, _ in KalmanConfig._fields_],
                           precision)
        _check(self._lib, status, "rlgd_pipeline_init", blame)

    def reset(self) -> None:
        self._lib.rlgd_pipeline_reset(self._address)
        if self.guard is not None:
            self.guard.reset()

    def recoveries(self) -> int:
        """Times the stripper blew up and was re-initialised from the data since init or reset."""
        return int(self._lib.rlgd_pipeline_recoveries(self._address))

    def recovery_burst(self) -> tuple[int, int]:
        """Samples (since init or reset) of the latest burst's first and last recovery; -1, -1."""
        return _burst(self._lib.rlgd_pipeline_recovery_burst, self._address)

    def process(self, counts: np.ndarray, zero_lag: np.ndarray, fir: np.ndarray,
                stripped: np.ndarray, gains: np.ndarray, gaps: np.ndarray | None = None,
                rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (gains (n, 2)).
        With a guard: ``gaps`` (int64, samples missing before each count, or None) and
        ``rejected`` (uint8, 1 where a count was held, or None)."""
        if self.guard is not None:
            self._lib.rlgd_guard_pipeline_process(
                self.guard.address, self._address, _ptr(counts, ctypes.c_int64), _gaps_ptr(gaps),
                counts.shape[0], _ptr(zero_lag, ctypes.c_double), _ptr(fir, ctypes.c_double),
                _ptr(stripped, ctypes.c_double), _ptr(gains, ctypes.c_double),
                _ptr(rejected, ctypes.c_uint8))
            return
        self._lib.rlgd_pipeline_process(self._address, _ptr(counts, ctypes.c_int64), counts.shape[0],
                                        _ptr(zero_lag, ctypes.c_double), _ptr(fir, ctypes.c_double),
                                        _ptr(stripped, ctypes.c_double),
                                        _ptr(gains, ctypes.c_double))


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


# The settings of each method's part of rlgd_demod_config: (struct, field, the setting's name, a
# value its init accepts), for naming a refused one (_blame); fs and dither_hz last.
_DEMOD_COMMON = [(None, "dither_hz", "dither_hz", 343.0), (None, "fs_hz", "fs", 4000.0)]
_DEMOD_PARTS = {
    "kalman": [("kalman", k, k, v) for k, v in
               zip(("q1", "q2", "q3", "r", "p_gain", "p3", "p4"), (3e-4, 3e-4, 0.05, 0.1, 1.0, 1e4, 1e4))],
    "lms": [("lms", "mu", "lms_mu", 3e-6), ("lms", "hp_hz", "hp_hz", 70.0)],
    "rls": [("rls", "lambda_", "rls_lambda", 0.95), ("rls", "p0", "rls_p0", 1e-2),
            ("rls", "hp_hz", "hp_hz", 70.0)],
    "notch": [("notch", "bandwidth_hz", "notch_bandwidth_hz", 20.0), ("notch", "mu", "notch_mu", 1e-2),
              ("notch", "track_hz", "notch_track_hz", 20.0)],
    "integer-period": [("moving_average", "period_s", "period_samples (in s)", 0.0)],
}


class Demod(_CoreObject):
    """One axis of any method (``rlgd_demod``) in a buffer owned by Python.

    Parameters
    ----------
    method : str
        A key of :data:`C_METHODS`.
    fir_taps : ndarray or None
        Low-pass taps (odd count); None only for a stripper alone without the yardstick.
    sos : ndarray or None
        Band-pass sections, shape (sections, 6); None when the reference is a pickoff or unused.
    settings : dict
        ``zero_lag``, ``pickoff``, ``yardstick`` (bools), ``fs_hz`` (or ``notch_fs_hz``),
        ``dither_hz`` (or ``notch_dither_hz``) and the parts' settings: the Kalman keys
        (q1 ... p4), ``lms_mu``, ``hp_hz`` (Hz), ``rls_lambda``, ``rls_p0``,
        ``notch_bandwidth_hz``, ``notch_mu``, ``notch_track_hz``, ``period_samples``; missing ones
        are 1 (never read by a method that does not use them). See :func:`demod_config`.
    precision : {"double", "float"}
    guard : Guard, optional
        The read-error guard in front of it (with its own predictor); None: counts go in as read.
    """

    _sizeof_name = "rlgd_sizeof_demod"

    def __init__(self, method: str, fir_taps, sos, settings: dict, precision: str = "double",
                 guard: Guard | None = None):
        self.guard = guard
        self._alloc(precision)
        cfg = demod_config(method, settings)
        taps = None if fir_taps is None else np.ascontiguousarray(fir_taps, dtype=np.float64)
        sos = None if sos is None else np.ascontiguousarray(sos, dtype=np.float64)
        def init(c):
            return self._lib.rlgd_demod_init_checked(
                self._lib.build_info.build_key, self._size, self._address, ctypes.byref(c),
                _ptr(taps, ctypes.c_double), 0 if taps is None else len(taps),
                _ptr(sos, ctypes.c_double), 0 if sos is None else sos.shape[0])

        status = init(cfg)
        blame = None
        if status == _RANGE:
            blame = _blame(self._lib, init, cfg, _DEMOD_PARTS.get(method, []) + _DEMOD_COMMON,
                           precision)
        _check(self._lib, status, f"rlgd_demod_init ({method})", blame)

    def reset(self) -> None:
        self._lib.rlgd_demod_reset(self._address)
        if self.guard is not None:
            self.guard.reset()

    def recoveries(self) -> int:
        """Times the method's stripper blew up and was re-initialised from the data (0 for fir and
        integer-period) since init or reset."""
        return int(self._lib.rlgd_demod_recoveries(self._address))

    def recovery_burst(self) -> tuple[int, int]:
        """Samples (since init or reset) of the latest burst's first and last recovery; -1, -1."""
        return _burst(self._lib.rlgd_demod_recovery_burst, self._address)

    def process(self, counts: np.ndarray, pickoff: np.ndarray | None, zero_lag: np.ndarray,
                fir: np.ndarray, stripped: np.ndarray, gains: np.ndarray,
                gaps: np.ndarray | None = None, rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` (and float64 ``pickoff`` or None) through; outputs in place.
        With a guard: ``gaps`` and ``rejected`` as :meth:`Pipeline.process`."""
        if self.guard is not None:
            self._lib.rlgd_guard_demod_process(
                self.guard.address, self._address, _ptr(counts, ctypes.c_int64),
                _ptr(pickoff, ctypes.c_double), _gaps_ptr(gaps), counts.shape[0],
                _ptr(zero_lag, ctypes.c_double), _ptr(fir, ctypes.c_double),
                _ptr(stripped, ctypes.c_double), _ptr(gains, ctypes.c_double),
                _ptr(rejected, ctypes.c_uint8))
            return
        self._lib.rlgd_demod_process(self._address, _ptr(counts, ctypes.c_int64),
                                     _ptr(pickoff, ctypes.c_double), counts.shape[0],
                                     _ptr(zero_lag, ctypes.c_double), _ptr(fir, ctypes.c_double),
                                     _ptr(stripped, ctypes.c_double), _ptr(gains, ctypes.c_double))


class IQPipeline(_CoreObject):
    """One axis of the resonator-IQ Kalman demodulator (``rlgd_iqpipe``) in a buffer owned by Python.

    Parameters
    ----------
    fir_taps : ndarray
        Low-pass taps (odd count), for the FIR output beside the zero-lag one.
    design : rlgdemod.methods.kalman_iq.IQDesign
        The estimator's design (its ``config`` and ``gain``).
    precision : {"double", "float"}
        Which build of the core computes.
    agile_sigma : float, optional
        The agility threshold instead of the design's (tuning runs with a higher one).
    guard : bool or dict
        The read-error guard in front of it, predicting with the estimator's own state (True: the
        :data:`GUARD_DEFAULTS`; a dict overrides them, with ``enabled`` False to let every count
        pass, gaps still bridged; False: no guard at all, counts go in as read). Its threshold's
        scale is the design's innovation std.
    fs : float
        Sample rate, Hz (for the guard's running RMS).
    """

    _sizeof_name = "rlgd_sizeof_iqpipe"

    def __init__(self, fir_taps: np.ndarray, design, precision: str = "double", guard=True,
                 fs: float = 4000.0, agile_sigma: float | None = None):
        self._alloc(precision)
        taps = np.ascontiguousarray(fir_taps, dtype=np.float64)
        cfg = _iq_config(design)
        self.guard = None
        if guard is not False:
            opts = dict(guard) if isinstance(guard, dict) else {}
            enabled = opts.pop("enabled", True)
            self.guard = Guard(math.sqrt(design.innovation_var), (len(taps) - 1) // 2, fs,
                               enabled=enabled, precision=precision, settings=opts)
        self._gain = np.ascontiguousarray(design.gain, dtype=np.float64)
        status = self._lib.rlgd_iqpipe_init_checked(
            self._lib.build_info.build_key, self._size, self._address,
            _ptr(taps, ctypes.c_double), len(taps), ctypes.byref(cfg),
            _ptr(self._gain, ctypes.c_double), len(self._gain))
        _check(self._lib, status, "rlgd_iqpipe_init")
        ag = getattr(design, "agility", None)
        if ag is not None:
            n = len(self._gain)
            self._agility = [np.ascontiguousarray(ag[k], dtype=np.float64)
                             for k in ("p_quiet", "q", "inflate", "manoeuvre")]
            p_quiet, q, inflate, manoeuvre = self._agility
            sigma = ag["sigma"] if agile_sigma is None else agile_sigma
            status = self._lib.rlgd_iqpipe_set_agility(
                self._address, 1, _ptr(p_quiet, ctypes.c_double), p_quiet.size,
                _ptr(q, ctypes.c_double), _ptr(inflate, ctypes.c_double),
                _ptr(manoeuvre, ctypes.c_double), n, ag["r"], sigma,
                ag["tol"], ag["max_len"], ag["holdoff"], ag["max_triggers"],
                ag["twin_sigma"], ag["window"], ag["spike_sigma"])
            _check(self._lib, status, "rlgd_iqpipe_set_agility")

    def reset(self) -> None:
        self._lib.rlgd_iqpipe_reset(self._address)
        if self.guard is not None:
            self.guard.reset()

    def agile_counts(self) -> tuple[int, int, int]:
        """(agile episodes begun, samples spent agile, episodes abandoned) since the last reset."""
        a = self._address
        return (int(self._lib.rlgd_iqpipe_agile_events(a)),
                int(self._lib.rlgd_iqpipe_agile_samples(a)),
                int(self._lib.rlgd_iqpipe_agile_aborts(a)))

    def recoveries(self) -> int:
        """Times the estimator's state blew up and was reset (rlgd_iqkf_step) since init or reset."""
        return int(self._lib.rlgd_iqpipe_recoveries(self._state.ctypes.data))

    def recovery_burst(self) -> tuple[int, int]:
        """Samples (since init or reset) of the latest burst's first and last recovery; -1, -1."""
        return _burst(self._lib.rlgd_iqpipe_recovery_burst, self._state.ctypes.data)

    def process(self, counts: np.ndarray, zero_lag, fir, stripped, phasor, omega,
                gaps: np.ndarray | None = None, rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (any may be None;
        ``phasor`` (n, 2), ``omega`` rad/sample). With the guard: ``gaps`` and ``rejected`` as
        :meth:`Pipeline.process`."""
        if self.guard is not None:
            self._lib.rlgd_guard_iqpipe_process(
                self.guard.address, self._address, _ptr(counts, ctypes.c_int64),
                _gaps_ptr(gaps), counts.shape[0], _ptr(zero_lag, ctypes.c_double),
                _ptr(fir, ctypes.c_double), _ptr(stripped, ctypes.c_double),
                _ptr(phasor, ctypes.c_double), _ptr(omega, ctypes.c_double),
                _ptr(rejected, ctypes.c_uint8))
            return
        self._lib.rlgd_iqpipe_process(self._address, _ptr(counts, ctypes.c_int64),
                                      counts.shape[0], _ptr(zero_lag, ctypes.c_double),
                                      _ptr(fir, ctypes.c_double), _ptr(stripped, ctypes.c_double),
                                      _ptr(phasor, ctypes.c_double), _ptr(omega, ctypes.c_double))

