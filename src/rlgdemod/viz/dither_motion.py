"""What Fig. 3 and the Allan figure need to say what they show: kalman-iq's dither phasor as the
dither's envelope and phase (not its two components, which turn at the dither frequency and fill a
plot with colour), (whether a record turns is :func:`rlgdemod.metrics.kernels.rate_spread_deg_per_h`'s).

Examples
--------
>>> import numpy as np
>>> k = np.arange(8000)
>>> p = 400 * np.exp(1j * (2 * np.pi * 343.5 * k / 4000 + 0.3))    # 0.5 Hz above 343 Hz
>>> d = phasor_envelope_phase(np.column_stack([p.real, p.imag]), 4000.0, 343.0, settle=400)
>>> round(d["envelope_final_pulses"], 3), round(d["frequency_offset_hz"], 3)
(400.0, 0.5)
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.viz.thinning import Thinner

__all__ = ["phasor_envelope_phase"]



class _Unwrap:
    """``np.unwrap`` of a series fed a block at a time, in order: the same values, bit for bit
    (the last sample and the running sum of the corrections carried from block to block)."""

    def __init__(self):
        self.last, self.total = None, 0.0

    def __call__(self, p: np.ndarray) -> np.ndarray:
        if p.size == 0:
            return p
        first = self.last is None
        ext = p if first else np.concatenate([[self.last], p])
        self.last = float(p[-1])
        dd = np.diff(ext)
        if dd.size == 0:
            return p.copy()
        # np.unwrap's correction, formed only where a step is not below pi (a wrap, or a NaN):
        # elsewhere it is zero, and the modulo is the costly part
        jumps = np.flatnonzero(~(np.abs(dd) < np.pi))
        if jumps.size == 0:  # no step to correct: the running correction only (the same sums)
            out = p.copy()
            (out[1:] if first else out)[...] += self.total
            return out
        step = dd[jumps]
        ddmod = np.mod(step + np.pi, 2 * np.pi) - np.pi
        np.copyto(ddmod, np.pi, where=(ddmod == -np.pi) & (step > 0))
        correct = np.zeros_like(dd)
        correct[jumps] = ddmod - step
        correct[0] += self.total
        cs = np.cumsum(correct)
        self.total = float(cs[-1])
        out = p.copy()
        if first:
            out[1:] += cs
        else:
            out += cs
        return out


class _LineFit:
    """The slope of the least-squares line through points fed a block at a time (block means and
    co-moments merged, Chan et al.: no sums of large squares cancel)."""

    def __init__(self):
        self.n, self.mx, self.my, self.sxx, self.sxy = 0, 0.0, 0.0, 0.0, 0.0

    def add(self, x: np.ndarray, y: np.ndarray) -> None:
        m = x.size
        if m == 0:
            return
        mx, my = float(x.mean()), float(y.mean())
        dx = x - mx
        # einsum, not BLAS: OpenBLAS threads a long dot product, which on a busy machine is a
        # hundred times slower than one core
        sxx, sxy = float(np.einsum("i,i->", dx, dx)), float(np.einsum("i,i->", dx, y - my))
        n = self.n + m
        ex, ey = mx - self.mx, my - self.my
        self.sxx += sxx + ex * ex * self.n * m / n
        self.sxy += sxy + ex * ey * self.n * m / n
        self.mx += ex * m / n
        self.my += ey * m / n
        self.n = n

    def slope(self) -> float:
        return self.sxy / self.sxx


def phasor_envelope_phase(gains, fs: float, dither_hz: float | None, settle: int) -> dict:
    """kalman-iq's dither phasor ``(phasor_i, phasor_q)`` (n, 2: an array, or a Table read a
    block at a time), pulses, as the dither's envelope ``|phasor|`` (pulses) and its phase against
    a carrier at ``dither_hz`` (degrees, unwrapped, its settled median removed: a slope is a
    frequency offset), both thinned for drawing (:mod:`rlgdemod.viz.thinning`), with their times
    ``t_s`` and ``t_phase_s``, s. ``frequency_offset_hz`` is that slope fitted over the settled samples; None without
    ``dither_hz``. The median removed is that of the settled points drawn (of every settled
    sample when the record is short enough to be drawn whole): it only places the curve."""
    n = int(gains.shape[0])
    env_thin, phase_thin = Thinner(n), Thinner(n)
    unwrap_residual, fit = _Unwrap(), _LineFit()
    phased = dither_hz is not None and n > 0
    s0 = min(settle, n - 1)
    last = math.nan
    step = 1 << 16
    for i in range(0, n, step):
        g = np.asarray(gains[i:i + step], dtype=np.float64)
        # sqrt of the sum of squares, not hypot (2.2 times its time): a phasor of pulses cannot
        # overflow a double's square
        envelope = g[:, 0] * g[:, 0]
        envelope += g[:, 1] * g[:, 1]
        np.sqrt(envelope, out=envelope)
        env_thin.add(envelope)
        finite = np.flatnonzero(np.isfinite(envelope))
        if finite.size:
            last = float(envelope[finite[-1]])
        if not phased:
            continue
        k = np.arange(i, i + g.shape[0])
        carrier = 2.0 * np.pi * float(dither_hz) * k / fs
        # the carrier taken off before unwrapping: what is left turns slowly, unwrap follows it;
        # the phasor's angle less the carrier wrapped into [-pi, pi) by a remainder (the angle
        # itself needs no unwrapping first: whole turns are what the wrap takes off)
        residual = np.arctan2(g[:, 1], g[:, 0])
        residual -= carrier
        # wrapped by floor, not np.remainder (3.5 times its time): x - 2 pi floor((x + pi) / 2 pi)
        turns = residual + np.pi
        turns *= 1.0 / (2.0 * np.pi)
        np.floor(turns, out=turns)
        turns *= 2.0 * np.pi
        residual -= turns
        residual = unwrap_residual(residual)
        phase_thin.add(residual)
        if k[0] >= s0 and np.isfinite(residual).all():  # the usual block: every sample
            fit.add(k / fs, residual)
        else:
            keep = (k >= s0) & np.isfinite(residual)
            fit.add(k[keep] / fs, residual[keep])
    i_env, envelope = env_thin.result()
    t_phase = phase_deg = offset = None
    if phased:
        i_phase, residual = phase_thin.result()
        t_phase = i_phase / fs
        if fit.n > 1:
            offset = float(fit.slope() / (2 * np.pi))
            settled = residual[(i_phase >= s0) & np.isfinite(residual)]
            residual = residual - np.median(settled)
        phase_deg = np.degrees(residual)
    return {"t_s": i_env / fs, "t_phase_s": t_phase, "envelope_pulses": envelope,
            "phase_deg": phase_deg,
            "envelope_final_pulses": last, "frequency_offset_hz": offset,
            "carrier_hz": None if dither_hz is None else float(dither_hz)}
