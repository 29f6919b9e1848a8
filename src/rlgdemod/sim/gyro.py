"""One simulated gyro: its dither (drive noise injection, the resonator, harmonics), its truth
(body motion, shocks, vibration, bias, angle random walk) and its lock-in error.

:class:`GyroAxis` computes, chunk by chunk with carried state, everything of one axis but the
coupling between axes, which :func:`rlgdemod.sim.simulator.simulate` sums; the model is documented
in :mod:`rlgdemod.sim.simulator`.
"""

from __future__ import annotations

import math

import numpy as np
from rlgdemod.lazy import lazy_module

from rlgdemod.sim.motion import make_motion
from rlgdemod.sim.parameters import STREAM_ARW, STREAM_DRIVE, random_generator

linalg = lazy_module("scipy.linalg")  # imported at first use (rlgdemod.lazy)
signal = lazy_module("scipy.signal")

_BLOCK = 1 << 12  # resonator coefficients refreshed at least every _BLOCK samples (frequency drift)
_RNG_BLOCK = 1 << 16  # one random generator per this many samples of per-sample noise
_SEGMENT_BATCH = 1024  # drive-noise hold segments drawn per generator


class _DriveNoise:
    """Drive level (1 = nominal) held for random times: ``1 + level * U(-1, 1)`` for U(lo, hi) s."""

    def __init__(self, seed, axis, level, hold_s):
        self.seed, self.axis, self.level, self.hold_s = seed, axis, level, hold_s
        self.batch = 0
        self.ends = np.empty(0)
        self.levels = np.empty(0)

    def _extend(self):
        g = random_generator(self.seed, self.axis, STREAM_DRIVE, self.batch)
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


class GyroAxis:
    """One axis of the simulated gyros, computed chunk by chunk (``truth``, ``dither``,
    ``lock_error``), its state carried from chunk to chunk."""

    def __init__(self, s, glob):
        self.s, self.fs = s, glob["fs"]
        self.seed, self.index = glob["seed"], s["axis"]
        pulses_per_deg = 3600.0 / glob["pulse_arcsec"]
        self.body_gain = pulses_per_deg * s["axis_scale"] * (1.0 + 1e-6 * s["scale_factor_ppm"])
        self.bias = s["bias_deg_h"] / glob["pulse_arcsec"]  # pulses/s
        self.arw_step = 60.0 * s["arw_deg_rth"] / glob["pulse_arcsec"] / math.sqrt(self.fs)  # pulses
        self.motion = make_motion(glob["motion"], s, glob)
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
                g = random_generator(self.seed, self.index, STREAM_ARW, block)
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

