"""The simulator's parameters: merged (defaults, scenario, overrides), checked, expanded per axis.

:func:`resolve` turns what :func:`rlgdemod.sim.simulator.simulate` is given into the per-axis
settings the gyro model runs on and the record's ``params`` (every random draw resolved);
:func:`random_generator` is the keyed random stream every draw of the simulator comes from (seed,
axis, stream, block), so a record is the same bit for bit whatever the chunking. The physics the
parameters describe is documented in :mod:`rlgdemod.sim.simulator`.
"""

from __future__ import annotations

import math
from numbers import Integral, Real

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.sim.faults import plan_faults
from rlgdemod.sim.motion import MOTIONS, turntable_knots
from rlgdemod.sim.scenarios import AXIS_DITHER_HZ, DEFAULTS, PARAMETERS, PER_AXIS, SCENARIOS, UNITS

#: Random stream keys per axis (the fault draws use 3 and 4, :mod:`rlgdemod.sim.faults`).
STREAM_INIT, STREAM_ARW, STREAM_DRIVE = 0, 1, 2
_LOCKIN_MODELS = ("adler", "deadzone")


def random_generator(seed: int, *key: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))


def check_bits(bits) -> int:
    if isinstance(bits, bool) or not isinstance(bits, Integral) or not 2 <= int(bits) <= 64:
        raise InputError(f"counter_bits must be a whole number from 2 to 64, got {bits!r}")
    return int(bits)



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


def check_integer(name, v, lo, hi):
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
    "counter_start": lambda n, v: check_integer(n, v, -(1 << 62), 1 << 62),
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


#: Highest sample rate simulated, Hz: RLG counters are read at 2 to 10 kHz; far above, the
#: resonator's per-sample discretisation becomes singular (fs = 1e20 did).
MAX_FS_HZ = 1e6

#: Most samples in one record: 2^33 is 24 days at 4 kHz, far beyond memory for the arrays anyway.
MAX_SAMPLES = 2 ** 33


def resolve(scenario, seconds, fs, seed, overrides):
    """Merge defaults, scenario and overrides; validate; return (per-axis settings, params, n)."""
    if not isinstance(scenario, str) or scenario not in SCENARIOS:
        raise InputError(f"unknown scenario {scenario!r}; valid scenarios: {', '.join(SCENARIOS)}")
    unknown = [k for k in overrides if k not in PARAMETERS]
    if unknown:
        raise InputError(f"unknown simulate parameter {unknown[0]!r}; valid parameters: "
                         f"{', '.join(PARAMETERS)}")
    seconds = _real("seconds", seconds, lo=0, lo_open=True)
    fs = _real("fs", fs, lo=0, lo_open=True, hi=MAX_FS_HZ)
    seed = check_integer("seed", seed, 0, 2**63 - 1)
    if seconds * fs > MAX_SAMPLES:
        raise InputError(f"seconds * fs gives {seconds * fs:.3g} samples, more than the simulator's "
                         f"{MAX_SAMPLES:.3g} (seconds={seconds:.6g} s at fs={fs:g} Hz)")
    n = int(round(seconds * fs))
    if n < 2:
        raise InputError(f"seconds * fs must give at least 2 samples, got seconds={seconds:g} s at "
                         f"fs={fs:g} Hz")
    p = {**DEFAULTS, **SCENARIOS[scenario][1], **overrides}

    axes = check_integer("axes", p["axes"], 1, 3)
    bits = check_bits(p["counter_bits"])
    pulse_arcsec = _SCALAR_CHECKS["pulse_arcsec"]("pulse_arcsec", p["pulse_arcsec"])
    lockin_model = _choice("lockin_model", p["lockin_model"], _LOCKIN_MODELS)
    hold = _real_list("noise_hold_ms", p["noise_hold_ms"], min_len=2)
    if len(hold) != 2 or not 0 < hold[0] <= hold[1]:
        raise InputError(f"noise_hold_ms must be [low, high] with 0 < low <= high, ms; got {hold}")
    rates_tt = _real_list("turntable_rates_deg_s", p["turntable_rates_deg_s"])

    # body motion: an array makes it a user profile
    rate_is_array = isinstance(p["rate_deg_s"], np.ndarray)
    angle_given = p["angle_deg"] is not None
    motion = _choice("motion", p["motion"], MOTIONS)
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
        g = random_generator(seed, a, STREAM_INIT)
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
            turntable_knots(ax["static_s"][a], rates_tt, ax["turntable_step_s"][a],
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

