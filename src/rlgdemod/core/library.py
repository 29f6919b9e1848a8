"""Loading the compiled C core (csrc/, built by ``pip install``) and checking it against this binding.

Two builds are loaded: the double one that the package uses, and the float one that the tests check
against the double reference. Each is checked at load (:func:`check_build`): its ABI version, its
scalar type, its capacities and every field of every mirrored configuration struct
(:mod:`rlgdemod.core.structs`), from the library's own layout table; the same table gives the
offsets of the few counters the binding reads from an object's bytes (:func:`field_offset`).
"""

from __future__ import annotations

import ctypes
import os
import sys
from pathlib import Path

from rlgdemod.core.structs import (MAX_IQ_TONES, MIRRORS, DemodConfig, GuardConfig, IQKFConfig,
                                   KalmanConfig, LmsConfig, NotchConfig, RlsConfig)

_HERE = Path(__file__).resolve().parents[1]  # the package folder, where pip installs the libraries

_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_int64_p = ctypes.POINTER(ctypes.c_int64)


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


#: The C core's ABI version this binding is written for (csrc/rlgd_types.h, RLGD_ABI_VERSION).
ABI_VERSION = 11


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
    # The block functions (*_process) take plain addresses (c_void_p: an int, or a ctypes pointer):
    # the cheapest argument ctypes converts, so that a call on a few samples costs little more
    # than the C it runs (rlgdemod.core.block).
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
        "rlgd_demod_process": (v, [p, p, p, i64, p, p, p, p]),
        "rlgd_sizeof_iqpipe": (i64, []),
        "rlgd_iqpipe_init_checked": (i, [key, size, p, _c_double_p, i,
                                         ctypes.POINTER(IQKFConfig), _c_double_p, i]),
        "rlgd_iqpipe_reset": (v, [p]),
        "rlgd_iqpipe_set_fir": (i, [p, ctypes.c_int]),
        "rlgd_iqpipe_set_agility": (i, [p, i, _c_double_p, i, _c_double_p, _c_double_p,
                                        _c_double_p, i, ctypes.c_double, ctypes.c_double,
                                        ctypes.c_double, i, i, i, ctypes.c_double, i,
                                        ctypes.c_double]),
        "rlgd_iqpipe_set_agility_onset": (i, [p, ctypes.c_double, ctypes.c_double]),
        "rlgd_iqpipe_set_agility_dither": (i, [p, _c_double_p, i, i]),
        "rlgd_iqpipe_set_agility_hold": (i, [p, ctypes.c_double]),
        "rlgd_iqpipe_set_agility_refit": (i, [p, ctypes.c_double, i]),
        "rlgd_iqpipe_set_agility_quiet_spike": (i, [p, ctypes.c_double]),
        "rlgd_iqpipe_agile_events": (i64, [p]),
        "rlgd_iqpipe_agile_samples": (i64, [p]),
        "rlgd_iqpipe_agile_aborts": (i64, [p]),
        "rlgd_iqpipe_process": (v, [p, p, i64, p, p, p, p, p]),
        "rlgd_pipeline_process": (v, [p, p, i64, p, p, p, p]),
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
        "rlgd_guard_set_step": (i, [p, _c_double_p, i, i]),
        "rlgd_guard_set_step_nuisance": (i, [p, _c_double_p, i]),
        "rlgd_guard_stats": (v, [p, _c_int64_p, _c_int64_p, _c_int64_p, _c_int64_p, _c_int64_p]),
        "rlgd_guard_threshold": (ctypes.c_double, [p]),
        "rlgd_guard_iqpipe_process": (v, [p, p, p, p, i64, p, p, p, p, p, p]),
        "rlgd_guard_pipeline_process": (v, [p, p, p, p, i64, p, p, p, p, p]),
        "rlgd_guard_demod_process": (v, [p, p, p, p, p, i64, p, p, p, p, p]),
        # the metrics' kernel (csrc/rlgd_allan.h): double in either library
        "rlgd_allan_sum": (ctypes.c_double, [p, p, p, size, size]),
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


def field_offset(lib: ctypes.CDLL, name: str) -> int:
    """The byte offset of ``"struct.member"`` in its struct, from the library's layout table (for
    reading a counter from an object's bytes without a call per counter); a KeyError names a
    field the library does not list."""
    table = lib.__dict__.get("field_layout")
    if table is None:
        count = ctypes.c_int(0)
        entries = lib.rlgd_get_layout(ctypes.byref(count))
        table = lib.field_layout = {entries[i].name.decode(): (int(entries[i].offset),
                                                               int(entries[i].size))
                                    for i in range(count.value)}
    try:
        return table[name][0]
    except KeyError:
        raise KeyError(f"{name} is not in the core's layout table (a core older than the "
                       f"binding: rebuild it)") from None
