"""Drive noise injection as what it is, jumps of the drive into a damped resonator: a NumPy prototype
(issue 10).

    python bench/drive_jump_prototype.py [--seeds 20 21] [--seconds 6] [--records band turntable]
                                          [--gyros noise_mild noise_strong default]

Under drive noise tuning picks a loose dither model (the phasor random-walking by 0.1-0.5 pulse
per sample), and that loose phasor is what takes a shock's edges, a band of vibration or a
turntable's steps for dither (docs/zero_latency_estimator.md, sections 5.2 and 8.5). The
simulator's drive noise (``rlgdemod.sim.gyro._DriveNoise``) is not a random walk: the drive level
jumps to ``1 + noise_injection U(-1, 1)`` every U(50, 90) ms, and the resonator (``q_factor``)
follows with the time constant ``tau = q_factor / (pi dither_hz)`` (742 samples at Q 200, 343 Hz,
4 kHz): the dither's envelope rate jumps at each drive change and then decays as ``exp(-1/tau)``
a sample. This prototype asks how much a model of that would give, before anyone builds it.

Every filter is a full time-varying Kalman filter of kalman-iq's model (``design_iqkf``: body of
order 4, the dither phasor and its envelope rate, the 3rd and 5th harmonics), covariance run every
sample in a plain Python loop, zero lag (the filtered angle at the newest sample), the dither's
frequency the simulator's. The body's ``q_b`` is tuning's pick on the record (``--q-body`` to
give one); the dither model is the stiff one (``q_e = 3e-4``, ``q_p = 0.02``) unless said:

* ``tuned``: ``rlgdemod.demodulate`` with nothing configured (today's estimator);
* ``kf``: the filter with the stiff dither model, nothing else;
* ``kf+decay``: the envelope rate decaying with the resonator's time constant (``F``'s
  envelope-rate block ``exp(-1/tau) R``; ``tau`` from the simulator's ``q_factor``);
* ``kf+jumps``: the drive's jump times known (the simulator's), the envelope rate's covariance
  inflated by ``--jump-sigma`` (pulse/sample) at each: the best case of detection;
* ``kf+decay+jumps``: both;
* ``kf+decay+glr``: the decay, and the jumps found instead of known: at every sample a jump of the
  envelope rate ``--glr-window`` samples back is fitted to the innovations since (its signature
  from the steady-state filter), and beyond ``--glr-chi2`` the state is corrected by the fit and
  the covariance inflated as for a known jump (a one-window generalised likelihood ratio test).

Prints RMS / max of ``zero_lag - truth`` after 1 s (its mean taken off: the filters start from a
zero state, not from the pipeline's start), pulses, per record, gyro and seed.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
from scipy import linalg

import rlgdemod
from rlgdemod.methods.kalman_iq import design_iqkf
from rlgdemod.sim import simulate
from rlgdemod.sim.gyro import _DriveNoise

sys.path.insert(0, str(Path(__file__).resolve().parent))
import field_sweep as FS  # noqa: E402  (the sweep's records and gyros)

RECORDS = {
    "band": {"vibration_pulses": 30.0, "vibration_band_hz": [50.0, 150.0], **FS.TURN_20},
    "turntable": dict(FS.TURNTABLE),
    "150 Hz": FS._tone(150.0, 30.0),
}
VARIANTS = ("tuned", "kf", "kf+decay", "kf+jumps", "kf+decay+jumps", "kf+decay+glr")
NOISE_HOLD_S = (0.050, 0.090)  # the simulator's default noise_hold_ms
Q_FACTOR, DITHER_HZ = 200.0, 343.0  # the simulator's defaults (the gyros here keep them)


def jump_samples(seed: int, level: float, n: int, fs: float) -> set:
    """The samples at which the simulator's drive level jumps (its own generator, replayed)."""
    if level <= 0:
        return set()
    drive = _DriveNoise(seed, 0, level, list(NOISE_HOLD_S))
    while not drive.ends.size or drive.ends[-1] * fs < n:
        drive._extend()
    return {int(round(t * fs)) for t in drive.ends if t * fs < n}


def jump_signature(F, H, Q, r, nb: int, window: int):
    """The steady-state filter's innovations over ``window`` samples after a unit jump of each of
    the envelope rate's two states (columns of S, window x 2), and its prior state error after
    them (columns of E, n x 2): the generalised likelihood ratio test's signature and its
    correction (Willsky and Jones, 1976). Also the steady state's innovation variance."""
    P = linalg.solve_discrete_are(F.T, H[:, None], Q, np.array([[r]]))
    s_ss = float(H @ P @ H + r)
    K = P @ H / s_ss
    S, E = np.empty((window, 2)), np.empty((len(F), 2))
    for c in range(2):
        err = np.zeros(len(F))
        err[nb + 2 + c] = 1.0
        for j in range(window):
            S[j, c] = H @ err
            err = F @ (err - K * S[j, c])
        E[:, c] = err
    return S, E, s_ss


def run_kf(z, des, *, decay: float = 1.0, jumps=(), jump_sigma: float = 0.1,
           glr_window: int = 0, glr_chi2: float = 25.0) -> np.ndarray:
    """The time-varying Kalman filter of ``des``'s model over the counts ``z`` (float, from 0);
    ``jumps``: samples where the envelope rate's covariance is inflated by ``jump_sigma^2``;
    ``glr_window`` > 0: instead, a jump of the envelope rate ``glr_window`` samples back is tested
    at every sample (the least-squares fit of its signature to the innovations since, beyond
    ``glr_chi2``, two degrees of freedom) and, when found, the state corrected by its fit and
    the covariance inflated as for a known jump."""
    nb = des.body_order
    F = des.F.copy()
    F[nb + 2:nb + 4, nb + 2:nb + 4] *= decay
    H, Q, r, C = des.H, des.Q, des.r, des.output_row
    inflate = np.zeros(len(F))
    inflate[nb + 2:nb + 4] = jump_sigma ** 2
    x, P = np.zeros(len(F)), des.P.copy()
    out = np.empty(len(z))
    if glr_window:
        S, E, s_ss = jump_signature(F, H, Q, r, nb, glr_window)
        gram_inv = np.linalg.inv(S.T @ S)
        innov = np.zeros(glr_window)  # the last glr_window innovations, oldest first
        quiet_until = 2 * glr_window
    for k in range(len(z)):
        x = F @ x
        P = F @ P @ F.T + Q
        if k in jumps:
            P[np.diag_indices_from(P)] += inflate
        if glr_window and k >= quiet_until:
            b = S.T @ innov
            theta = gram_inv @ b
            if float(b @ theta) / s_ss > glr_chi2:
                x = x + E @ theta
                P[np.diag_indices_from(P)] += inflate
                innov[:] = 0.0
                quiet_until = k + glr_window
        ph = P @ H
        s = float(H @ ph) + r
        gain = ph / s
        e = z[k] - H @ x
        if glr_window:
            innov[:-1] = innov[1:]
            innov[-1] = e
        x = x + gain * e
        P = P - np.outer(gain, ph)
        P = 0.5 * (P + P.T)
        out[k] = C @ x
    return out


def figures(rec, est, skip: int, centre: bool) -> str:
    e = (est - rec.truth)[skip:]
    if centre:
        e = e - np.mean(e)
    return f"{np.sqrt(np.mean(e * e)):.3f} / {np.abs(e).max():5.2f}"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[20, 21])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--records", nargs="+", choices=sorted(RECORDS), default=["band"])
    ap.add_argument("--gyros", nargs="+", choices=["default", "noise_mild", "noise_strong"],
                    default=["noise_mild", "default"])
    ap.add_argument("--q-body", type=float, default=None,
                    help="the body's jerk walk, pulses/sample^3 (default: tuning's pick)")
    ap.add_argument("--jump-sigma", type=float, default=0.1,
                    help="the envelope rate's inflation at a known jump, pulse/sample")
    ap.add_argument("--glr-window", type=int, default=24,
                    help="kf+decay+glr: the jump test's window, samples")
    ap.add_argument("--glr-chi2", type=float, default=9.0,
                    help="kf+decay+glr: the jump test's threshold (chi^2, 2 degrees of freedom)")
    ap.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS))
    args = ap.parse_args(argv)
    fs = 4000.0
    decay = math.exp(-math.pi * DITHER_HZ / (Q_FACTOR * fs))
    print(f"error after 1 s, pulses RMS / max; resonator decay {decay:.6f} a sample "
          f"(tau {1 / (1 - decay):.0f} samples); jump inflation {args.jump_sigma} pulse/sample")
    print(f"{'record':10s} {'gyro':13s} {'seed':>4s}  {'q_b':>7s}  " +
          "  ".join(f"{v:>15s}" for v in args.variants))
    for name in args.records:
        for gyro in args.gyros:
            level = FS.GYROS[gyro].get("noise_injection", 0.0)
            for seed in args.seeds:
                rec = simulate("static", seconds=args.seconds, seed=seed, **RECORDS[name],
                               **FS.GYROS[gyro])
                skip = int(fs)
                tuned = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
                qb = args.q_body if args.q_body is not None else tuned.settings[0]["iq_q_body"]
                des = design_iqkf(fs, DITHER_HZ, iq_q_body=qb, iq_q_envelope=3e-4,
                                  iq_q_phasor=0.02)
                z = rec.unwrapped().astype(float)
                z -= z[0]
                truth0 = rec.truth[0]
                jumps = jump_samples(seed, level, len(z), fs)
                cells = []
                for v in args.variants:
                    if v == "tuned":
                        cells.append(figures(rec, tuned.zero_lag, skip, False))
                        continue
                    est = run_kf(z, des, decay=decay if "decay" in v else 1.0,
                                 jumps=jumps if "jumps" in v else (),
                                 jump_sigma=args.jump_sigma,
                                 glr_window=args.glr_window if "glr" in v else 0,
                                 glr_chi2=args.glr_chi2) + truth0
                    cells.append(figures(rec, est, skip, True))
                print(f"{name:10s} {gyro:13s} {seed:4d}  {qb:7.1e}  " +
                      "  ".join(f"{c:>15s}" for c in cells), flush=True)


if __name__ == "__main__":
    main()
