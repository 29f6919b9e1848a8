"""Simulated counter output of mechanically dithered ring laser gyros, with ground truth.

:func:`simulate` returns a :class:`Record`: the counter readings a demodulator sees, and the angle an
ideal demodulator would output. Named scenarios (:func:`list_scenarios`) set up typical cases; every
parameter can be overridden by keyword. :func:`unwrap_counts` and :func:`wrap_counts` convert between
a fixed-width counter and 64-bit counts.

The model, per gyro axis (angles in pulses; one pulse is ``pulse_arcsec`` of angle):

* Body motion ``b(t)`` (``motion``), times ``axis_scale``; every profile starts at angle 0 and is
  integrated analytically, so ``b`` is exact at every sample:

  - ``static``; ``rate``: ``rate_deg_s * t``;
  - ``sine``: ``amplitude_deg * (sin(2 pi freq_hz t + phase) - sin(phase))``;
  - ``sector_scan``: from rest, accelerate at ``accel_deg_s2`` to ``scan_rate_deg_s``, cruise,
    decelerate to rest at ``+sector_deg``, then the same back to 0, and again (a triangular rate
    profile, peak ``sqrt(accel_deg_s2 * sector_deg)``, if the sector is too short to reach the
    cruise rate);
  - ``turntable``: at rest for ``static_s``, then step ``i`` starts at ``static_s + i *
    turntable_step_s``: the rate ramps at ``accel_deg_s2`` from the previous step's rate to
    ``turntable_rates_deg_s[i]`` and holds it to the step's end; the last rate is held to the end;
  - ``user``: ``rate_deg_s`` as a NumPy array of per-sample rates (linear between samples, the angle
    their trapezoid integral) or ``angle_deg`` as a NumPy array of per-sample angles.
* Truth ``T(t) = counter_start + p0 + (1 + scale_factor_ppm 1e-6) b(t) + bias t + W(t)`` with ``p0``
  the sub-pulse phase at t = 0 and ``W`` the angle random walk (a Wiener process sampled exactly).
* Dither ``d(t)``: the position of a 2nd-order resonator (``dither_hz``, ``q_factor``), discretised
  exactly for a drive held constant over each sample (as a digital drive is), with its coefficients
  refreshed often enough to follow a drifting frequency. The drive is a sinusoid at the dither
  frequency whose nominal level holds the amplitude at ``dither_pulses``; noise injection multiplies it
  by ``1 + noise_injection * U(-1, 1)``, a new value every U(``noise_hold_ms``) ms, which the resonator
  smooths (time constant ``q_factor / (pi dither_hz)``) into a wandering amplitude. 3rd and 5th
  harmonics ride on the resonator's amplitude and phase; each axis also sees ``coupling`` times the
  other axes' dither.
* Lock-in (off by default): ``adler`` adds at each zero crossing of the total rate the phase kick of
  the Adler equation integrated through the crossing, ``-2 Omega_L / sqrt(|d rate/dt|) *
  sin(psi + sign pi/4)`` pulses (psi the Sagnac phase, pi/2 per pulse); ``deadzone`` replaces each
  sample's increment by the averaged Adler beat ``sign(x) sqrt(x^2 - (Omega_L/fs)^2)`` (0 inside the
  dead zone), which suits an undithered gyro.
* Counter: ``counts = floor(T + d + lock-in error + 1/2)``, wrapped to ``counter_bits`` as a signed
  two's-complement value. The half pulse makes the average count of a well-dithered gyro equal
  ``T + d``, so a perfect low-pass of ``counts - dither`` matches ``truth`` without offset.
* Field faults (all off by default; the ``read_errors``, ``slips``, ``shock``, ``vibration``,
  ``vibration_band``, ``dropped_samples`` and ``field`` scenarios turn them on). Drawn ones lie after
  ``faults_after_s``, each in its own time slot (at least 50 ms apart); where each one is, and how
  big, is in ``params`` (``read_error_samples``, ``slip_values``, ``drop_lengths``, ``shock_at_s``...).

  - *shocks* (body motion, in ``T``): a rate pulse of ``shock_rate_deg_s``, each edge
    ``shock_rise_ms`` long (``half_sine``: ``(1 - cos(pi u / rise)) / 2`` of the peak; ``ramp``:
    linear), ``shock_hold_ms`` at the peak, then back to the profile's rate; the angle is the exact
    integral, so the shock leaves the body turned by ``rate x (rise + hold)``;
  - *vibration* (body motion, in ``T``, pulses): tones ``vibration_pulses (sin(2 pi f t + phase) -
    sin(phase))`` at each ``vibration_hz``, or band-limited noise (``vibration_band_hz``): 64 tones of
    drawn frequency in the band whose total RMS is ``vibration_pulses / sqrt(2)``;
  - *read errors* (counter only): one sample's count is off by a drawn 100 to 10 000 pulses
    (log-uniform, either sign), the next one right: ``truth`` does not see them;
  - *slips* (counter): from one sample on the count carries a drawn whole number of pulses more or
    less, and keeps it. No counts can tell that offset from angle once it has stayed, so the angle
    a demodulator should output follows it: ``truth`` carries it too, ``Record.slip_offset`` says
    how much (``truth - slip_offset`` is the angle without slips);
  - *dropped samples* (the logger): ``drops`` gaps of 1 to 20 consecutive samples are missing from
    the record; the counter kept counting, so the next kept sample holds the whole increment.
    ``Record.sample_numbers`` numbers the kept samples (``Record.t`` their times); ``truth`` is the
    angle at each kept sample.

Records are generated in chunks with carried state and per-block random generators keyed by sample
index, so any length fits in bounded working memory and the same seed gives the same record bit for
bit, whatever the chunking.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Integral, Real

import numpy as np
from rlgdemod.lazy import lazy_module

from rlgdemod.core.counter import CounterUnwrapper
from rlgdemod.errors import InputError
from rlgdemod.sim.faults import plan_faults
from rlgdemod.sim.scenarios import AXIS_DITHER_HZ, DEFAULTS, PARAMETERS, PER_AXIS, SCENARIOS, UNITS

linalg = lazy_module("scipy.linalg")  # imported at first use (rlgdemod.lazy)
signal = lazy_module("scipy.signal")

__all__ = ["Record", "list_scenarios", "simulate", "unwrap_counts", "wrap_counts"]

_CHUNK = 1 << 16  # samples generated per pass: bounds the working memory, not the result
_BLOCK = 1 << 12  # resonator coefficients refreshed at least every _BLOCK samples (frequency drift)
_RNG_BLOCK = 1 << 16  # one random generator per this many samples of per-sample noise
_SEGMENT_BATCH = 1024  # drive-noise hold segments drawn per generator
_STREAM_INIT, _STREAM_ARW, _STREAM_DRIVE = 0, 1, 2
_MOTIONS = ("static", "rate", "sine", "sector_scan", "turntable", "user")
_LOCKIN_MODELS = ("adler", "deadzone")


# --------------------------------------------------------------------------------------------------
# The record and the public helpers


@dataclass
class Record:
    """A simulated gyro recording with its ground truth.

    For one axis the arrays have shape ``(n,)``, for several ``(n, axes)``.

    Attributes
    ----------
    counts : ndarray of int64
        What the counter shows at each sample, pulses: wrapped to ``counter_bits`` as a signed
        two's-complement value when ``counter_bits < 64``.
    truth : ndarray of float64
        The low-frequency angle an ideal demodulator would output, pulses: body angle (scale factor
        applied) + bias + angle random walk, on the scale of the unwrapped counts (not wrapped).
        Its resolution is that of float64 at the size of the angle: 2**-12 pulse at 2**40.
    fs : float
        Sample rate, Hz.
    params : dict
        Every parameter used (random draws resolved), JSON-serialisable; units in the key names and
        in ``params["units"]``.
    counter_bits : int
        Counter width, bits.
    dither : ndarray of float64
        The dither angle added to each axis (own dither, harmonics and coupled dither), pulses.
    slip_offset : ndarray of int64 or None
        The counter's slips summed up to each sample, pulses (None without slips): ``truth``
        carries them (a demodulator follows a slip), ``truth - slip_offset`` is the angle without.
    sample_numbers : ndarray of int64 or None
        The logger's number of each kept sample when samples were dropped (``drops``), None when
        every sample was kept; the sample times are ``t = sample_numbers / fs``.
    """

    counts: np.ndarray
    truth: np.ndarray
    fs: float
    params: dict
    counter_bits: int
    dither: np.ndarray
    slip_offset: np.ndarray | None = None
    sample_numbers: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.counts.shape[0])

    @property
    def n_axes(self) -> int:
        """Number of gyro axes."""
        return 1 if self.counts.ndim == 1 else int(self.counts.shape[1])

    @property
    def t(self) -> np.ndarray:
        """Sample times, s (of the kept samples when some were dropped)."""
        if self.sample_numbers is not None:
            return self.sample_numbers / self.fs
        return np.arange(len(self)) / self.fs

    def unwrapped(self) -> np.ndarray:
        """The counts unwrapped to 64 bits (starting from the first reading), pulses."""
        return unwrap_counts(self.counts, self.counter_bits)


def list_scenarios() -> dict[str, str]:
    """The named scenarios of :func:`simulate`, each with a one-line description.

    Returns
    -------
    dict of str to str
        Scenario name -> description.

    Examples
    --------
    >>> from rlgdemod.sim.simulator import list_scenarios
    >>> scenarios = list_scenarios()
    >>> "radar_scan" in scenarios
    True
    >>> scenarios["high_rate"]
    'constant 100 deg/s, for long runs (a 32-bit counter wraps after ~46 min)'
    """
    return {name: desc for name, (desc, _) in SCENARIOS.items()}


def _check_bits(bits) -> int:
    if isinstance(bits, bool) or not isinstance(bits, Integral) or not 2 <= int(bits) <= 64:
        raise InputError(f"counter_bits must be a whole number from 2 to 64, got {bits!r}")
    return int(bits)


def _as_int_counts(counts, name: str) -> np.ndarray:
    c = np.asarray(counts)
    if c.dtype.kind not in "iu":
        raise InputError(f"{name}: counts must be integers, got dtype {c.dtype}")
    return c.astype(np.int64, copy=False)


def wrap_counts(counts, bits: int) -> np.ndarray:
    """Wrap 64-bit counts to a ``bits``-wide signed two's-complement counter.

    Parameters
    ----------
    counts : array_like of int
        Counts, pulses.
    bits : int
        Counter width, 2 to 64 bits.

    Returns
    -------
    ndarray of int64
        The counter readings, in ``[-2**(bits-1), 2**(bits-1))``, same shape.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import wrap_counts
    >>> wrap_counts(np.array([32767, 32768, 65536, -32769]), 16).tolist()
    [32767, -32768, 0, 32767]
    """
    bits = _check_bits(bits)
    c = _as_int_counts(counts, "wrap_counts")
    if bits == 64:
        return c.copy()
    half = 1 << (bits - 1)
    return ((c + half) & ((1 << bits) - 1)) - half


def unwrap_counts(counts, bits: int) -> np.ndarray:
    """Undo a ``bits``-wide counter's wrap-around.

    Consecutive readings are differenced modulo ``2**bits`` into ``[-2**(bits-1), 2**(bits-1))`` (so
    the counter must move less than half its range between samples) and summed, starting from the
    first reading. A 2-D input is unwrapped along axis 0 (samples), each column on its own.

    Parameters
    ----------
    counts : array_like of int
        Counter readings, pulses, shape ``(n,)`` or ``(n, axes)``.
    bits : int
        Counter width, 2 to 64 bits.

    Returns
    -------
    ndarray of int64
        The 64-bit counts, pulses, same shape; ``out[0] == counts[0]``.

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import unwrap_counts
    >>> unwrap_counts(np.array([32766, 32767, -32768, -32767, 32767]), 16).tolist()
    [32766, 32767, 32768, 32769, 32767]
    """
    bits = _check_bits(bits)
    c = _as_int_counts(counts, "unwrap_counts")
    if c.ndim == 0:
        raise InputError("unwrap_counts: counts must be an array of samples, got a scalar")
    return CounterUnwrapper(bits).process(c)  # the demodulator's own (streaming) unwrapper


# --------------------------------------------------------------------------------------------------
# Parameters: merge, validate, expand per axis


def _real(name, v, *, lo=None, hi=None, lo_open=False, hi_open=False, allow_none=False):
    if v is None and allow_none:
        return None
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, Real) or not math.isfinite(v):
        raise InputError(f"{name} must be a finite number, got {v!r}")
    v = float(v)
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise InputError(f"{name} must be {'>' if lo_open else '>='} {lo:g}, got {v:g}")
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise InputError(f"{name} must be {'<' if hi_open else '<='} {hi:g}, got {v:g}")
    return v


def _integer(name, v, lo, hi):
    if isinstance(v, Real) and not isinstance(v, (bool, np.bool_)) and not isinstance(v, Integral):
        if math.isfinite(v) and float(v).is_integer():
            v = int(v)
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, Integral) or not lo <= int(v) <= hi:
        raise InputError(f"{name} must be a whole number from {lo} to {hi}, got {v!r}")
    return int(v)


def _choice(name, v, choices):
    if v not in choices:
        raise InputError(f"{name} must be one of {', '.join(choices)}; got {v!r}")
    return v


def _real_list(name, v, *, min_len=1):
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if not isinstance(v, (list, tuple)) or len(v) < min_len:
        raise InputError(f"{name} must be a list of at least {min_len} numbers, got {v!r}")
    return [_real(f"{name}[{i}]", x) for i, x in enumerate(v)]


_SCALAR_CHECKS = {
    "pulse_arcsec": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "counter_start": lambda n, v: _integer(n, v, -(1 << 62), 1 << 62),
    "counter_phase_pulses": lambda n, v: _real(n, v, lo=-0.5, hi=0.5, hi_open=True, allow_none=True),
    "dither_hz": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "dither_pulses": lambda n, v: _real(n, v, lo=0),
    "dither_phase_deg": lambda n, v: _real(n, v, allow_none=True),
    "q_factor": lambda n, v: _real(n, v, lo=5),
    "noise_injection": lambda n, v: _real(n, v, lo=0, hi=1, hi_open=True),
    "dither_drift_hz": lambda n, v: _real(n, v),
    "dither_thermal_hz": lambda n, v: _real(n, v, lo=0),
    "dither_thermal_period_s": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "harmonic3": lambda n, v: _real(n, v, lo=0, hi=0.5),
    "harmonic5": lambda n, v: _real(n, v, lo=0, hi=0.5),
    "harmonic3_phase_deg": lambda n, v: _real(n, v),
    "harmonic5_phase_deg": lambda n, v: _real(n, v),
    "arw_deg_rth": lambda n, v: _real(n, v, lo=0),
    "bias_deg_h": lambda n, v: _real(n, v),
    "scale_factor_ppm": lambda n, v: _real(n, v, lo=-1e5, hi=1e5),
    "lockin_deg_s": lambda n, v: _real(n, v, lo=0),
    "lockin_phase_deg": lambda n, v: _real(n, v),
    "axis_scale": lambda n, v: _real(n, v),
    "rate_deg_s": lambda n, v: _real(n, v),
    "amplitude_deg": lambda n, v: _real(n, v),
    "freq_hz": lambda n, v: _real(n, v, lo=0),
    "phase_deg": lambda n, v: _real(n, v),
    "scan_rate_deg_s": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "sector_deg": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "accel_deg_s2": lambda n, v: _real(n, v, lo=0, lo_open=True),
    "static_s": lambda n, v: _real(n, v, lo=0),
    "turntable_step_s": lambda n, v: _real(n, v, lo=0, lo_open=True),
}


def _per_axis(name, value, axes, check):
    """A per-axis parameter as a list of ``axes`` checked values (a scalar is broadcast)."""
    if isinstance(value, np.ndarray) and value.ndim == 1 and name != "rate_deg_s":
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        if len(value) != axes:
            raise InputError(f"{name} has {len(value)} values but axes={axes}: give one value per "
                             f"axis, or one number for all")
        return [check(f"{name}[{i}]", v) for i, v in enumerate(value)]
    return [check(name, value)] * axes


def _user_array(name, value, n, axes):
    a = np.asarray(value, dtype=np.float64) if not isinstance(value, np.ndarray) else value
    if a.dtype.kind not in "iuf":
        raise InputError(f"{name} must be an array of numbers, got dtype {a.dtype}")
    a = a.astype(np.float64, copy=False)
    if a.ndim == 2 and a.shape[1] == 1 and axes == 1:
        a = a[:, 0]
    if a.ndim not in (1, 2) or a.shape[0] != n or (a.ndim == 2 and a.shape[1] != axes):
        want = f"({n},)" + (f" or ({n}, {axes})" if axes > 1 else "")
        raise InputError(f"{name} has shape {a.shape}, but this record needs {want} "
                         f"(n = seconds * fs samples)")
    bad = ~np.isfinite(a)
    if bad.any():
        k = int(np.argmax(bad.reshape(n, -1).any(axis=1)))
        raise InputError(f"{name}: sample {k} is not finite")
    return a


def _generator(seed: int, *key: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))


#: Highest sample rate simulated, Hz: RLG counters are read at 2 to 10 kHz; far above, the
#: resonator's per-sample discretisation becomes singular (fs = 1e20 did).
MAX_FS_HZ = 1e6

#: Most samples in one record: 2^33 is 24 days at 4 kHz, far beyond memory for the arrays anyway.
MAX_SAMPLES = 2 ** 33


def _resolve(scenario, seconds, fs, seed, overrides):
    """Merge defaults, scenario and overrides; validate; return (per-axis settings, params, n)."""
    if not isinstance(scenario, str) or scenario not in SCENARIOS:
        raise InputError(f"unknown scenario {scenario!r}; valid scenarios: {', '.join(SCENARIOS)}")
    unknown = [k for k in overrides if k not in PARAMETERS]
    if unknown:
        raise InputError(f"unknown simulate parameter {unknown[0]!r}; valid parameters: "
                         f"{', '.join(PARAMETERS)}")
    seconds = _real("seconds", seconds, lo=0, lo_open=True)
    fs = _real("fs", fs, lo=0, lo_open=True, hi=MAX_FS_HZ)
    seed = _integer("seed", seed, 0, 2**63 - 1)
    if seconds * fs > MAX_SAMPLES:
        raise InputError(f"seconds * fs gives {seconds * fs:.3g} samples, more than the simulator's "
                         f"{MAX_SAMPLES:.3g} (seconds={seconds:.6g} s at fs={fs:g} Hz)")
    n = int(round(seconds * fs))
    if n < 2:
        raise InputError(f"seconds * fs must give at least 2 samples, got seconds={seconds:g} s at "
                         f"fs={fs:g} Hz")
    p = {**DEFAULTS, **SCENARIOS[scenario][1], **overrides}

    axes = _integer("axes", p["axes"], 1, 3)
    bits = _check_bits(p["counter_bits"])
    pulse_arcsec = _SCALAR_CHECKS["pulse_arcsec"]("pulse_arcsec", p["pulse_arcsec"])
    lockin_model = _choice("lockin_model", p["lockin_model"], _LOCKIN_MODELS)
    hold = _real_list("noise_hold_ms", p["noise_hold_ms"], min_len=2)
    if len(hold) != 2 or not 0 < hold[0] <= hold[1]:
        raise InputError(f"noise_hold_ms must be [low, high] with 0 < low <= high, ms; got {hold}")
    rates_tt = _real_list("turntable_rates_deg_s", p["turntable_rates_deg_s"])

    # body motion: an array makes it a user profile
    rate_is_array = isinstance(p["rate_deg_s"], np.ndarray)
    angle_given = p["angle_deg"] is not None
    motion = _choice("motion", p["motion"], _MOTIONS)
    if rate_is_array and angle_given:
        raise InputError("give either rate_deg_s or angle_deg as an array, not both")
    if rate_is_array or angle_given:
        what = "rate_deg_s" if rate_is_array else "angle_deg"
        if "motion" in overrides and overrides["motion"] != "user":
            raise InputError(f"motion={overrides['motion']!r} conflicts with {what} given as an array "
                             f"(a user profile): leave motion out or set motion='user'")
        motion = "user"
        user = _user_array(what, p[what], n, axes)
    elif motion == "user":
        raise InputError("motion='user' needs rate_deg_s or angle_deg as a NumPy array of n samples")
    else:
        what, user = None, None

    # per-axis values
    if p["dither_hz"] is None:
        p["dither_hz"] = list(AXIS_DITHER_HZ[:axes]) if axes > 1 else AXIS_DITHER_HZ[0]
    ax = {}
    for name in PER_AXIS:
        if name == "rate_deg_s" and rate_is_array:
            continue
        ax[name] = _per_axis(name, p[name], axes, _SCALAR_CHECKS[name])

    coupling = p["coupling"]
    if isinstance(coupling, (list, tuple, np.ndarray)):
        c = np.asarray(coupling, dtype=object)
        if c.shape != (axes, axes):
            raise InputError(f"coupling must be a number or an {axes} x {axes} matrix, got shape "
                             f"{c.shape}")
        cmat = [[_real(f"coupling[{i}][{j}]", c[i, j], lo=-1, hi=1) for j in range(axes)]
                for i in range(axes)]
        if any(cmat[i][i] != 0 for i in range(axes)):
            raise InputError("coupling matrix must have a zero diagonal (each gyro's own dither is "
                             "not a coupling)")
        coupling_out = cmat
    else:
        cval = _real("coupling", coupling, lo=-1, hi=1)
        cmat = [[0.0 if i == j else cval for j in range(axes)] for i in range(axes)]
        coupling_out = cval

    # random draws (always drawn, so that overriding one does not change the other)
    for a in range(axes):
        g = _generator(seed, a, _STREAM_INIT)
        phase0, dphase = float(g.uniform(-0.5, 0.5)), float(g.uniform(0.0, 360.0))
        if ax["counter_phase_pulses"][a] is None:
            ax["counter_phase_pulses"][a] = phase0
        if ax["dither_phase_deg"][a] is None:
            ax["dither_phase_deg"][a] = dphase

    # cross-checks
    for a in range(axes):
        label = f" (axis {a})" if axes > 1 else ""
        if ax["dither_pulses"][a] > 0:
            f0, drift, therm = ax["dither_hz"][a], ax["dither_drift_hz"][a], ax["dither_thermal_hz"][a]
            f_hi, f_lo = f0 + max(drift, 0.0) + therm, f0 + min(drift, 0.0) - therm
            if f_hi >= fs / 2:
                drifts = f" (up to {f_hi:g} Hz with drift)" if f_hi != f0 else ""
                raise InputError(f"dither_hz={f0:g} Hz{label}{drifts} must stay below the Nyquist "
                                 f"frequency fs/2 = {fs / 2:g} Hz")
            if f_lo <= 0:
                raise InputError(f"dither frequency{label} drifts to {f_lo:g} Hz: it must stay above 0")
        if ax["lockin_deg_s"][a] > 0 and lockin_model == "adler" and ax["dither_pulses"][a] == 0:
            raise InputError(f"lockin_model='adler'{label} models a dithered gyro (a kick at each fast "
                             f"zero crossing of the rate); with dither_pulses=0 use "
                             f"lockin_model='deadzone'")
        if motion == "turntable":
            _turntable_knots(ax["static_s"][a], rates_tt, ax["turntable_step_s"][a],
                             ax["accel_deg_s2"][a])  # raises if a ramp does not fit its step

    settings = []
    for a in range(axes):
        s = {name: vals[a] for name, vals in ax.items()}
        s.update(axis=a, coupling_row=cmat[a], user=None if user is None else
                 (user if user.ndim == 1 else user[:, a]), user_kind=what)
        settings.append(s)
    glob = dict(axes=axes, counter_bits=bits, pulse_arcsec=pulse_arcsec, lockin_model=lockin_model,
                noise_hold_ms=hold, turntable_rates_deg_s=rates_tt, motion=motion, n=n, fs=fs,
                seconds=seconds, seed=seed)

    params = {"scenario": scenario, "seconds": seconds, "fs": fs, "seed": seed, "n_samples": n}
    for name in PARAMETERS:
        if name in ax:
            params[name] = ax[name] if axes > 1 else ax[name][0]
        elif name in glob:
            params[name] = glob[name]
        elif name == "coupling":
            params[name] = coupling_out
        else:  # the user array, or its absence
            params[name] = None
    if what is not None:
        params[what] = f"<user array, shape {list(user.shape)}>"
    plan, fault_params = plan_faults(p, n=n, fs=fs, seconds=seconds, seed=seed, axes=axes)
    params.update(fault_params)
    glob["faults"] = plan
    params["units"] = {**UNITS, "seconds": "s", "fs": "Hz", "n_samples": "samples"}
    return glob, settings, params


# --------------------------------------------------------------------------------------------------
# Body motion: angle (deg) and rate (deg/s) at absolute sample indices, integrated analytically


class _PiecewiseLinearRate:
    """Rate linear between knots (held after the last), angle its exact integral; optionally periodic.

    A periodic profile must return to angle 0 over one period (the sector scan does).
    """

    def __init__(self, t_knots, r_knots, period=None):
        self.t = np.asarray(t_knots, dtype=float)
        self.r = np.asarray(r_knots, dtype=float)
        dt = np.diff(self.t)
        self.slope = np.append(np.diff(self.r) / dt, 0.0)
        self.angle = np.concatenate([[0.0], np.cumsum(0.5 * (self.r[:-1] + self.r[1:]) * dt)])
        self.period = period

    def __call__(self, i0, i1, t, need_rate):
        tau = np.mod(t, self.period) if self.period else t
        j = np.clip(np.searchsorted(self.t, tau, side="right") - 1, 0, len(self.t) - 1)
        d = tau - self.t[j]
        angle = self.angle[j] + d * (self.r[j] + 0.5 * self.slope[j] * d)
        return angle, (self.r[j] + self.slope[j] * d) if need_rate else None


def _sector_scan_knots(rate, sector, accel):
    """One period of the trapezoidal sector scan: out to +sector and back, starting at rest."""
    ramp_t = rate / accel
    cruise = sector - rate * ramp_t
    if cruise > 0:
        cruise_t = cruise / rate
        sweep = 2 * ramp_t + cruise_t
        t = [0, ramp_t, ramp_t + cruise_t, sweep, sweep + ramp_t, sweep + ramp_t + cruise_t, 2 * sweep]
        r = [0, rate, rate, 0, -rate, -rate, 0]
    else:  # the sector is too short to reach the cruise rate: triangular rate profile
        peak = math.sqrt(accel * sector)
        ramp_t = peak / accel
        t = [0, ramp_t, 2 * ramp_t, 3 * ramp_t, 4 * ramp_t]
        r = [0, peak, 0, -peak, 0]
    return t, r


def _turntable_knots(static_s, rates, step_s, accel):
    """At rest for static_s, then each rate in turn, ramped at accel and held to the step's end."""
    t, r = [0.0], [0.0]
    if static_s > 0:
        t.append(static_s)
        r.append(0.0)
    current, start = 0.0, static_s
    for i, rate in enumerate(rates):
        ramp = abs(rate - current) / accel
        if ramp > step_s:
            raise InputError(f"turntable step {i} ({current:g} -> {rate:g} deg/s) needs a {ramp:g} s "
                             f"ramp at accel_deg_s2={accel:g} deg/s^2, longer than turntable_step_s="
                             f"{step_s:g} s")
        if ramp > 0:
            t.append(start + ramp)
            r.append(rate)
        if ramp < step_s:
            t.append(start + step_s)
            r.append(rate)
        current, start = rate, start + step_s
    if len(t) == 1:
        t.append(1.0)
        r.append(0.0)
    return t, r


class _UserRate:
    """Per-sample rates, linear between samples: the angle is the trapezoid sum (exact for that)."""

    def __init__(self, rates, fs):
        self.r, self.fs, self.carry = rates, fs, 0.0

    def __call__(self, i0, i1, t, need_rate):
        lo = max(i0, 1)
        steps = 0.5 * (self.r[lo - 1:i1 - 1] + self.r[lo:i1]) / self.fs
        head = [self.carry] if i0 > 0 else [0.0]
        angle = np.cumsum(np.concatenate([head, steps]))
        angle = angle[1:] if i0 > 0 else angle
        self.carry = float(angle[-1])
        return angle, self.r[i0:i1] if need_rate else None


class _UserAngle:
    """Per-sample angles; the rate (for lock-in only) by central differences."""

    def __init__(self, angles, fs):
        self.a, self.fs = angles, fs

    def __call__(self, i0, i1, t, need_rate):
        if not need_rate:
            return self.a[i0:i1], None
        n = len(self.a)
        k = np.arange(i0, i1)
        up, down = np.minimum(k + 1, n - 1), np.maximum(k - 1, 0)
        return self.a[i0:i1], (self.a[up] - self.a[down]) * self.fs / (up - down)


def _make_motion(kind, s, glob):
    if kind == "static":
        return lambda i0, i1, t, need_rate: (np.zeros_like(t), np.zeros_like(t) if need_rate else None)
    if kind == "rate":
        r = s["rate_deg_s"]
        return lambda i0, i1, t, need_rate: (r * t, np.full_like(t, r) if need_rate else None)
    if kind == "sine":
        amp, w, ph = s["amplitude_deg"], 2 * math.pi * s["freq_hz"], math.radians(s["phase_deg"])

        def sine(i0, i1, t, need_rate):
            x = w * t + ph
            return amp * (np.sin(x) - math.sin(ph)), (amp * w * np.cos(x)) if need_rate else None
        return sine
    if kind == "sector_scan":
        t, r = _sector_scan_knots(s["scan_rate_deg_s"], s["sector_deg"], s["accel_deg_s2"])
        return _PiecewiseLinearRate(t, r, period=t[-1])
    if kind == "turntable":
        t, r = _turntable_knots(s["static_s"], glob["turntable_rates_deg_s"], s["turntable_step_s"],
                                s["accel_deg_s2"])
        return _PiecewiseLinearRate(t, r)
    if s["user_kind"] == "rate_deg_s":
        return _UserRate(s["user"], glob["fs"])
    return _UserAngle(s["user"], glob["fs"])


# --------------------------------------------------------------------------------------------------
# Dither: drive noise injection and the resonator


class _DriveNoise:
    """Drive level (1 = nominal) held for random times: ``1 + level * U(-1, 1)`` for U(lo, hi) s."""

    def __init__(self, seed, axis, level, hold_s):
        self.seed, self.axis, self.level, self.hold_s = seed, axis, level, hold_s
        self.batch = 0
        self.ends = np.empty(0)
        self.levels = np.empty(0)

    def _extend(self):
        g = _generator(self.seed, self.axis, _STREAM_DRIVE, self.batch)
        self.batch += 1
        holds = g.uniform(self.hold_s[0], self.hold_s[1], _SEGMENT_BATCH)
        levels = 1.0 + self.level * g.uniform(-1.0, 1.0, _SEGMENT_BATCH)
        last = self.ends[-1] if self.ends.size else 0.0
        ends = np.cumsum(np.concatenate([[last], holds]))[1:]
        self.ends = np.concatenate([self.ends, ends])
        self.levels = np.concatenate([self.levels, levels])

    def __call__(self, t):
        while not self.ends.size or self.ends[-1] <= t[-1]:
            self._extend()
        j = np.searchsorted(self.ends, t, side="right")
        out = self.levels[j]
        self.ends, self.levels = self.ends[j[-1]:], self.levels[j[-1]:]
        return out


def _oscillator_zoh(wn, q, w_ref, h):
    """Exact discretisation (input held over h) of theta'' + (wn/q) theta' + wn^2 theta = wn^2 u.

    State (theta, theta'/w_ref). Returns the transition matrix and the input vector.
    """
    sigma = 0.5 * wn / q
    wd = wn * math.sqrt(1.0 - 0.25 / (q * q))
    e, c, s = math.exp(-sigma * h), math.cos(wd * h), math.sin(wd * h)
    phi = e * np.array([[c + sigma / wd * s, s / wd * w_ref],
                        [-wn * wn / wd * s / w_ref, c - sigma / wd * s]])
    # a held input u moves the equilibrium to (u, 0): s' - (u, 0) = phi (s - (u, 0))
    gam = np.array([1.0 - phi[0, 0], -phi[1, 0]])
    return phi, gam


class _Resonator:
    """Dither resonator theta'' + (w/Q) theta' + w^2 theta = w^2 u, exact for u held per sample.

    State ``s = (theta, theta' / w_ref)``, pulses. The drive ``u = level * u_nom * cos(phase(t))``
    follows the (drifting) dither frequency; ``u_nom`` and the natural frequency are refreshed per
    block of ``block_len`` samples (4096, fewer when the frequency drifts fast). Within a block,
    the two state components are two ``lfilter`` calls whose delay lines are carried from chunk to
    chunk.
    """

    def __init__(self, s, glob):
        self.fs, self.h = glob["fs"], 1.0 / glob["fs"]
        self.amp, self.q = s["dither_pulses"], s["q_factor"]
        self.f0, self.drift = s["dither_hz"], s["dither_drift_hz"] / glob["seconds"]
        self.therm, self.period = s["dither_thermal_hz"], s["dither_thermal_period_s"]
        self.w_ref = 2 * math.pi * self.f0
        # refresh often enough that the frequency moves < 1 % of the half bandwidth per block
        sweep = abs(self.drift) + 2 * math.pi * self.therm / self.period  # Hz/s, at most
        self.block_len = _BLOCK
        if sweep > 0:
            fit = self.fs * (0.5 * self.f0 / self.q) / (100 * sweep)
            self.block_len = 1 << int(min(max(math.floor(math.log2(max(fit, 1.0))), 5), 12))
        self.phi0 = 0.0
        self.block = -1
        c = self._coefs(0)
        z = np.exp(1j * 2 * math.pi * self.f0 * self.h)
        gain = linalg.solve(z * np.eye(2) - c["phi"], c["gam"].astype(complex))
        want = math.radians(s["dither_phase_deg"])
        self.phi0 = want - float(np.angle(gain[0]))
        self.state = np.real(gain * (self.amp / abs(gain[0])) * np.exp(1j * self.phi0))

    def freq(self, t):
        """Dither frequency at times t, Hz."""
        return self.f0 + self.drift * t + self.therm * np.sin(2 * math.pi * t / self.period)

    def phase(self, t):
        """Drive phase at times t, rad (the integral of 2 pi freq)."""
        return (2 * math.pi * t * (self.f0 + 0.5 * self.drift * t)
                + self.therm * self.period * (1 - np.cos(2 * math.pi * t / self.period)) + self.phi0)

    def _coefs(self, block):
        t_mid = (block + 0.5) * self.block_len * self.h
        wn = 2 * math.pi * float(self.freq(t_mid))
        if self.block >= 0 and wn == self.c["wn"]:
            return self.c
        phi, gam = _oscillator_zoh(wn, self.q, self.w_ref, self.h)
        a = np.array([1.0, -np.trace(phi), np.linalg.det(phi)])
        pg = phi @ gam
        b = [np.array([0.0, gam[i], pg[i] + a[1] * gam[i]]) for i in range(2)]
        z = np.exp(1j * wn * self.h)
        gain = abs(linalg.solve(z * np.eye(2) - phi, gam.astype(complex))[0])
        return dict(phi=phi, gam=gam, a=a, b=b, u_nom=self.amp / gain, wn=wn)

    def __call__(self, i0, i1, level):
        """Resonator state (theta, theta'/w_ref) for samples i0..i1-1, pulses."""
        x = np.empty((2, i1 - i0))
        j0 = i0
        while j0 < i1:
            block = j0 // self.block_len
            j1 = min(i1, (block + 1) * self.block_len)
            if block != self.block:  # new coefficients; delay lines from the physical state
                self.block, self.c = block, self._coefs(block)
                ps = self.c["phi"] @ self.state
                self.zi = [np.array([self.state[i], ps[i] + self.c["a"][1] * self.state[i]])
                           for i in range(2)]
            u = self.c["u_nom"] * np.cos(self.phase(np.arange(j0, j1) * self.h))
            if level is not None:
                u *= level[j0 - i0:j1 - i0]
            for i in range(2):
                x[i, j0 - i0:j1 - i0], self.zi[i] = signal.lfilter(self.c["b"][i], self.c["a"], u,
                                                                   zi=self.zi[i])
            self.state = self.c["phi"] @ x[:, j1 - i0 - 1] + self.c["gam"] * u[-1]
            j0 = j1
        return x


# --------------------------------------------------------------------------------------------------
# One axis: everything but the coupling between axes


class _Axis:
    def __init__(self, s, glob):
        self.s, self.fs = s, glob["fs"]
        self.seed, self.index = glob["seed"], s["axis"]
        pulses_per_deg = 3600.0 / glob["pulse_arcsec"]
        self.body_gain = pulses_per_deg * s["axis_scale"] * (1.0 + 1e-6 * s["scale_factor_ppm"])
        self.bias = s["bias_deg_h"] / glob["pulse_arcsec"]  # pulses/s
        self.arw_step = 60.0 * s["arw_deg_rth"] / glob["pulse_arcsec"] / math.sqrt(self.fs)  # pulses
        self.motion = _make_motion(glob["motion"], s, glob)
        self.faults = glob["faults"]
        self.resonator = _Resonator(s, glob) if s["dither_pulses"] > 0 else None
        self.drive = (_DriveNoise(self.seed, self.index, s["noise_injection"],
                                  [x / 1000.0 for x in glob["noise_hold_ms"]])
                      if self.resonator is not None and s["noise_injection"] > 0 else None)
        h3, h5 = s["harmonic3"], s["harmonic5"]
        self.harmonics = [(k, hk, math.radians(ph)) for k, hk, ph in
                          ((3, h3, s["harmonic3_phase_deg"]), (5, h5, s["harmonic5_phase_deg"]))
                          if hk > 0]
        self.lockin = s["lockin_deg_s"] * pulses_per_deg  # pulses/s
        self.lockin_model = glob["lockin_model"]
        self.beta = math.radians(s["lockin_phase_deg"])
        self.walk = 0.0
        self.rng_block, self.rng_cache = -1, None
        self.lock_err = 0.0
        self.prev = None  # (angle, rate) of the last sample of the previous chunk

    def _normals(self, i0, i1):
        out = np.empty(i1 - i0)
        for block in range(i0 // _RNG_BLOCK, (i1 - 1) // _RNG_BLOCK + 1):
            if block != self.rng_block:
                g = _generator(self.seed, self.index, _STREAM_ARW, block)
                self.rng_block, self.rng_cache = block, g.standard_normal(_RNG_BLOCK)
            lo, hi = max(i0, block * _RNG_BLOCK), min(i1, (block + 1) * _RNG_BLOCK)
            out[lo - i0:hi - i0] = self.rng_cache[lo - block * _RNG_BLOCK:hi - block * _RNG_BLOCK]
        return out

    def truth(self, i0, i1, t, need_rate):
        """Relative truth (without counter_start) and, for lock-in, the body + bias rate (pulses/s)."""
        angle, rate = self.motion(i0, i1, t, need_rate)
        shock, shock_rate = self.faults.shock_deg(t, need_rate)
        if shock is not None:  # a shock is body motion on top of the profile
            angle = angle + shock
            rate = rate + shock_rate if need_rate else None
        rel = self.s["counter_phase_pulses"] + self.body_gain * angle + self.bias * t
        vib, vib_rate = self.faults.vibration_pulses(t, need_rate)
        if vib is not None:
            rel = rel + vib
        if self.arw_step > 0:
            steps = self.arw_step * self._normals(i0, i1)
            if i0 == 0:
                steps[0] = 0.0  # the walk starts at 0
            walk = np.cumsum(np.concatenate([[self.walk], steps]))[1:]
            self.walk = float(walk[-1])
            rel = rel + walk
        if not need_rate:
            return rel, None
        body_rate = self.body_gain * rate + self.bias
        return rel, body_rate + vib_rate if vib is not None else body_rate

    def dither(self, i0, i1, t, need_rate):
        """This gyro's own dither angle (pulses) and, for lock-in, its rate (pulses/s)."""
        if self.resonator is None:
            return np.zeros_like(t), np.zeros_like(t) if need_rate else None
        res = self.resonator
        level = self.drive(t) if self.drive is not None else None
        x = res(i0, i1, level)
        d = x[0]
        rate = res.w_ref * x[1] if need_rate else None
        if self.harmonics:
            w = 2 * math.pi * res.freq(t)
            quad = x[1] * (res.w_ref / w)  # theta' / w = -A sin(psi)
            amp, psi = np.hypot(x[0], quad), np.arctan2(-quad, x[0])
            d = d.copy()
            for k, hk, ph in self.harmonics:
                d += hk * amp * np.cos(k * psi + ph)
                if need_rate:
                    rate = rate - k * w * hk * amp * np.sin(k * psi + ph)
        return d, rate

    def lock_error(self, i0, angle, rate):
        """Lock-in error (pulses) at each sample of the chunk, given the total angle and rate."""
        if self.prev is None:
            a_all, r_all, shift = angle, rate, 0
        else:
            a_all = np.concatenate([[self.prev[0]], angle])
            r_all = np.concatenate([[self.prev[1]], rate])
            shift = 1
        self.prev = (float(angle[-1]), float(rate[-1]))
        if self.lockin_model == "deadzone":
            step = np.diff(a_all)
            band = self.lockin / self.fs
            beat = np.sign(step) * np.sqrt(np.maximum(step * step - band * band, 0.0))
            err = np.cumsum(np.concatenate([[self.lock_err], beat - step]))
            out = err[1:] if shift else err
            self.lock_err = float(out[-1])
            return out
        # adler: a phase kick at each zero crossing of the rate
        ra, rb = r_all[:-1], r_all[1:]
        cross = np.flatnonzero((ra < 0) != (rb < 0))
        if cross.size == 0:
            return np.full(len(angle), self.lock_err)
        h = 1.0 / self.fs
        ta, tb, ra, rb = a_all[cross], a_all[cross + 1], ra[cross], rb[cross]
        # cubic Hermite angle between the samples; its rate is the quadratic c2 s^2 + c1 s + c0 (x h)
        c2 = 6 * (ta - tb) + 3 * h * (ra + rb)
        c1 = -6 * (ta - tb) - h * (4 * ra + 2 * rb)
        c0 = h * ra
        lo, hi = np.zeros(cross.size), np.ones(cross.size)
        neg0 = c0 < 0
        for _ in range(48):  # bisection on the sign change
            mid = 0.5 * (lo + hi)
            below = ((c2 * mid + c1) * mid + c0 < 0) == neg0
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        sc = 0.5 * (lo + hi)
        s2, s3 = sc * sc, sc * sc * sc
        angle_c = ((2 * s3 - 3 * s2 + 1) * ta + (s3 - 2 * s2 + sc) * h * ra + (-2 * s3 + 3 * s2) * tb
                   + (s3 - s2) * h * rb)
        acc = (2 * c2 * sc + c1) / (h * h)
        mag = np.where(acc != 0, -2.0 * self.lockin / np.sqrt(np.abs(acc) + (acc == 0)), 0.0)
        quarter = np.where(acc > 0, 0.25 * math.pi, -0.25 * math.pi)
        err = np.empty(cross.size)
        k = self.lock_err
        half_pi, beta = 0.5 * math.pi, self.beta
        for j, (ac, m, qt) in enumerate(zip(angle_c.tolist(), mag.tolist(), quarter.tolist())):
            k += m * math.sin(half_pi * (ac + k) + beta + qt)
            err[j] = k
        first = cross + 1 - shift  # the first sample after each crossing, index into the chunk
        idx = np.searchsorted(first, np.arange(len(angle)), side="right") - 1
        out = np.where(idx >= 0, err[np.maximum(idx, 0)], self.lock_err)
        self.lock_err = float(err[-1])
        return out


# --------------------------------------------------------------------------------------------------
# The simulator


def simulate(scenario: str = "static", seconds: float = 2.0, fs: float = 4000.0, seed: int = 0, *,
             _chunk_samples: int = _CHUNK, **overrides) -> Record:
    """Simulate the counter output of one or more dithered ring laser gyros, with ground truth.

    Parameters
    ----------
    scenario : str
        A named set of overrides (see :func:`list_scenarios`); ``"static"`` is the plain defaults.
    seconds : float
        Record length, s; the record has ``round(seconds * fs)`` samples.
    fs : float
        Sample rate, Hz.
    seed : int
        Seed of every random draw (``numpy.random.PCG64``): the same seed gives the same record bit
        for bit.
    **overrides
        Any model parameter, overriding the scenario's and the defaults (names carry their units;
        parameters marked *per axis* take one value, or a list of one value per axis):

        <<PARAMETERS>>

    Returns
    -------
    Record
        ``counts`` (int64, wrapped to ``counter_bits``), ``truth`` and ``dither`` (float64, pulses),
        ``fs`` (Hz), ``counter_bits`` and ``params``; shape ``(n,)`` for one axis, ``(n, axes)``.

    Raises
    ------
    rlgdemod.errors.InputError
        Unknown scenario or parameter (the message lists the valid ones), or a value out of range
        (a dither at or above fs/2, a ramp that does not fit its turntable step, a user array of the
        wrong length, ...).

    Examples
    --------
    >>> import numpy as np
    >>> from rlgdemod.sim.simulator import simulate
    >>> rec = simulate("radar_scan", seconds=0.5, seed=1)
    >>> rec.counts.shape, rec.counts.dtype, rec.fs
    ((2000,), dtype('int64'), 4000.0)
    >>> total = rec.truth + rec.dither  # the counter shows the whole pulses of this
    >>> bool(np.all((rec.counts <= total + 0.5) & (total + 0.5 < rec.counts + 1)))
    True
    >>> round(rec.params["dither_hz"]), rec.params["units"]["arw_deg_rth"]
    (343, 'deg/sqrt(h)')
    >>> three = simulate("three_axes", seconds=0.25, counter_bits=16, counter_start=32767)
    >>> three.counts.shape, int(three.counts.max()) < 2**15
    ((1000, 3), True)
    """
    chunk = _integer("_chunk_samples", _chunk_samples, 1, 1 << 30)
    glob, settings, params = _resolve(scenario, seconds, fs, seed, overrides)
    n, axes, fs = glob["n"], glob["axes"], glob["fs"]
    gyros = [_Axis(s, glob) for s in settings]
    need_rate = any(g.lockin > 0 for g in gyros)
    counts = np.empty((n, axes), dtype=np.int64)
    truth = np.empty((n, axes))
    dither = np.empty((n, axes))
    bits = glob["counter_bits"]
    plan = glob["faults"]
    slip_offset = np.zeros((n, axes), dtype=np.int64) if any(plan.slip_samples) else None
    for i0 in range(0, n, chunk):
        i1 = min(n, i0 + chunk)
        t = np.arange(i0, i1) / fs
        own = [g.dither(i0, i1, t, need_rate) for g in gyros]
        for a, g in enumerate(gyros):
            d, dr = own[a]
            for b in range(axes):  # coupling, summed in a fixed order (no BLAS)
                cab = g.s["coupling_row"][b]
                if cab != 0.0 and gyros[b].resonator is not None:
                    d = d + cab * own[b][0]
                    if need_rate:
                        dr = dr + cab * own[b][1]
            rel, body_rate = g.truth(i0, i1, t, need_rate)
            total = rel + d
            if g.lockin > 0:
                total = total + g.lock_error(i0, total, body_rate + dr)
            start = g.s["counter_start"]
            c = np.floor(total + 0.5).astype(np.int64) + start
            truth[i0:i1, a] = rel + start
            if plan.any_counter_fault:  # the counter's faults: its count, not the angle, is wrong
                read, slip = plan.counter_faults(a, i0, i1)
                c = c + read + slip
                if slip_offset is not None:  # the counter measures it from the slip on (sim.faults)
                    truth[i0:i1, a] += slip
                    slip_offset[i0:i1, a] = slip
            counts[i0:i1, a] = wrap_counts(c, bits) if bits < 64 else c
            dither[i0:i1, a] = d
    kept = plan.kept()
    numbers = None
    if kept is not None:  # the logger's drops: the kept samples and their sample numbers
        counts, truth, dither = counts[kept], truth[kept], dither[kept]
        slip_offset = None if slip_offset is None else slip_offset[kept]
        numbers = kept.astype(np.int64)
    if axes == 1:
        counts, truth, dither = counts[:, 0], truth[:, 0], dither[:, 0]
        slip_offset = None if slip_offset is None else slip_offset[:, 0]
    return Record(counts=counts, truth=truth, fs=fs, params=params, counter_bits=bits, dither=dither,
                  slip_offset=slip_offset, sample_numbers=numbers)


def _parameter_doc() -> str:
    lines = []
    for name, (default, unit, per_axis, meaning) in PARAMETERS.items():
        unit_txt = f", {unit}" if unit and unit != "1" else ""
        axis_txt = ", per axis" if per_axis else ""
        lines.append(f"* ``{name}`` (default ``{default!r}``{unit_txt}{axis_txt}): {meaning}.")
    return "\n        ".join(lines)


if simulate.__doc__:
    simulate.__doc__ = simulate.__doc__.replace("<<PARAMETERS>>", _parameter_doc())
