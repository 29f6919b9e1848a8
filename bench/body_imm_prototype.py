"""Turntable steps at zero latency: a two-model IMM of the body on the stripped counts, a NumPy
prototype (issue 10).

    python bench/body_imm_prototype.py [--seeds 72 73 74] [--records turntable radar rest fast]
                                       [--gyros default noise_43]

On a turntable (``bench/field_sweep.py``'s: 200 deg/s^2 steps of the acceleration, every one
instant) tuning picks a loose body (``q_b = 1e-3``), and the error is 0.20 pulse RMS everywhere,
at rest between the steps as much as on them, where a record at rest gives 0.10-0.11: one body
for the whole record pays for the steps on every sample. The read-error, slip and gap records of
the accuracy table are turntables, so this is the RMS that misses issue 10's 0.12 there. A quiet
body with today's agility (``iq_q_body = 3e-6``, the stiff dither model, ``iq_agile_sigma`` 5 to
3) gives 0.123-0.136 RMS but 2.0-2.4 pulses max: a step of 0.1 pulse/sample^2 stands out of the
quantisation only after some 6-9 samples, by when the quiet body is 1.2-2 pulses behind.

This prototype asks what switching between the two bodies would give, before anyone builds it.
It keeps today's estimator for the dither (``rlgdemod.demodulate``, nothing configured) and runs
an interacting-multiple-model filter (two Kalman filters of the body alone, order 4, mixed each
sample by their innovations' likelihoods and a Markov switching matrix) on its ``stripped`` output
(counts minus the dither estimate, quantisation ``r = 1/12``):

* ``today``: ``zero_lag`` of ``rlgdemod.demodulate`` with nothing configured;
* ``imm jerk``: a quiet body (white jerk rate ``3e-6``) and a loose one (``1e-3``, tuning's);
* ``imm accel``: the quiet body and one whose acceleration itself random-walks
  (``--accel-sigma`` pulse/sample^2 a sample): the turntable's steps are jumps of acceleration;

each with switching probabilities ``--switch`` (quiet to loose, loose to quiet, per sample).
Prints RMS / max of ``output - sensed angle`` after 1 s, pulses, per record, gyro and seed.
A plain Python loop: about 3 s per 6 s record and model pair.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import field_sweep as fsw  # noqa: E402  (the sweep's gyros and motions)

import rlgdemod  # noqa: E402
from rlgdemod.sim import simulate  # noqa: E402

RECORDS = {"turntable": fsw.TURNTABLE, "rest": {}, "fast": fsw.FAST_TRACKING,
           "radar": "radar_scan"}


def body_f(order: int = 4) -> np.ndarray:
    """The body's transition: angle, rate, acceleration, jerk (a Taylor step of one sample)."""
    f = np.zeros((order, order))
    for i in range(order):
        for j in range(i, order):
            f[i, j] = 1.0 / math.factorial(j - i)
    return f


def imm(y: np.ndarray, q_diag: list[np.ndarray], switch: np.ndarray, r: float = 1.0 / 12.0):
    """The IMM's angle estimate (zero lag) of ``y`` for bodies with process noise ``q_diag``
    (per model, the diagonal) and Markov matrix ``switch`` (row: from); and the loose model's
    probability per sample."""
    f = body_f()
    m = len(q_diag)
    x = [np.array([y[0], 0.0, 0.0, 0.0]) for _ in range(m)]
    p = [np.diag([1.0, 1e-2, 1e-4, 1e-6]) for _ in range(m)]
    mu = np.full(m, 1.0 / m)
    out, loose = np.empty(len(y)), np.empty(len(y))
    for k in range(len(y)):
        c = switch.T @ mu                              # predicted model probabilities
        w = switch * mu[:, None] / c[None, :]          # w[i, j]: P(was i | is j)
        log_l = np.empty(m)
        x_mix = [sum(w[i, j] * x[i] for i in range(m)) for j in range(m)]  # mixing first
        p_mix = [sum(w[i, j] * (p[i] + np.outer(x[i] - x_mix[j], x[i] - x_mix[j]))
                     for i in range(m)) for j in range(m)]
        for j in range(m):                             # then each model's filter
            xp = f @ x_mix[j]
            pp = f @ p_mix[j] @ f.T + np.diag(q_diag[j])
            s = pp[0, 0] + r
            e = y[k] - xp[0]
            gain = pp[:, 0] / s
            x[j] = xp + gain * e
            p[j] = pp - np.outer(gain, pp[0, :])
            log_l[j] = -0.5 * e * e / s - 0.5 * math.log(s)
        mu = c * np.exp(log_l - log_l.max())
        mu /= mu.sum()
        out[k] = sum(mu[j] * x[j][0] for j in range(m))
        loose[k] = mu[-1]
    return out, loose


def record(name: str, gyro: str, seed: int):
    what = RECORDS[name]
    if isinstance(what, str):
        return simulate(what, seconds=6.0, seed=seed, **fsw.GYROS[gyro])
    return simulate("static", seconds=6.0, seed=seed, **what, **fsw.GYROS[gyro])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[72, 73, 74])
    ap.add_argument("--records", nargs="+", default=["turntable", "radar", "rest", "fast"],
                    choices=sorted(RECORDS))
    ap.add_argument("--gyros", nargs="+", default=["default"], choices=sorted(fsw.GYROS))
    ap.add_argument("--accel-sigma", type=float, default=0.05,
                    help="the loose model's acceleration walk, pulse/sample^2 a sample")
    ap.add_argument("--switch", type=float, nargs=2, default=[3e-3, 1e-3],
                    metavar=("QUIET_TO_LOOSE", "LOOSE_TO_QUIET"))
    args = ap.parse_args(argv)
    a, b = args.switch
    switch = np.array([[1.0 - a, a], [b, 1.0 - b]])
    quiet = np.array([0.0, 0.0, 0.0, 3e-6 ** 2])
    models = {"imm jerk": [quiet, np.array([0.0, 0.0, 0.0, 1e-3 ** 2])],
              "imm accel": [quiet, np.array([0.0, 0.0, args.accel_sigma ** 2, 0.0])]}
    print(f"zero_lag - sensed angle after 1 s, pulses (RMS / max); switching {a:g} / {b:g} a "
          f"sample, the accel model's walk {args.accel_sigma:g} pulse/sample^2")
    for name in args.records:
        for gyro in args.gyros:
            for seed in args.seeds:
                rec = record(name, gyro, seed)
                out = rlgdemod.demodulate(rec.counts, fs=rec.fs)
                truth = rec.sensed()
                k0 = int(rec.fs)
                figs = {"today": out.zero_lag}
                for label, q in models.items():
                    figs[label], _ = imm(out.stripped, q, switch)
                cells = []
                for label, z in figs.items():
                    e = (z - truth)[k0:]
                    cells.append(f"{label} {math.sqrt(float(np.mean(e * e))):.3f} / "
                                 f"{float(np.max(np.abs(e))):.2f}")
                print(f"{name:9} {gyro:8} {seed:3}  q_b {out.settings[0]['iq_q_body']:<7g} "
                      + "   ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
