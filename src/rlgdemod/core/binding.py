"""ctypes binding of the compiled C core (csrc/): its objects, each in a buffer Python owns.

Python validates and shapes; C computes. Each C object lives in a NumPy byte buffer that Python owns
(the C core never allocates, and no struct holds a pointer: every array a C object uses is inside
it), so a streaming state is plain bytes: :class:`Pipeline`, :class:`Demod`, :class:`IQPipeline`
and :class:`Guard` copy and pickle as those bytes and reload the library on the other side
(:class:`_CoreObject`). The counters a caller reads after each block (recoveries, the guard's
counts, kalman-iq's agility) are read from those bytes, at the offsets the library's layout table
gives, without a call per counter.

For streaming short chunks, each object's ``block_call`` binds its block function to the kept
buffers of a :class:`BlockBuffers` (addresses taken once): one ctypes call per chunk on plain
addresses, which costs little more than the C it runs.

The library and its checks are :mod:`rlgdemod.core.library`, the configuration structs
:mod:`rlgdemod.core.structs` (their names are re-exported here).
"""

from __future__ import annotations

import ctypes
import math

import numpy as np

from rlgdemod.core.library import (  # noqa: F401  (re-exported: the binding's public names)
    ABI_VERSION, BuildInfo, LayoutEntry, check_build, default_demod_config,
    default_kalman_config, field_offset, library)
from rlgdemod.core.structs import (  # noqa: F401
    C_METHODS, DEMOD_COMMON, DEMOD_PARTS, MAX_IQ_STATES, MAX_IQ_TONES, MIRRORS, DemodConfig,
    DemodIQKFSettings, DemodLmsSettings, DemodMovingAverageSettings, DemodNotchSettings,
    DemodRlsSettings, GuardConfig, IQKFConfig, KalmanConfig, LmsConfig, MovingAverageConfig,
    NotchConfig, RlsConfig, demod_config, iq_config, iq_demod_config)
from rlgdemod.errors import CoreError, InputError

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


def _ptr(a: np.ndarray | None, ctype):
    if a is None:
        return None
    return a.ctypes.data_as(ctypes.POINTER(ctype))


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
    """What the C objects share: a state buffer of ``sizeof`` bytes in a NumPy array.

    Copying or pickling keeps the buffer and the precision and drops the loaded library (a
    ``ctypes.CDLL``, which neither copies nor pickles) and what is derived from the buffer's
    address (the address itself, views of its counters); unpickling loads the library again and
    checks that its object has the size the bytes were saved from, so a state never runs on a
    build it was not made by. The bytes are the whole C object (no pointers inside), so the copy
    continues the stream bit for bit.
    """

    _sizeof_name = ""  # the C function giving sizeof(object), e.g. "rlgd_sizeof_pipeline"
    _log_field = ""  # its recovery log, e.g. "rlgd_pipeline.recovery_log" ("" when none)
    # rebuilt after a copy (_bind): the library, the state's address and views of it
    _derived = ("_lib", "_address", "_ints", "_reals", "_log_at", "_count_at", "_t_at", "_t_view",
                "_agile_at")

    def _alloc(self, precision: str) -> None:
        self._precision = precision
        self._lib = library(precision)
        self._size = int(getattr(self._lib, self._sizeof_name)())
        # float64 elements: NumPy aligns them for any C scalar the struct holds.
        self._state = np.zeros((self._size + 7) // 8, dtype=np.float64)
        self._bind()

    def _bind(self) -> None:
        """What each call would otherwise look up: the state's address, its bytes as int64s, the
        index of each counter read from them."""
        self._address = self._state.ctypes.data
        # its bytes as int64s and as doubles: a memoryview's item is a Python number at once,
        # about ten times cheaper to read than a NumPy scalar
        self._reals = memoryview(self._state)
        self._ints = self._reals.cast("B").cast("q")
        if self._log_field:
            self._log_at = tuple(self._index(self._log_field, "rlgd_recovery_log." + f)
                                 for f in ("seen", "burst_first", "burst_last"))

    def _index(self, *fields: str) -> int:
        """The int64 index in the state of a field (a chain of nested members' offsets)."""
        return sum(field_offset(self._lib, f) for f in fields) // 8

    def __getstate__(self) -> dict:
        return {k: v for k, v in self.__dict__.items() if k not in self._derived}

    def __setstate__(self, state: dict) -> None:
        lib = library(state["_precision"])
        size = int(getattr(lib, self._sizeof_name)())
        if size != state["_size"]:
            raise CoreError(f"{type(self).__name__}: the saved state is a {state['_size']}-byte C "
                            f"object, this build's is {size} bytes (a different core build)")
        self.__dict__.update(state)
        self._lib = lib
        self._bind()

    def state_bytes(self) -> int:
        """Size of the C state, bytes."""
        return self._size

    def recoveries(self) -> int:
        """Times the method's stripper (or estimator) blew up and was re-initialised from the data
        since init or reset (0 for fir and integer-period): the recovery log's count."""
        return self._ints[self._log_at[0]]

    def recovery_burst(self) -> tuple[int, int]:
        """Samples (since init or reset) of the latest burst's first and last recovery; -1, -1."""
        return self._ints[self._log_at[1]], self._ints[self._log_at[2]]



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
        #: the design of its own predictor (None: the method's), and the step detector's
        #: (signature, mark, nuisance rows or None) once set: what export-c writes for a target
        self.predictor, self.step = predictor, None
        key = self._lib.build_info.build_key
        if predictor is None:
            status = self._lib.rlgd_guard_init_checked(key, self._size, self._address,
                                                       ctypes.byref(self.config))
        else:
            self._gain = np.ascontiguousarray(predictor.gain, dtype=np.float64)
            status = self._lib.rlgd_guard_init_predictor_checked(
                key, self._size, self._address, ctypes.byref(self.config),
                ctypes.byref(iq_config(predictor)), _ptr(self._gain, ctypes.c_double),
                len(self._gain))
        _check(self._lib, status, "rlgd_guard_init")

    def _bind(self) -> None:
        super()._bind()
        at = [self._index("rlgd_guard." + k) for k in GUARD_COUNTS]
        if at != list(range(at[0], at[0] + len(at))):  # one int64 after the other (rlgd_guard.h)
            raise CoreError("rlgd_guard's counters are not consecutive int64s: rebuild the core")
        self._count_at = slice(at[0], at[0] + len(at))
        # the threshold is the build's real (rlgd_real): a float in the float build
        size = self._lib.build_info.real_size
        at = field_offset(self._lib, "rlgd_guard.t")
        self._t_view = self._reals if size == 8 else self._reals.cast("B").cast("f")
        self._t_at = at // size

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

    def set_step(self, signature, mark: bool = False, nuisance=None) -> None:
        """Turns on the step detector for slips below the threshold (``rlgd_guard_set_step``):
        ``signature`` the method's innovations after a unit step of the counts, first 1;
        ``mark``: a found slip's window before its last sample gets 2 in ``rejected``;
        ``nuisance`` (rows of the signature's length, or None): the innovations after a jump of
        other states, fitted beside the step (``rlgd_guard_set_step_nuisance``)."""
        sig = np.ascontiguousarray(signature, dtype=np.float64)
        status = self._lib.rlgd_guard_set_step(self._address, _ptr(sig, ctypes.c_double), len(sig),
                                               int(bool(mark)))
        _check(self._lib, status, "rlgd_guard_set_step")
        if nuisance is not None:
            cols = np.ascontiguousarray(np.reshape(nuisance, (-1, len(sig))), dtype=np.float64)
            status = self._lib.rlgd_guard_set_step_nuisance(
                self._address, _ptr(cols, ctypes.c_double), cols.shape[0])
            _check(self._lib, status, "rlgd_guard_set_step_nuisance")
        self.settings["step_window_samples"] = len(sig)
        self.step = (sig, bool(mark), None if nuisance is None else cols)

    def stats(self) -> dict:
        """The guard's counters since the reset (:data:`GUARD_COUNTS`), and its threshold now
        (read from its bytes: what rlgd_guard_stats and rlgd_guard_threshold return)."""
        out: dict = {}
        self.update_stats(out)
        return out

    def update_stats(self, into: dict) -> None:
        """:meth:`stats` written into ``into`` (a report kept from call to call)."""
        into.update(zip(GUARD_COUNTS, self._ints[self._count_at].tolist()))
        into["threshold_pulses"] = self._t_view[self._t_at]


class BlockBuffers:
    """Kept buffers for streaming chunks of up to ``capacity`` samples through a core, and their
    addresses, taken once (``arr.ctypes.data`` costs about as much as the core's work on a few
    samples). ``out`` holds a chunk of n samples' outputs packed for that n, so that one copy
    takes them all (:meth:`addresses`): zero_lag, fir, stripped (n float64 each), the gains (n x
    2), then the rejected flags (n bytes); ``omega`` kalman-iq's tracked frequency. A copy or a
    pickle allocates its own (addresses do not travel).
    """

    def __init__(self, capacity: int):
        self.capacity = int(capacity)
        self.counts = np.zeros(self.capacity, dtype=np.int64)
        self.pickoff = np.zeros(self.capacity)
        self.out = np.zeros(self.words(self.capacity))
        self.omega = np.zeros(self.capacity)
        self.counts_at, self.pickoff_at, self.out_at, self.omega_at = (
            a.ctypes.data for a in (self.counts, self.pickoff, self.out, self.omega))
        self.omega_items = memoryview(self.omega)  # its items are Python floats at once

    @staticmethod
    def words(n: int) -> int:
        """The float64 words of ``out`` a chunk of ``n`` samples fills."""
        return 5 * n + (n + 7) // 8

    def addresses(self, n: int) -> tuple:
        """Where a chunk of ``n`` samples' zero_lag, fir, stripped, gains and rejected go."""
        b = self.out_at
        return b, b + 8 * n, b + 16 * n, b + 24 * n, b + 40 * n

    def __reduce__(self):
        return BlockBuffers, (self.capacity,)


def _addr(a: np.ndarray | None) -> int | None:
    """The address of a contiguous array's data (None: NULL), for the block functions."""
    return None if a is None else a.ctypes.data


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
    _log_field = "rlgd_pipeline.recovery_log"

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

    def process(self, counts: np.ndarray, zero_lag: np.ndarray, fir: np.ndarray,
                stripped: np.ndarray, gains: np.ndarray, gaps: np.ndarray | None = None,
                rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (gains (n, 2)).
        With a guard: ``gaps`` (int64, samples missing before each count, or None) and
        ``rejected`` (uint8, 1 where a count was held, or None)."""
        n, z = counts.shape[0], _addr(counts)
        if self.guard is not None:
            self._lib.rlgd_guard_pipeline_process(
                self.guard.address, self._address, z, _addr(gaps), n, _addr(zero_lag), _addr(fir),
                _addr(stripped), _addr(gains), _addr(rejected))
            return
        self._lib.rlgd_pipeline_process(self._address, z, n, _addr(zero_lag), _addr(fir),
                                        _addr(stripped), _addr(gains))

    def block_call(self, counts: int, pickoff: int | None, omega: int):
        """The guarded block function bound to kept buffers: ``run(n, zero_lag, fir, stripped,
        gains, rejected)`` on addresses (ints) runs counts[:n] (``pickoff``, ``omega``: unused);
        None without a guard. (Each object's block_call has this shape on purpose: a closure
        calling its own C signature directly is the cheapest call Python makes; a shared helper
        would add a layer to every chunk.)"""
        if self.guard is None:
            return None
        fn, g, p = self._lib.rlgd_guard_pipeline_process, self.guard.address, self._address

        def run(n, zero_lag, fir, stripped, gains, rejected):
            fn(g, p, counts, None, n, zero_lag, fir, stripped, gains, rejected)
        return run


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
    config : DemodConfig, optional
        The configuration itself instead of ``settings`` (kalman-iq's, :func:`iq_demod_config`).
    """

    _log_field = "rlgd_demod.recovery_log"
    _sizeof_name = "rlgd_sizeof_demod"

    def __init__(self, method: str, fir_taps, sos, settings: dict, precision: str = "double",
                 guard: Guard | None = None, config: DemodConfig | None = None):
        self.guard = guard
        self._alloc(precision)
        cfg = demod_config(method, settings) if config is None else config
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
            blame = _blame(self._lib, init, cfg, DEMOD_PARTS.get(method, []) + DEMOD_COMMON,
                           precision)
        _check(self._lib, status, f"rlgd_demod_init ({method})", blame)

    def reset(self) -> None:
        self._lib.rlgd_demod_reset(self._address)
        if self.guard is not None:
            self.guard.reset()

    def process(self, counts: np.ndarray, pickoff: np.ndarray | None, zero_lag: np.ndarray,
                fir: np.ndarray, stripped: np.ndarray, gains: np.ndarray,
                gaps: np.ndarray | None = None, rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` (and float64 ``pickoff`` or None) through; outputs in place.
        With a guard: ``gaps`` and ``rejected`` as :meth:`Pipeline.process`."""
        n, z = counts.shape[0], _addr(counts)
        if self.guard is not None:
            self._lib.rlgd_guard_demod_process(
                self.guard.address, self._address, z, _addr(pickoff), _addr(gaps), n,
                _addr(zero_lag), _addr(fir), _addr(stripped), _addr(gains), _addr(rejected))
            return
        self._lib.rlgd_demod_process(self._address, z, _addr(pickoff), n, _addr(zero_lag),
                                     _addr(fir), _addr(stripped), _addr(gains))

    def block_call(self, counts: int, pickoff: int | None, omega: int):
        """As :meth:`Pipeline.block_call` (``pickoff``: the kept pickoff's address, or None)."""
        if self.guard is None:
            return None
        fn, g, p = self._lib.rlgd_guard_demod_process, self.guard.address, self._address

        def run(n, zero_lag, fir, stripped, gains, rejected):
            fn(g, p, counts, pickoff, None, n, zero_lag, fir, stripped, gains, rejected)
        return run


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
    agile_spike_sigma : float, optional
        The single-innovation agility threshold instead of the design's (a tuned design's is lower).
    agile_provisional_sigma : float, optional
        The provisional output's threshold instead of the design's (``rlgd_iqkf_set_agility_onset``;
        0: none, the design's default; a tuned design's is set).
    guard : bool or dict
        The read-error guard in front of it, predicting with the estimator's own state (True: the
        :data:`GUARD_DEFAULTS`; a dict overrides them, with ``enabled`` False to let every count
        pass, gaps still bridged; False: no guard at all, counts go in as read). Its threshold's
        scale is the design's innovation std.
    fs : float
        Sample rate, Hz (for the guard's running RMS).
    fir : bool
        False: the FIR is not run and its output is 0 (``rlgd_iqpipe_set_fir``), the estimator's
        bit for bit the same: for a caller that has the FIR's output already (tuning).
    """

    _log_field = "rlgd_iqpipe.recovery_log"
    _sizeof_name = "rlgd_sizeof_iqpipe"

    def __init__(self, fir_taps: np.ndarray, design, precision: str = "double", guard=True,
                 fs: float = 4000.0, agile_sigma: float | None = None,
                 agile_spike_sigma: float | None = None,
                 agile_provisional_sigma: float | None = None, fir: bool = True):
        self._alloc(precision)
        taps = np.ascontiguousarray(fir_taps, dtype=np.float64)
        cfg = iq_config(design)
        self.guard = None
        if guard is not False:
            opts = dict(guard) if isinstance(guard, dict) else {}
            enabled = opts.pop("enabled", True)
            step = opts.pop("step", True)
            mark = opts.pop("mark_steps", False)
            self.guard = Guard(math.sqrt(design.innovation_var), (len(taps) - 1) // 2, fs,
                               enabled=enabled, precision=precision, settings=opts)
            signature = getattr(design, "step_signature", None)
            if step and signature is not None:  # slips below the threshold (rlgd_guard.h, STEP)
                self.guard.set_step(signature, mark=mark,
                                    nuisance=getattr(design, "step_nuisance", None))
        self._gain = np.ascontiguousarray(design.gain, dtype=np.float64)
        status = self._lib.rlgd_iqpipe_init_checked(
            self._lib.build_info.build_key, self._size, self._address,
            _ptr(taps, ctypes.c_double), len(taps), ctypes.byref(cfg),
            _ptr(self._gain, ctypes.c_double), len(self._gain))
        _check(self._lib, status, "rlgd_iqpipe_init")
        if not fir:
            self.set_fir(False)
        ag = getattr(design, "agility", None)
        if ag is not None:
            n = len(self._gain)
            self._agility = [np.ascontiguousarray(ag[k], dtype=np.float64)
                             for k in ("p_quiet", "q", "inflate", "manoeuvre")]
            p_quiet, q, inflate, manoeuvre = self._agility
            sigma = ag["sigma"] if agile_sigma is None else agile_sigma
            spike = ag["spike_sigma"] if agile_spike_sigma is None else agile_spike_sigma
            status = self._lib.rlgd_iqpipe_set_agility(
                self._address, 1, _ptr(p_quiet, ctypes.c_double), p_quiet.size,
                _ptr(q, ctypes.c_double), _ptr(inflate, ctypes.c_double),
                _ptr(manoeuvre, ctypes.c_double), n, ag["r"], sigma,
                ag["tol"], ag["max_len"], ag["holdoff"], ag["max_triggers"],
                ag["twin_sigma"], ag["window"], spike)
            _check(self._lib, status, "rlgd_iqpipe_set_agility")
            prov = (ag.get("provisional_sigma", 0.0) if agile_provisional_sigma is None
                    else agile_provisional_sigma)
            status = self._lib.rlgd_iqpipe_set_agility_onset(self._address,
                                                             ag.get("onset_sigma", 0.0), prov)
            _check(self._lib, status, "rlgd_iqpipe_set_agility_onset")
            status = self._lib.rlgd_iqpipe_set_agility_hold(self._address,
                                                            ag.get("hold_sigma", 0.0))
            _check(self._lib, status, "rlgd_iqpipe_set_agility_hold")
            status = self._lib.rlgd_iqpipe_set_agility_refit(
                self._address, ag.get("refit_ratio", 0.0), int(ag.get("refit_after", 1)))
            _check(self._lib, status, "rlgd_iqpipe_set_agility_refit")
            status = self._lib.rlgd_iqpipe_set_agility_quiet_spike(
                self._address, ag.get("quiet_spike_sigma", 0.0))
            _check(self._lib, status, "rlgd_iqpipe_set_agility_quiet_spike")
            episode_len = int(ag.get("episode_len", 0))
            self._q_episode = np.ascontiguousarray(ag.get("q_episode", ag["q"]), dtype=np.float64)
            status = self._lib.rlgd_iqpipe_set_agility_dither(
                self._address, _ptr(self._q_episode, ctypes.c_double), n, episode_len)
            _check(self._lib, status, "rlgd_iqpipe_set_agility_dither")

    def _bind(self) -> None:
        super()._bind()
        self._agile_at = tuple(self._index("rlgd_iqpipe.kf", "rlgd_iqkf." + k)
                               for k in ("agile_events", "agile_samples", "agile_aborts"))

    def reset(self) -> None:
        self._lib.rlgd_iqpipe_reset(self._address)
        if self.guard is not None:
            self.guard.reset()

    def set_fir(self, on: bool) -> None:
        """Run the FIR beside the estimator or not (its output then 0): ``rlgd_iqpipe_set_fir``."""
        _check(self._lib, self._lib.rlgd_iqpipe_set_fir(self._address, int(bool(on))),
               "rlgd_iqpipe_set_fir")

    def agile_counts(self) -> tuple[int, int, int]:
        """(agile episodes begun, samples spent agile, episodes abandoned) since the last reset."""
        ints, (i, j, k) = self._ints, self._agile_at
        return ints[i], ints[j], ints[k]

    def process(self, counts: np.ndarray, zero_lag, fir, stripped, phasor, omega,
                gaps: np.ndarray | None = None, rejected: np.ndarray | None = None) -> None:
        """Run contiguous int64 ``counts`` through; write float64 outputs in place (any may be None;
        ``phasor`` (n, 2), ``omega`` rad/sample). With the guard: ``gaps`` and ``rejected`` as
        :meth:`Pipeline.process`."""
        n, z = counts.shape[0], _addr(counts)
        if self.guard is not None:
            self._lib.rlgd_guard_iqpipe_process(
                self.guard.address, self._address, z, _addr(gaps), n, _addr(zero_lag), _addr(fir),
                _addr(stripped), _addr(phasor), _addr(omega), _addr(rejected))
            return
        self._lib.rlgd_iqpipe_process(self._address, z, n, _addr(zero_lag), _addr(fir),
                                      _addr(stripped), _addr(phasor), _addr(omega))

    def block_call(self, counts: int, pickoff: int | None, omega: int):
        """As :meth:`Pipeline.block_call`; the tracked frequency goes to ``omega`` (an address)."""
        if self.guard is None:
            return None
        fn, g, p = self._lib.rlgd_guard_iqpipe_process, self.guard.address, self._address

        def run(n, zero_lag, fir, stripped, phasor, rejected):
            fn(g, p, counts, None, n, zero_lag, fir, stripped, phasor, omega, rejected)
        return run

