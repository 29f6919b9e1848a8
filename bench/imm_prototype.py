"""Two-mode IMM (interacting multiple model) around kalman-iq's model: a prototype, not shipped.

    python bench/imm_prototype.py [--seconds 3] [--seed 1] [--skip 1] [--p-jump 1e-3]
                                  [--p-leave 0.5] [--jump-accel 0.2] [--stiff-jump]

Question: can a switched model keep kalman-iq's quiet-gyro accuracy (q_body 3e-6, a loose dither
model for noise injection) and still follow the radar scan's 400 deg/s^2 acceleration steps when the
gyro also has drive noise injection (docs/zero_latency_estimator.md, sections 5.1 and 6)?

Mode 0 is kalman-iq's model (body order 4, q_body 3e-6, dither (q_e, q_p) = (0.03, 0.5)). Mode 1 is
the same model with an extra random jump of ``--jump-accel`` pulses/sample^2 on the acceleration
state (0.193 is a 400 deg/s^2 step at 4 kHz and 0.466 arcsec/pulse), optionally with the stiff
dither model (``--stiff-jump``). Mode 0 -> 1 with probability ``--p-jump`` per sample, 1 -> 0 with
``--p-leave``. Each mode is a full-covariance Kalman filter (12 states), mixed every sample by the
standard IMM (Blom and Bar-Shalom 1988): mixed means and covariances (with the spread of the means),
likelihoods of the innovations, mode probabilities, output the probability-weighted angle. The
dither frequency is given (no tracking). Reference rows: kalman-iq with fixed q_body 1e-3 and
3e-6 (both with the loose dither model), untuned, on the same records.

Measured (3 s, seed 1, error after 1 s, RMS / max pulses), defaults:
radar_scan + noise_injection 0.8: IMM 0.392 / 3.33, agile 0.430 / 3.66, quiet 5.50 / 30.8;
noise_strong: IMM 0.334 / 3.37, quiet 0.125 / 1.04; static: IMM 0.228 / 0.78, quiet 0.095 / 0.41.
The jump mode's prior probability, mixed in at every sample, acts as an inflated acceleration noise
(about jump_accel * sqrt(p_jump) per sample), so the quiet mode is no longer quiet; a smaller
p_jump gives the quiet accuracy back and loses the steps (``--p-jump 1e-4 --stiff-jump``: radar
with noise 0.345 / 4.54, radar 0.284 / 4.86, noise_strong 0.250 / 2.65, static 0.178 / 0.67;
``--p-jump 1e-5``: radar with noise 0.316 / 5.83, noise_strong 0.178 / 1.80, static 0.132 / 0.46). No setting beat the single fixed-gain filter on
every row. Cost: O(n^3) per sample and mode, against kalman-iq's O(n).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import rlgdemod
from rlgdemod.methods.kalman_iq import design_iqkf
from rlgdemod.metrics.table import format_error
from rlgdemod.sim.simulator import simulate

LOOSE = {"iq_q_envelope": 0.03, "iq_q_phasor": 0.5}
STIFF = {"iq_q_envelope": 3e-4, "iq_q_phasor": 0.02}
CASES = [("radar_scan", {"noise_injection": 0.8}), ("radar_scan", {}), ("noise_strong", {}),
         ("static", {})]


def mode_model(fs: float, dither_hz: float, dither: dict, jump_accel: float = 0.0):
    """(design, process noise) of one mode: kalman-iq's model, plus a jump on the acceleration."""
    d = design_iqkf(fs, dither_hz, iq_q_body=3e-6, iq_track_gain=0.0, **dither)
    q = d.Q.copy()
    q[2, 2] += jump_accel ** 2          # state 2 is the angular acceleration (body order 4)
    return d, q


def imm(counts, fs: float, dither_hz: float, modes, trans: np.ndarray) -> np.ndarray:
    """Zero-lag angle (pulses) of the IMM over ``modes`` [(design, Q), ...], mode transitions
    ``trans[i, j]`` = P(mode j at k+1 | mode i at k)."""
    F, H, r = modes[0][0].F, modes[0][0].H, modes[0][0].r
    m, n = len(modes), F.shape[0]
    x = np.zeros((m, n))
    p = np.array([d.P for d, _ in modes])
    for j in range(m):                  # unknown start: wide on the angle, rate and the phasor
        p[j][:4, :4] += np.diag([1e4, 1e2, 1.0, 1e-2])
        p[j][4:8, 4:8] += 1e4 * np.eye(4)
    mu = np.full(m, 1.0 / m)
    z = (np.asarray(counts, dtype=np.int64) - counts[0]).astype(np.float64)
    out = np.empty(len(z))
    lik = np.empty(m)
    for k in range(len(z)):
        c = trans.T @ mu
        w = trans * mu[:, None] / c[None, :]          # w[i, j] = P(mode i at k-1 | mode j at k)
        x0 = w.T @ x
        p0 = np.empty_like(p)
        for j in range(m):
            dx = x - x0[j]
            p0[j] = np.tensordot(w[:, j], p, 1) + (dx.T * w[:, j]) @ dx
        for j, (_, q) in enumerate(modes):
            xp = F @ x0[j]
            pp = F @ p0[j] @ F.T + q
            ph = pp @ H
            s = float(H @ ph + r)
            e = z[k] - H @ xp
            gain = ph / s
            x[j] = xp + gain * e
            a = np.eye(n) - np.outer(gain, H)      # Joseph form: stays symmetric positive definite
            p[j] = a @ pp @ a.T + r * np.outer(gain, gain)
            lik[j] = math.exp(-0.5 * e * e / s) / math.sqrt(s)
        post = c * lik
        total = post.sum()
        mu = post / total if total > 1e-300 else c
        out[k] = mu @ x[:, 0]
    return out + counts[0]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip", type=float, default=1.0, help="settling span left out, s")
    ap.add_argument("--p-jump", type=float, default=1e-3, help="P(quiet -> jump) per sample")
    ap.add_argument("--p-leave", type=float, default=0.5, help="P(jump -> quiet) per sample")
    ap.add_argument("--jump-accel", type=float, default=0.2, help="jump std, pulses/sample^2")
    ap.add_argument("--stiff-jump", action="store_true", help="the jump mode's dither model stiff")
    args = ap.parse_args()
    trans = np.array([[1 - args.p_jump, args.p_jump], [args.p_leave, 1 - args.p_leave]])
    print(f"seconds={args.seconds:g} seed={args.seed} error after {args.skip:g} s, pulses RMS / max")
    for name, kw in CASES:
        rec = simulate(name, seconds=args.seconds, seed=args.seed, **kw)
        fd = float(rec.params["dither_hz"])
        modes = [mode_model(rec.fs, fd, LOOSE),
                 mode_model(rec.fs, fd, STIFF if args.stiff_jump else LOOSE, args.jump_accel)]
        k0 = int(args.skip * rec.fs)

        def cell(zl):
            return format_error(zl[k0:] - rec.truth[k0:])

        rows = {"IMM": imm(rec.counts, rec.fs, fd, modes, trans)}
        for label, qb in (("agile 1e-3", 1e-3), ("quiet 3e-6", 3e-6)):
            rows[label] = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                                              dither_hz=fd, tune=False, iq_q_body=qb,
                                              iq_track_gain=0.0, **LOOSE).zero_lag
        label = name + "".join(f" {k}={v:g}" for k, v in kw.items())
        print(f"{label:<34} " + "   ".join(f"{k}: {cell(v)}" for k, v in rows.items()), flush=True)


if __name__ == "__main__":
    main()
