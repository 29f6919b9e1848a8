"""The API's names and its input checks: the sample rate, a chunk of counts, its pickoff and its
times (``t=``), the number of gyros, an ``out=`` result to write into, renamed keywords."""

from __future__ import annotations

import warnings

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod.core.counter import as_counts
from rlgdemod.errors import InputError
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

#: How far a time (``t=`` in seconds) may sit from the sample grid ``t0 + k / fs`` (``t0`` the
#: first sample's time), samples, beyond what float64 resolves of it.
GRID_TOLERANCE_SAMPLES = 0.01

# Far above any pulse counter's sample rate (RLG electronics sample at kHz to a few hundred kHz);
# beyond it a second of record (what configuration reads) is no longer an int64 count of samples
# that fits in memory, and --fs 1e308 overflowed to an internal error.
MAX_SAMPLE_RATE_HZ = 1e9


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


def deprecated(old: str, new: str) -> None:
    warnings.warn(f"{old} is deprecated: use {new}", DeprecationWarning, stacklevel=4)


def renamed(keywords: dict, given, old: str, new: str):
    """The value of a renamed keyword: ``given`` (the new name's), or the old name's with a
    DeprecationWarning; both at once is an error."""
    if old not in keywords:
        return given
    value = keywords.pop(old)
    if given is not None:
        raise InputError(f"{old}= and {new}= are the same thing: give {new}= only")
    deprecated(f"{old}=", f"{new}=")
    return value


# --------------------------------------------------------------------------------------------------
# input checks


def check_chunk(chunk, where: str, first_sample: int) -> np.ndarray:
    """A chunk of counts as int64, shape (n,) or (n, gyros), or an InputError saying what is wrong
    and at which sample of the record."""
    arr = np.asarray(chunk)
    if arr.ndim not in (1, 2):
        raise InputError(f"{where}: counts must be 1-D (samples) or 2-D (samples x gyros), "
                         f"got shape {arr.shape}")
    return as_counts(arr, where=where, first_sample=first_sample)


def check_pickoff(pickoff, shape: tuple, where: str, expected: bool,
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


def check_n_gyros(n_gyros) -> int | None:
    if n_gyros is not None and (isinstance(n_gyros, (bool, np.bool_)) or
                                not isinstance(n_gyros, (int, np.integer)) or n_gyros < 1):
        raise InputError(f"n_gyros must be a whole number >= 1, got {n_gyros!r}")
    return None if n_gyros is None else int(n_gyros)


def columns(a: np.ndarray | None, n: int) -> list:
    """One 1-D column per gyro of ``a`` (None: None for each)."""
    if a is None:
        return [None] * n
    return [a] if a.ndim == 1 else [a[:, i] for i in range(n)]



#: What each array of an ``out=`` result holds: (dtype, shape past the chunk's own).
_OUT_FIELDS = {"zero_lag": (np.float64, ()), "fir": (np.float64, ()), "stripped": (np.float64, ()),
               "gains": (np.float64, (2,)), "rejected": (np.bool_, ())}


def check_out(out, shape: tuple, where: str) -> None:
    """Refuse an ``out=`` that cannot take the output of a chunk of counts of ``shape``: it must be
    a DemodResult whose arrays are writeable, C-contiguous, of the output's dtype and shape (a
    result of an earlier chunk like this one)."""
    if not isinstance(out, DemodResult):
        raise InputError(f"{where}: out must be a DemodResult of an earlier chunk of the same "
                         f"shape, got {type(out).__name__}")
    for name, (dtype, more) in _OUT_FIELDS.items():
        a, want = getattr(out, name), tuple(shape) + more
        if not (isinstance(a, np.ndarray) and a.dtype == dtype and a.shape == want
                and a.flags.c_contiguous and a.flags.writeable):
            got = (f"{a.dtype} {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__)
            raise InputError(f"{where}: out.{name} must be a writeable contiguous "
                             f"{np.dtype(dtype)} array of shape {want} (a result of an earlier "
                             f"chunk like this one), got {got}")


def write_into(out: DemodResult, result: DemodResult) -> DemodResult:
    """``result``'s arrays copied into ``out``'s (checked by :func:`check_out`); ``out``."""
    for name in _OUT_FIELDS:
        np.copyto(getattr(out, name), getattr(result, name))
    out.settings, out.sample_numbers = result.settings, result.sample_numbers
    out.time_offset_s = result.time_offset_s
    return out
