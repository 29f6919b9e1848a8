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
import os
import sys
from pathlib import Path

import numpy as np

from rlgdemod.errors import CoreError

_HERE = Path(__file__).resolve().parents[1]  # the package folder, where pip installs the libraries

_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_int64_p = ctypes.POINTER(ctypes.c_int64)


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
           "rlgd_demod_iqkf_settings": DemodIQKFSettings}

#: The C core's ABI version this binding is written for (csrc/rlgd_types.h, RLGD_ABI_VERSION).
ABI_VERSION = 1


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
        "rlgd_iqpipe_set_agility": (i, [p, i, _c_double_p, i, _c_double_p, _c_double_p, i,
                                        ctypes.c_double, ctypes.c_double, ctypes.c_double, i, i,
                                        i, ctypes.c_double, i, ctypes.c_double]),
        "rlgd_iqpipe_agile_events": (i64, [p]),
        "rlgd_iqpipe_agile_samples": (i64, [p]),
        "rlgd_iqpipe_agile_aborts": (i64, [p]),
        "rlgd_iqpipe_process": (v, [p, _c_int64_p, i64, _c_double_p, _c_double_p, _c_double_p,
                                    _c_double_p, _c_double_p]),
        "rlgd_pipeline_process": (v, [p, _c_int64_p, i64, _c_double_p, _c_double_p, _c_double_p,
                                      _c_double_p]),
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


def _check(lib: ctypes.CDLL, status: int, what: str) -> None:
    if status != 0:
        raise CoreError(f"{what}: {lib.rlgd_status_string(status).decode()} (status {status})")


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
    """

    _sizeof_name = "rlgd_sizeof_pipeline"

    def __init__(self, fir_taps: np.ndarray, sos: np.ndarray, kalman: dict,
                 precision: str = "double"):
        self._alloc(precision)
        taps = np.ascontiguousarray(fir_taps, dtype=np.float64)
        sos = np.ascontiguousarray(sos, dtype=np.float64)
        cfg = KalmanConfig(**{k: float(kalman[k]) for k, _ in KalmanConfig._fields_})
        status = self._lib.rlgd_pipeline_init_checked(
            self._lib.build_info.build_key, self._size, self._address,
            _ptr(taps, ctypes.c_double), len(taps), _ptr(sos, ctypes.c_double), sos.shape[0],
            ctypes.byref(cfg))
        _check(self._lib, status, "rlgd_pipeline_init")

    def reset(self) -> None:
        self._lib.rlgd_pipeline_reset(self._address)

    def process(self, counts: np.ndarray, zero_lag: np.ndarray, fir: np.ndarray,
                stripped: np.ndarray, gains: np.ndarray) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (gains (n, 2))."""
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
    """

    _sizeof_name = "rlgd_sizeof_demod"

    def __init__(self, method: str, fir_taps, sos, settings: dict, precision: str = "double"):
        self._alloc(precision)
        cfg = demod_config(method, settings)
        taps = None if fir_taps is None else np.ascontiguousarray(fir_taps, dtype=np.float64)
        sos = None if sos is None else np.ascontiguousarray(sos, dtype=np.float64)
        status = self._lib.rlgd_demod_init_checked(
            self._lib.build_info.build_key, self._size, self._address, ctypes.byref(cfg), _ptr(taps, ctypes.c_double),
            0 if taps is None else len(taps), _ptr(sos, ctypes.c_double),
            0 if sos is None else sos.shape[0])
        _check(self._lib, status, f"rlgd_demod_init ({method})")

    def reset(self) -> None:
        self._lib.rlgd_demod_reset(self._address)

    def process(self, counts: np.ndarray, pickoff: np.ndarray | None, zero_lag: np.ndarray,
                fir: np.ndarray, stripped: np.ndarray, gains: np.ndarray) -> None:
        """Run contiguous int64 ``counts`` (and float64 ``pickoff`` or None) through; outputs in place."""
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
    """

    _sizeof_name = "rlgd_sizeof_iqpipe"

    def __init__(self, fir_taps: np.ndarray, design, precision: str = "double",
                 agile_sigma: float | None = None):
        self._alloc(precision)
        taps = np.ascontiguousarray(fir_taps, dtype=np.float64)
        c = design.config
        cfg = IQKFConfig(omega=c["omega"], body_order=c["body_order"], num_tones=c["num_tones"],
                         track_gain=c["track_gain"], track_block=c["track_block"],
                         track_limit=c["track_limit"])
        for h in range(c["num_tones"]):
            cfg.tone_mult[h] = c["tone_mult"][h]
            cfg.tone_omega[h] = c["tone_omega"][h]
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
                             for k in ("p_quiet", "q", "inflate")]
            p_quiet, q, inflate = self._agility
            sigma = ag["sigma"] if agile_sigma is None else agile_sigma
            status = self._lib.rlgd_iqpipe_set_agility(
                self._address, 1, _ptr(p_quiet, ctypes.c_double), p_quiet.size,
                _ptr(q, ctypes.c_double), _ptr(inflate, ctypes.c_double), n, ag["r"], sigma,
                ag["tol"], ag["max_len"], ag["holdoff"], ag["max_triggers"],
                ag["twin_sigma"], ag["window"], ag["spike_sigma"])
            _check(self._lib, status, "rlgd_iqpipe_set_agility")

    def reset(self) -> None:
        self._lib.rlgd_iqpipe_reset(self._address)

    def agile_counts(self) -> tuple[int, int, int]:
        """(agile episodes begun, samples spent agile, episodes abandoned) since the last reset."""
        a = self._address
        return (int(self._lib.rlgd_iqpipe_agile_events(a)),
                int(self._lib.rlgd_iqpipe_agile_samples(a)),
                int(self._lib.rlgd_iqpipe_agile_aborts(a)))

    def process(self, counts: np.ndarray, zero_lag, fir, stripped, phasor, omega) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (any may be None;
        ``phasor`` (n, 2), ``omega`` rad/sample)."""
        self._lib.rlgd_iqpipe_process(self._address, _ptr(counts, ctypes.c_int64),
                                      counts.shape[0], _ptr(zero_lag, ctypes.c_double),
                                      _ptr(fir, ctypes.c_double), _ptr(stripped, ctypes.c_double),
                                      _ptr(phasor, ctypes.c_double), _ptr(omega, ctypes.c_double))

