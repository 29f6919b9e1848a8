"""What Fig. 3 and the Allan figure need to say what they show: kalman-iq's dither phasor as the
dither's envelope and phase (not its two components, which turn at the dither frequency and fill a
plot with colour), and whether a record turns (then its outputs' Allan deviation is the motion, and
no angle random walk can be read from it).

Examples
--------
>>> import numpy as np
>>> k = np.arange(8000)
>>> p = 400 * np.exp(1j * (2 * np.pi * 343.5 * k / 4000 + 0.3))    # 0.5 Hz above 343 Hz
>>> d = phasor_envelope_phase(np.column_stack([p.real, p.imag]), 4000.0, 343.0, settle=400)
>>> round(d["envelope_final_pulses"], 3), round(d["frequency_offset_hz"], 3)
(400.0, 0.5)
>>> rate_spread_deg_per_h(np.arange(40000) * 10.0, 4000.0, 40, 0.466)   # a constant rate
(0.0, 18640.0)
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["phasor_envelope_phase", "rate_spread_deg_per_h", "STATIC_RATE_STD_DEG_PER_H"]

#: A record is static when the standard deviation of its 1 s mean rates (from the FIR angle) is
#: below this, deg/h (rlgdemod batch's rule): a turntable moves by deg/s (3600 deg/h), a gyro at
#: rest shows its noise (navigation grade: 0.3 deg/h at 1 s) and the Earth's 15 deg/h constant.
STATIC_RATE_STD_DEG_PER_H = 10.0


def phasor_envelope_phase(gains: np.ndarray, fs: float, dither_hz: float | None,
                          settle: int) -> dict:
    """kalman-iq's dither phasor ``(phasor_i, phasor_q)`` (n, 2), pulses, as the dither's
    envelope ``|phasor|`` (pulses) and its phase against a carrier at ``dither_hz`` (degrees,
    unwrapped, its settled median removed: a slope is a frequency offset). ``frequency_offset_hz``
    is that slope fitted over the settled samples; None without ``dither_hz``."""
    g = np.asarray(gains, dtype=np.float64)
    envelope = np.hypot(g[:, 0], g[:, 1])
    angle = np.unwrap(np.arctan2(g[:, 1], g[:, 0]))
    n = angle.size
    phase_deg = None
    offset = None
    if dither_hz is not None and n:
        carrier = 2.0 * np.pi * float(dither_hz) * np.arange(n) / fs
        # the carrier taken off before unwrapping: what is left turns slowly, unwrap follows it
        residual = np.unwrap(np.angle(np.exp(1j * (angle - carrier))))
        ok = np.isfinite(residual)
        s0 = min(settle, n - 1)
        if ok[s0:].sum() > 1:
            t = np.arange(n) / fs
            slope = np.polyfit(t[s0:][ok[s0:]], residual[s0:][ok[s0:]], 1)[0]
            offset = float(slope / (2 * np.pi))
            residual = residual - np.median(residual[s0:][ok[s0:]])
        phase_deg = np.degrees(residual)
    finite = np.flatnonzero(np.isfinite(envelope))
    last = float(envelope[finite[-1]]) if finite.size else math.nan
    return {"envelope_pulses": envelope, "phase_deg": phase_deg,
            "envelope_final_pulses": last, "frequency_offset_hz": offset,
            "carrier_hz": None if dither_hz is None else float(dither_hz)}


def rate_spread_deg_per_h(fir: np.ndarray, fs: float, delay: int,
                          pulse_arcsec: float) -> tuple[float | None, float | None]:
    """Standard deviation and mean of the 1 s mean rates, deg/h (= arcsec/s), from the FIR angle
    settled (from 4 delays on); (None, None) with fewer than three whole seconds."""
    step = int(round(fs))
    a = np.asarray(fir[4 * delay::step], dtype=np.float64)
    if a.size < 4:
        return None, None
    rates = np.diff(a) * pulse_arcsec * fs / step
    return float(np.std(rates)), float(np.mean(rates))
