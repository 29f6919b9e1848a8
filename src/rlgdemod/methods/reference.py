"""Plain NumPy reference implementations, for cross-checking the C core.

Slow and textbook on purpose: full 4x4 matrices, the equations as the paper writes them, one Python
loop iteration per sample. The C core must match these to 1e-9 pulse on records of moderate size
(the reference works on angles relative to the first sample in float64, so its own rounding grows
with the angle travelled; the core's does not).

Examples
--------
>>> import numpy as np
>>> from rlgdemod.design.filters import design_filters
>>> from rlgdemod.methods.reference import zero_latency_reference, DEFAULT_KALMAN
>>> d = design_filters(4000.0)
>>> k = np.arange(800)
>>> counts = np.floor(300 * np.sin(2 * np.pi * 343 * k / 4000) + 0.5 * k).astype(np.int64)
>>> out = zero_latency_reference(counts, d.fir_taps, d.bandpass_sos, DEFAULT_KALMAN)
>>> sorted(out)
['fir', 'gains', 'stripped', 'zero_lag']
"""

from __future__ import annotations

import numpy as np

from rlgdemod.lazy import lazy_module

sig = lazy_module("scipy.signal")  # imported at first use (rlgdemod.lazy)

from rlgdemod.settings import KalmanSettings, defaults

#: The Kalman settings' defaults, from :mod:`rlgdemod.settings` (where ``rlgd_kalman_default_config``
#: of the C core is held against them).
DEFAULT_KALMAN = defaults(KalmanSettings)


def fir_reference(counts: np.ndarray, taps: np.ndarray) -> np.ndarray:
    """L(k) = sum_j h_j Z(k - j), the history before the record filled with Z(0); pulses."""
    z = np.asarray(counts, dtype=np.int64)
    x = (z - z[0]).astype(np.float64)
    padded = np.concatenate([np.full(len(taps) - 1, x[0]), x])
    return np.convolve(padded, taps, mode="valid") + float(z[0])


def bandpass_reference(counts: np.ndarray, sos: np.ndarray) -> np.ndarray:
    """y(k): the band-pass of Z(k) - Z(0) from rest; pulses."""
    z = np.asarray(counts, dtype=np.int64)
    return sig.sosfilt(sos, (z - z[0]).astype(np.float64))


def kalman_reference(counts: np.ndarray, y: np.ndarray, kalman: dict) -> tuple[np.ndarray, np.ndarray]:
    """The paper's Kalman stripper, eqs. (6)-(14), in full matrices.

    Returns the dither estimate d(k) = w1 y(k) + w2 y(k-1) (pulses) and the gains, shape (n, 2).
    """
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    Phi = np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 2, -1], [0, 0, 1, 0]])
    Q = np.diag([kalman["q1"] ** 2, kalman["q2"] ** 2, kalman["q3"] ** 2, 0.0])
    P = np.diag([kalman["p_gain"], kalman["p_gain"], kalman["p3"], kalman["p4"]]).astype(np.float64)
    R = float(kalman["r"])
    X = np.zeros(4)
    d = np.empty(len(z))
    gains = np.empty((len(z), 2))
    y_prev = 0.0
    for k in range(len(z)):
        X = Phi @ X
        P = Phi @ P @ Phi.T + Q
        H = np.array([y[k], y_prev, 1.0, 0.0])
        S = H @ P @ H + R
        K = P @ H / S
        X = X + K * (zr[k] - H @ X)
        P = (np.eye(4) - np.outer(K, H)) @ P
        d[k] = X[0] * y[k] + X[1] * y_prev
        gains[k] = X[:2]
        y_prev = y[k]
    return d, gains


def zero_latency_reference(counts: np.ndarray, fir_taps: np.ndarray, sos: np.ndarray,
                           kalman: dict) -> dict:
    """The whole method: zl(k) = L(k) + s(k) - s(k - D), s = Z - d; one axis, pulses.

    Before the record the counter is taken as static at Z(0) with no dither (s = Z(0)), as in the
    core.
    """
    z = np.asarray(counts, dtype=np.int64)
    delay = (len(fir_taps) - 1) // 2
    low = fir_reference(z, fir_taps)
    y = bandpass_reference(z, sos)
    d, gains = kalman_reference(z, y, kalman)
    stripped = z.astype(np.float64) - d
    s_rel = (z - z[0]).astype(np.float64) - d
    s_late = np.concatenate([np.zeros(delay), s_rel[:-delay] if len(z) > delay else s_rel[:0]])
    s_late = s_late[: len(z)]
    zero_lag = low + (s_rel - s_late)
    return {"zero_lag": zero_lag, "fir": low, "stripped": stripped, "gains": gains}
