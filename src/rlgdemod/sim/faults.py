"""Field faults of the simulator: counter read errors, slips, dropped samples, shocks, vibration.

Private to :mod:`rlgdemod.sim.simulator`, which documents the physics in its module docstring. This
module resolves the fault parameters of ``_scenarios.PARAMETERS`` into a :class:`FaultPlan` (every
random draw made here, from the seed, so the record and its ``params`` agree), and the plan applies
them: shocks and vibration are body motion (they move the truth), read errors and slips are counter
faults (they move the counts; a slip also the truth, see below), dropped samples remove samples from
the record and leave the logger's sample numbers.

What a demodulator should output after a slip: the counter has gained (or lost) N pulses and keeps
them. Nothing in the counts can tell that offset from the angle it measures once it has stayed, so
the angle an ideal demodulator outputs, the record's ``truth``, carries it from the slip on (as it
carries the gyro's bias and random walk, which are not body motion either); ``Record.slip_offset``
holds it, and ``truth - slip_offset`` is the angle without the slips.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Integral, Real

import numpy as np

from rlgdemod.errors import InputError

_SHOCK_SHAPES = ("half_sine", "ramp")

#: The stream keys of the fault draws (beside simulate's 0, 1, 2 per axis).
_STREAM_FAULT_AXIS, _STREAM_FAULT_GLOBAL = 3, 4
_GLOBAL_KEY = 1 << 20  # spawn key of the record-wide draws (not an axis index)
_KIND_ORDER, _KIND_READ, _KIND_SLIP, _KIND_DROP, _KIND_SHOCK, _KIND_VIB = range(6)

#: Drawn events lie in [faults_after_s, seconds - _TAIL_S], one per equal slot, each in the middle
#: half of its slot: any two are then at least half a slot apart.
_TAIL_S = 0.1
#: Each drawn event needs this much time of its own after it (a shock: its length plus this), s.
_SETTLE_S = 0.05
#: Tones that make up band-limited vibration noise.
_BAND_TONES = 64


def _generator(seed: int, *key: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=key)))


def _count(name, v, hi=10_000):
    if isinstance(v, Real) and not isinstance(v, (bool, np.bool_)) and not isinstance(v, Integral):
        if math.isfinite(v) and float(v).is_integer():
            v = int(v)
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, Integral) or not 0 <= int(v) <= hi:
        raise InputError(f"{name} must be a whole number from 0 to {hi}, got {v!r}")
    return int(v)


def _number(name, v, lo=None, lo_open=False):
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, Real) or not math.isfinite(v):
        raise InputError(f"{name} must be a finite number, got {v!r}")
    v = float(v)
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise InputError(f"{name} must be {'>' if lo_open else '>='} {lo:g}, got {v:g}")
    return v


def _range(name, v, lo, integer=False):
    """A [low, high] pair with lo <= low <= high."""
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise InputError(f"{name} must be [low, high], got {v!r}")
    a, b = (_number(f"{name}[{i}]", x) for i, x in enumerate(v))
    if integer and not (a.is_integer() and b.is_integer()):
        raise InputError(f"{name} must be whole numbers, got {v!r}")
    if not lo <= a <= b:
        raise InputError(f"{name} must be [low, high] with {lo:g} <= low <= high, got {v!r}")
    return [int(a), int(b)] if integer else [a, b]


def _list(name, v, *, integer):
    """An explicit list of numbers (None: draw them)."""
    if v is None:
        return None
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if not isinstance(v, (list, tuple)):
        raise InputError(f"{name} must be a list of numbers (or None to draw them), got {v!r}")
    out = []
    for i, x in enumerate(v):
        x = _number(f"{name}[{i}]", x)
        if integer:
            if not x.is_integer():
                raise InputError(f"{name}[{i}] must be a whole number, got {x!r}")
            x = int(x)
        out.append(x)
    return out


@dataclass
class FaultPlan:
    """Every fault of one record, resolved (random draws made).

    Sample indices are those of the whole record, before any sample is dropped.
    """

    n: int
    fs: float
    axes: int
    read_samples: list = field(default_factory=list)   # per axis: list of int
    read_values: list = field(default_factory=list)    # per axis: list of int, pulses
    slip_samples: list = field(default_factory=list)   # per axis
    slip_values: list = field(default_factory=list)    # per axis, pulses
    drop_samples: list = field(default_factory=list)   # first missing sample of each gap
    drop_lengths: list = field(default_factory=list)   # samples
    shock_at_s: list = field(default_factory=list)     # start of each shock, s
    shock_rate_deg_s: float = 0.0
    shock_rise_s: float = 0.005
    shock_hold_s: float = 0.0
    shock_shape: str = "half_sine"
    vib_freqs_hz: np.ndarray = field(default_factory=lambda: np.empty(0))
    vib_amps: np.ndarray = field(default_factory=lambda: np.empty(0))    # pulses, per tone
    vib_phases: np.ndarray = field(default_factory=lambda: np.empty(0))  # rad, per tone

    @property
    def any_counter_fault(self) -> bool:
        return any(self.read_samples) or any(self.slip_samples)

    # -- body motion ---------------------------------------------------------------------------

    def _edge(self, u):
        """Fraction of the peak rate u s into a rising edge, and its integral (s)."""
        r = self.shock_rise_s
        u = np.clip(u, 0.0, r)
        if self.shock_shape == "ramp":
            return u / r, u * u / (2 * r)
        x = math.pi * u / r
        return 0.5 * (1 - np.cos(x)), 0.5 * (u - r / math.pi * np.sin(x))

    def shock_deg(self, t, need_rate):
        """Angle (deg) and rate (deg/s) of the shocks at times t (s); None, None without shocks."""
        if not self.shock_at_s:
            return None, None
        rate_pk, r, h = self.shock_rate_deg_s, self.shock_rise_s, self.shock_hold_s
        angle = np.zeros_like(t)
        rate = np.zeros_like(t) if need_rate else None
        for ts in self.shock_at_s:
            tau = t - ts
            if not np.any(tau > 0):
                continue
            f_up, F_up = self._edge(tau)
            u = tau - r - h
            f_dn, F_dn = self._edge(u)
            hold = np.clip(tau - r, 0.0, h)
            down = np.clip(u, 0.0, r)
            # rise, hold at the peak, fall: the fall is the rise mirrored (rate 1 - edge)
            angle += rate_pk * (F_up + hold + down - F_dn)
            if need_rate:
                rate += rate_pk * (f_up - f_dn)
        return angle, rate

    def vibration_pulses(self, t, need_rate):
        """Vibration angle (pulses) and rate (pulses/s) at times t; None, None without it.

        Each tone is ``a (sin(w t + phase) - sin(phase))``: it starts at angle 0 like every motion.
        """
        if self.vib_freqs_hz.size == 0:
            return None, None
        angle = np.zeros_like(t)
        rate = np.zeros_like(t) if need_rate else None
        for f, a, ph in zip(self.vib_freqs_hz.tolist(), self.vib_amps.tolist(),
                            self.vib_phases.tolist()):
            w = 2 * math.pi * f
            angle += a * (np.sin(w * t + ph) - math.sin(ph))
            if need_rate:
                rate += a * w * np.cos(w * t + ph)
        return angle, rate

    # -- counter faults and drops --------------------------------------------------------------

    def counter_faults(self, axis, i0, i1):
        """(read error, slip offset) added to the counts of samples i0..i1-1 (int64, pulses)."""
        read = np.zeros(i1 - i0, dtype=np.int64)
        for k, v in zip(self.read_samples[axis], self.read_values[axis]):
            if i0 <= k < i1:
                read[k - i0] += v
        slip = np.zeros(i1 - i0, dtype=np.int64)
        for k, v in zip(self.slip_samples[axis], self.slip_values[axis]):
            if k < i1:
                slip[max(k - i0, 0):] += v
        return read, slip

    def kept(self):
        """Indices of the samples the logger kept (None: all of them)."""
        if not self.drop_samples:
            return None
        keep = np.ones(self.n, dtype=bool)
        for k, length in zip(self.drop_samples, self.drop_lengths):
            keep[k:k + length] = False
        return np.flatnonzero(keep)


def _draw_slots(count, t0, t1, need_s, g):
    """`count` event times in [t0, t1], one per equal slot, each in the middle half of its slot."""
    if count == 0:
        return np.empty(0)
    width = (t1 - t0) / count
    if width / 2 < need_s:
        raise InputError(f"{count} drawn faults do not fit between faults_after_s={t0:g} s and "
                         f"{t1:g} s ({need_s * 1e3:.0f} ms each): fewer faults, or a longer record")
    return t0 + width * (np.arange(count) + 0.25 + 0.5 * g.uniform(0.0, 1.0, count))


def plan_faults(p: dict, *, n: int, fs: float, seconds: float, seed: int, axes: int):
    """Validate the fault parameters of ``p`` and draw what is to be drawn.

    Returns the :class:`FaultPlan` and the resolved parameters (JSON-serialisable, for
    ``Record.params``).
    """
    plan = FaultPlan(n=n, fs=fs, axes=axes)
    n_read = _count("read_errors", p["read_errors"])
    read_range = _range("read_error_pulses", p["read_error_pulses"], 1.0)
    n_slip = _count("slips", p["slips"])
    slip_range = _range("slip_pulses", p["slip_pulses"], 1.0, integer=True)
    n_drop = _count("drops", p["drops"])
    drop_range = _range("drop_length_samples", p["drop_length_samples"], 1.0, integer=True)
    n_shock = _count("shocks", p["shocks"])
    after = _number("faults_after_s", p["faults_after_s"], lo=0.0)
    plan.shock_rate_deg_s = _number("shock_rate_deg_s", p["shock_rate_deg_s"])
    plan.shock_rise_s = _number("shock_rise_ms", p["shock_rise_ms"], lo=0.0, lo_open=True) / 1e3
    plan.shock_hold_s = _number("shock_hold_ms", p["shock_hold_ms"], lo=0.0) / 1e3
    plan.shock_shape = p["shock_shape"]
    if plan.shock_shape not in _SHOCK_SHAPES:
        raise InputError(f"shock_shape must be one of {', '.join(_SHOCK_SHAPES)}; got "
                         f"{plan.shock_shape!r}")

    explicit = {name: _list(name, p[name], integer=name != "shock_at_s") for name in
                ("read_error_samples", "read_error_values", "slip_samples", "slip_values",
                 "drop_samples", "drop_lengths")}
    explicit["shock_at_s"] = _list("shock_at_s", p["shock_at_s"], integer=False)
    for what, pair in (("read error", ("read_error_samples", "read_error_values")),
                       ("slip", ("slip_samples", "slip_values")),
                       ("drop", ("drop_samples", "drop_lengths"))):
        a, b = (explicit[x] for x in pair)
        if (a is None) != (b is None) or (a is not None and len(a) != len(b)):
            raise InputError(f"{pair[0]} and {pair[1]} go together: give both, with one value each "
                             f"per {what} (or neither, to draw {what}s from the seed)")
        if a is not None:
            for i, k in enumerate(a):
                if not 0 <= k < n:
                    raise InputError(f"{pair[0]}[{i}] = {k} is outside the record (0 to {n - 1})")
    for i, v in enumerate(explicit["read_error_values"] or []):
        if v == 0:
            raise InputError(f"read_error_values[{i}] is 0: a read error must change the count")
    for i, (k, length) in enumerate(zip(explicit["drop_samples"] or [],
                                        explicit["drop_lengths"] or [])):
        if length < 1 or k < 1 or k + length > n - 1:
            raise InputError(f"drop {i} (samples {k} to {k + length - 1}) must leave the record's "
                             f"first and last samples, and be at least 1 sample long")

    # the drawn events: one slot each, in an order drawn from the seed
    events = []
    if explicit["drop_samples"] is None:
        events += [("drop", None)] * n_drop
    if explicit["shock_at_s"] is None:
        events += [("shock", None)] * n_shock
    for a in range(axes):
        if explicit["read_error_samples"] is None:
            events += [("read", a)] * n_read
        if explicit["slip_samples"] is None:
            events += [("slip", a)] * n_slip
    shock_len = 2 * plan.shock_rise_s + plan.shock_hold_s
    if events:
        g_order = _generator(seed, _GLOBAL_KEY, _STREAM_FAULT_GLOBAL, _KIND_ORDER)
        order = g_order.permutation(len(events))
        need = _SETTLE_S + (shock_len if n_shock and explicit["shock_at_s"] is None else 0.0)
        # a record shorter than faults_after_s + the tail: its middle half
        t0, t1 = ((after, seconds - _TAIL_S) if after + _TAIL_S < seconds
                  else (0.25 * seconds, 0.75 * seconds))
        times = _draw_slots(len(events), t0, t1, need, g_order)
        slot_time = {}
        for slot, e in enumerate(order.tolist()):
            slot_time.setdefault(events[e], []).append(float(times[slot]))
        for key in slot_time:
            slot_time[key].sort()
    else:
        slot_time = {}

    def samples_at(times):
        return [min(max(int(round(t * fs)), 1), n - 2) for t in times]

    # read errors and slips, per axis
    for a in range(axes):
        g = _generator(seed, a, _STREAM_FAULT_AXIS, _KIND_READ)
        if explicit["read_error_samples"] is None:
            ks = samples_at(slot_time.get(("read", a), []))
            lo, hi = read_range
            mags = np.exp(g.uniform(math.log(lo), math.log(hi), len(ks)))  # log-uniform
            signs = g.choice([-1, 1], len(ks))
            vals = [int(s * max(round(m), 1)) for s, m in zip(signs.tolist(), mags.tolist())]
        else:
            ks, vals = list(explicit["read_error_samples"]), list(explicit["read_error_values"])
        plan.read_samples.append(ks)
        plan.read_values.append(vals)
        g = _generator(seed, a, _STREAM_FAULT_AXIS, _KIND_SLIP)
        if explicit["slip_samples"] is None:
            ks = samples_at(slot_time.get(("slip", a), []))
            lo, hi = slip_range
            mags = g.integers(lo, hi + 1, len(ks))
            signs = g.choice([-1, 1], len(ks))
            vals = [int(s * m) for s, m in zip(signs.tolist(), mags.tolist())]
        else:
            ks, vals = list(explicit["slip_samples"]), list(explicit["slip_values"])
        plan.slip_samples.append(ks)
        plan.slip_values.append(vals)

    # dropped samples: the logger's, the same for every axis
    if explicit["drop_samples"] is None:
        g = _generator(seed, _GLOBAL_KEY, _STREAM_FAULT_GLOBAL, _KIND_DROP)
        ks = samples_at(slot_time.get(("drop", None), []))
        lo, hi = drop_range
        lengths = g.integers(lo, hi + 1, len(ks)).tolist()
        lengths = [int(min(length, n - 1 - k)) for k, length in zip(ks, lengths)]
    else:
        ks, lengths = list(explicit["drop_samples"]), list(explicit["drop_lengths"])
    plan.drop_samples, plan.drop_lengths = ks, lengths

    # shocks
    plan.shock_at_s = (explicit["shock_at_s"] if explicit["shock_at_s"] is not None
                       else slot_time.get(("shock", None), []))
    if plan.shock_at_s and plan.shock_rate_deg_s == 0:
        plan.shock_at_s = []

    # vibration: tones, or band-limited noise as many tones of random frequency in the band
    vib = _number("vibration_pulses", p["vibration_pulses"], lo=0.0)
    band = p["vibration_band_hz"]
    tones = _list("vibration_hz", p["vibration_hz"], integer=False) or []
    for i, f in enumerate(tones):
        if not 0 < f < fs / 2:
            raise InputError(f"vibration_hz[{i}] = {f:g} Hz must be in (0, fs/2 = {fs / 2:g} Hz)")
    g = _generator(seed, _GLOBAL_KEY, _STREAM_FAULT_GLOBAL, _KIND_VIB)
    if band is not None:
        lo, hi = _range("vibration_band_hz", band, 0.0)
        if not (0 < lo and hi < fs / 2):
            raise InputError(f"vibration_band_hz must lie in (0, fs/2 = {fs / 2:g} Hz), got {band}")
        freqs = g.uniform(lo, hi, _BAND_TONES)
        # equal tones whose total RMS is vib / sqrt(2), the RMS of a sine of amplitude vib
        amps = np.full(_BAND_TONES, vib / math.sqrt(_BAND_TONES))
        band = [lo, hi]
    else:
        freqs = np.asarray(tones, dtype=float)
        amps = np.full(freqs.size, vib)
    phases = g.uniform(0.0, 2 * math.pi, freqs.size)
    if vib > 0:
        plan.vib_freqs_hz, plan.vib_amps, plan.vib_phases = freqs, amps, phases

    one = axes == 1
    params = {
        "read_errors": n_read, "read_error_pulses": read_range,
        "read_error_samples": plan.read_samples[0] if one else plan.read_samples,
        "read_error_values": plan.read_values[0] if one else plan.read_values,
        "slips": n_slip, "slip_pulses": slip_range,
        "slip_samples": plan.slip_samples[0] if one else plan.slip_samples,
        "slip_values": plan.slip_values[0] if one else plan.slip_values,
        "drops": n_drop, "drop_length_samples": drop_range,
        "drop_samples": plan.drop_samples, "drop_lengths": plan.drop_lengths,
        "shocks": n_shock, "shock_at_s": list(plan.shock_at_s),
        "shock_rate_deg_s": plan.shock_rate_deg_s, "shock_rise_ms": plan.shock_rise_s * 1e3,
        "shock_hold_ms": plan.shock_hold_s * 1e3, "shock_shape": plan.shock_shape,
        "vibration_pulses": vib, "vibration_hz": tones, "vibration_band_hz": band,
        "faults_after_s": after,
    }
    return plan, params
