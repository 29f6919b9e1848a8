"""Body motion profiles of the simulator: angle (deg) and rate (deg/s) at absolute sample indices,
integrated analytically, so the body angle is exact at every sample.

:func:`make_motion` gives the profile of one axis (``static``, ``rate``, ``sine``, ``sector_scan``,
``turntable``, ``user``: :data:`MOTIONS`), a callable ``(i0, i1, t, need_rate) -> (angle, rate)``;
:mod:`rlgdemod.sim.simulator` documents each one.
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.errors import InputError

MOTIONS = ("static", "rate", "sine", "sector_scan", "turntable", "user")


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


def turntable_knots(static_s, rates, step_s, accel):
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


def make_motion(kind, s, glob):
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
        t, r = turntable_knots(s["static_s"], glob["turntable_rates_deg_s"], s["turntable_step_s"],
                                s["accel_deg_s2"])
        return _PiecewiseLinearRate(t, r)
    if s["user_kind"] == "rate_deg_s":
        return _UserRate(s["user"], glob["fs"])
    return _UserAngle(s["user"], glob["fs"])

