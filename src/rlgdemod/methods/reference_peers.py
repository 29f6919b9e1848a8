"""Plain NumPy references of the peer methods' defining equations, for cross-checking the C core.

Slow and textbook on purpose, as :mod:`rlgdemod.methods.reference`: one Python loop iteration per sample,
full matrices, the equations of docs/methods.md written out. Angles are taken relative to the first
count in float64. :func:`method_reference` runs any registered method (and its zero-latency
combination) the way :func:`rlgdemod.demodulate` does.

Examples
--------
>>> import numpy as np
>>> from rlgdemod.design.filters import design_filters
>>> k = np.arange(600)
>>> counts = np.floor(300 * np.sin(2 * np.pi * 343 * k / 4000) + 0.5 * k).astype(np.int64)
>>> out = method_reference("lms", counts, design_filters(4000.0), fir_combination=True)
>>> sorted(out)
['fir', 'gains', 'stripped', 'zero_lag']
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.methods.registry import DEFAULT_INTEGER_PERIOD, DEFAULT_LMS, DEFAULT_NOTCH, DEFAULT_RLS
from rlgdemod.methods.reference import DEFAULT_KALMAN, bandpass_reference, fir_reference, kalman_reference

__all__ = ["highpass_increment", "lms_reference", "rls_reference", "notch_reference",
           "moving_average_reference", "combine_reference", "method_reference"]


def highpass_increment(x: np.ndarray, pole: float) -> np.ndarray:
    """h(k) = dx(k) - dx(k-1) + R h(k-1), dx(k) = x(k) - x(k-1); x static at 0 before the record.

    ``x`` is the counts relative to their first value (so dx(0) = 0) or a reference (zero before).
    """
    x = np.asarray(x, dtype=np.float64)
    dx = np.diff(x, prepend=0.0)
    h = np.zeros_like(dx)
    prev_dx = prev_h = 0.0
    for k in range(dx.size):
        h[k] = dx[k] - prev_dx + pole * prev_h
        prev_dx, prev_h = dx[k], h[k]
    return h


def _regression(counts, a, pole):
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    a = np.asarray(a, dtype=np.float64)
    h = highpass_increment(zr, pole)
    u = highpass_increment(a, pole)
    x = np.stack([u, np.concatenate([[0.0], u[:-1]])], axis=1)        # [u(k), u(k-1)]
    ref = np.stack([a, np.concatenate([[0.0], a[:-1]])], axis=1)      # [a(k), a(k-1)]
    return h, x, ref


def lms_reference(counts, a, mu: float, pole: float) -> tuple[np.ndarray, np.ndarray]:
    """LMS stripper: e = h - w.x, w += mu e x, d = w.[a(k), a(k-1)]; returns d (pulses), gains."""
    h, x, ref = _regression(counts, a, pole)
    w = np.zeros(2)
    d = np.empty(h.size)
    gains = np.empty((h.size, 2))
    for k in range(h.size):
        e = h[k] - w @ x[k]
        w = w + mu * e * x[k]
        d[k] = w @ ref[k]
        gains[k] = w
    return d, gains


def rls_reference(counts, a, lam: float, p0: float, pole: float) -> tuple[np.ndarray, np.ndarray]:
    """RLS stripper with forgetting factor ``lam``, P(0) = p0 I, trace(P) held <= 2 p0."""
    h, x, ref = _regression(counts, a, pole)
    w = np.zeros(2)
    P = p0 * np.eye(2)
    d = np.empty(h.size)
    gains = np.empty((h.size, 2))
    for k in range(h.size):
        xk = x[k]
        g = P @ xk / (lam + xk @ P @ xk)
        e = h[k] - w @ xk
        w = w + g * e
        P = (P - np.outer(g, xk) @ P) / lam
        P = 0.5 * (P + P.T)
        if np.trace(P) > 2 * p0:
            P *= 2 * p0 / np.trace(P)
        d[k] = w @ ref[k]
        gains[k] = w
    return d, gains


def notch_reference(counts, fs: float, dither_hz: float, bandwidth_hz: float, mu: float,
                    track_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """Adaptive lattice notch: returns d(k) = Z(k) - notched(k) (pulses) and (c, rho) per sample.

    v(k) = Z(k) - Z(k-2) drives the all-pole lattice 1/D(z), D = 1 + c(1+rho) z^-1 + rho z^-2;
    d = (1-rho)/2 f0; the notch output of v is y = v - (1-rho)/2 (f0(k) - f0(k-2)); c follows
    c <- c - mu (y(k)-y(k-1)) (phi(k)-phi(k-1)) / (Pw + 1e-9), phi = (1-rho^2)/2 psi,
    psi = (f0(k-1) - f0(k-3)) / D(z), Pw a 0.01 exponential average of (phi(k)-phi(k-1))^2.
    """
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    t = math.tan(math.pi * bandwidth_hz / fs)
    rho = (1 - t) / (1 + t)
    c = -math.cos(2 * math.pi * dither_hz / fs)
    lo = max(dither_hz - track_hz, 1e-6 * fs)
    hi = min(dither_hz + track_hz, fs / 2 * (1 - 1e-6))
    c_lo, c_hi = -math.cos(2 * math.pi * lo / fs), -math.cos(2 * math.pi * hi / fs)
    n = zr.size
    zpad = np.concatenate([[0.0, 0.0], zr])           # static at Z(0) before the record
    f0 = np.zeros(n + 3)                               # f0[k + 3] = f0(k)
    b1_prev = y_prev = phi_prev = power = 0.0
    psi = np.zeros(n + 2)                              # psi[k + 2] = psi(k)
    d = np.empty(n)
    coef = np.empty((n, 2))
    for k in range(n):
        v = zpad[k + 2] - zpad[k]
        f1 = v - rho * b1_prev
        f0[k + 3] = f1 - c * f0[k + 2]
        b1_prev = c * f0[k + 3] + f0[k + 2]
        y = v - (1 - rho) / 2 * (f0[k + 3] - f0[k + 1])
        psi[k + 2] = (f0[k + 2] - f0[k]) - c * (1 + rho) * psi[k + 1] - rho * psi[k]
        phi = (1 - rho * rho) / 2 * psi[k + 2]
        ey, ephi = y - y_prev, phi - phi_prev
        power += 0.01 * (ephi * ephi - power)
        if mu > 0:
            c = min(max(c - mu * ey * ephi / (power + 1e-9), c_lo), c_hi)
        y_prev, phi_prev = y, phi
        d[k] = (1 - rho) / 2 * f0[k + 3]
        coef[k] = (c, rho)
    return d, coef


def moving_average_reference(counts, period_samples: float) -> np.ndarray:
    """The trapezoidal average of the linearly interpolated angle over [k - L, k]; pulses.

    Weights 1/2 (Z(k)), 1 (Z(k-1) .. Z(k-n+1)), 1/2 + f - f^2/2 (Z(k-n)), f^2/2 (Z(k-n-1)), over L,
    with L = n + f; the history before the record is Z(0).
    """
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    L = float(period_samples)
    n = int(math.floor(L))
    f = L - n
    w = np.ones(n + 2)
    w[0] = 0.5
    w[n] = 0.5 + f - f * f / 2
    w[n + 1] = f * f / 2
    padded = np.concatenate([np.zeros(n + 1), zr])
    return np.convolve(padded, w / L, mode="valid") + float(z[0])


def combine_reference(counts, fir_taps, d: np.ndarray) -> np.ndarray:
    """The zero-latency combination zl(k) = L(k) + s(k) - s(k-D), s = Z - d, s(k<0) = Z(0)."""
    z = np.asarray(counts, dtype=np.int64)
    delay = (len(fir_taps) - 1) // 2
    low = fir_reference(z, fir_taps)
    s_rel = (z - z[0]).astype(np.float64) - d
    s_late = np.concatenate([np.zeros(delay), s_rel])[: z.size]
    return low + (s_rel - s_late)


def method_reference(method: str, counts, design, *, fir_combination: bool | None = None,
                     pickoff=None, **settings) -> dict:
    """Any registered method on one gyro, as :func:`rlgdemod.demodulate` computes it; pulses.

    ``design`` is a :class:`rlgdemod.design.filters.FilterDesign`; ``settings`` the method's own (defaults
    as in the package). Returns ``zero_lag``, ``fir``, ``stripped`` and ``gains`` (NaN where the
    method has none).
    """
    z = np.asarray(counts, dtype=np.int64)
    fs = design.fs
    s = {**DEFAULT_KALMAN, **DEFAULT_LMS, **DEFAULT_RLS, **DEFAULT_NOTCH, **DEFAULT_INTEGER_PERIOD,
         **settings}
    low = fir_reference(z, design.fir_taps)
    nan2 = np.full((z.size, 2), np.nan)
    if method == "fir":
        return {"zero_lag": low, "fir": low, "stripped": low.copy(), "gains": nan2}
    if method == "integer-period":
        period = s["period_samples"] or fs / design.settings["dither_hz"]
        ma = moving_average_reference(z, period)
        return {"zero_lag": ma, "fir": low, "stripped": ma.copy(), "gains": nan2}
    a = None
    if method in ("kalman", "lms", "rls"):
        a = (bandpass_reference(z, design.bandpass_sos) if pickoff is None
             else np.asarray(pickoff, dtype=np.float64))
    pole = math.exp(-2 * math.pi * s["hp_hz"] / fs)
    if method == "kalman":
        d, gains = kalman_reference(z, a, {k: s[k] for k in DEFAULT_KALMAN})
        fir_combination = True if fir_combination is None else fir_combination
    elif method == "lms":
        d, gains = lms_reference(z, a, s["lms_mu"], pole)
    elif method == "rls":
        d, gains = rls_reference(z, a, s["rls_lambda"], s["rls_p0"], pole)
    elif method == "notch":
        d, gains = notch_reference(z, fs, design.settings["dither_hz"], s["notch_bandwidth_hz"],
                                   s["notch_mu"], s["notch_track_hz"])
    else:
        raise ValueError(f"no reference for method {method!r}")
    stripped = z.astype(np.float64) - d
    if fir_combination:
        zl = combine_reference(z, design.fir_taps, d)
    elif method == "notch":  # strip first, then filter: the FIR of Z - d, d = 0 before the record
        zl = low - np.convolve(np.concatenate([np.zeros(len(design.fir_taps) - 1), d]),
                               design.fir_taps, mode="valid")
    else:
        zl = stripped.copy()
    return {"zero_lag": zl, "fir": low, "stripped": stripped, "gains": gains}
