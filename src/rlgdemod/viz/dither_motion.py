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

__all__ = ["phasor_envelope_phase"]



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
