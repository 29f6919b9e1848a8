"""Causal sliding-window least-squares demodulator: a prototype, compared with kalman-iq.

    python bench/ls_window_prototype.py [--seconds 6] [--seed 1] [--skip 2] [--quick]

At each sample k the counts over j = k-N+1 .. k are fitted (ordinary least squares) with

    Z(j) = sum_{i<=nb} b_i t^i + sum_h [(I0h + I1h t) cos(h w j) + (Q0h + Q1h t) sin(h w j)],
    t = j - k,

(body polynomial of order ``nb``, envelope slopes I1/Q1 optional, harmonics h in ``harm``), with
the dither frequency w known (``rec.params["dither_hz"]``), and the zero-lag output is b_0, the
fitted angle at the newest sample.  Because {cos(h w j), sin(h w j)} span the same space as
{cos(h w t), sin(h w t)} for every k, the design matrix is the same at every sample, so b_0 is a
fixed N-tap FIR on the counts: ``zl(k) = sum_n h[n] Z(k-n)``, h = first row of pinv(A).  The taps
satisfy h . A = e_0, in particular sum(h) = 1, so the output can be computed as
``Z(k) + sum_n h[n] (Z(k-n) - Z(k))`` on integer count differences (the moving-origin trick: exact
at any counter size).  The script checks that FIR against a direct per-sample lstsq.

Each record is rlgdemod.sim.simulator.simulate(name, seconds, seed); error zero_lag - truth after the
first --skip seconds, pulses, RMS / max abs.  kalman-iq is rlgdemod.demodulate(rec.counts, fs,
counter_bits) with no other settings.  Also shown: combinations of kalman-iq and an LS FIR (mean,
and kalman-iq anchored to the LS FIR through a low-pass of their difference).
"""

from __future__ import annotations

import argparse

import numpy as np
from scipy.signal import lfilter

import rlgdemod
from rlgdemod.sim.simulator import simulate

SCENARIOS = ["static", "slow_tracking", "fast_tracking", "high_rate", "turntable", "radar_scan",
             "noise_mild", "noise_strong", "harmonics", "dither_drift", "far_dither"]


def design_matrix(n_taps: int, omega: float, body_order: int = 2, slopes: bool = True,
                  harmonics=(1,), fs: float = 4000.0) -> np.ndarray:
    """The window's design matrix, rows t = 0, -1, .., -(N-1) (newest first).

    Columns: t^0 .. t^body_order, then per harmonic h: cos(h w t), sin(h w t) [, t cos, t sin].
    Harmonics whose alias lies within 20 Hz of 0 or fs/2 are dropped (not separable from the body
    or rank deficient), as in kalman-iq.
    """
    t = -np.arange(n_taps, dtype=float)
    ts = t / n_taps                       # scaled time for conditioning only (span is unchanged)
    cols = [ts ** i for i in range(body_order + 1)]
    for h in harmonics:
        f = (h * omega / (2 * np.pi) * fs) % fs
        f = min(f, fs - f)
        if f < 20.0 or f > fs / 2 - 20.0:
            continue
        c, s = np.cos(h * omega * t), np.sin(h * omega * t)
        cols += [c, s]
        if slopes:
            cols += [ts * c, ts * s]
    return np.stack(cols, axis=1)


def ls_taps(n_taps: int, omega: float, **kw) -> np.ndarray:
    """FIR taps h[n], n = 0 .. N-1 (h[0] multiplies the newest count): first row of pinv(A)."""
    a = design_matrix(n_taps, omega, **kw)
    return np.linalg.pinv(a)[0]


def ls_fir(z: np.ndarray, taps: np.ndarray) -> np.ndarray:
    """Apply the LS FIR with the moving origin: Z(k) + sum h[n] (Z(k-n) - Z(k)).

    The first N-1 outputs (window not full) hold the newest count.  Here in float64 on the
    unwrapped counts via lfilter on the increments, which is the same sum rearranged:
    sum_n h[n] (Z(k-n) - Z(k)) = -sum_m g[m] dZ(k-m), dZ(k) = Z(k) - Z(k-1), g[m] = sum_{n>m} h[n].
    """
    dz = np.diff(z, prepend=z[0]).astype(float)
    g = np.cumsum(taps[::-1])[::-1][1:]            # g[m] = sum_{n>m} h[n], m = 0 .. N-2
    out = z.astype(float) - lfilter(g, [1.0], dz)
    out[: len(taps) - 1] = z[: len(taps) - 1]
    return out


def ls_direct(z: np.ndarray, k_list, n_taps: int, omega: float, **kw) -> np.ndarray:
    """Reference: a fresh lstsq at each k in k_list, with the absolute-phase basis cos(h w j)."""
    res = []
    for k in k_list:
        j = np.arange(k - n_taps + 1, k + 1)[::-1]
        a = design_matrix(n_taps, omega, **kw)
        # rebuild the dither columns on absolute j (same span as on t): cos(w j) = cos(w(t + k))
        t = j - k
        ts = t / n_taps
        nb = kw.get("body_order", 2) + 1
        cols = [ts ** i for i in range(nb)]
        ncol_per = 4 if kw.get("slopes", True) else 2
        hs = [h for h in kw.get("harmonics", (1,))]
        idx = nb
        for h in hs:
            if idx >= a.shape[1]:
                break
            c, s = np.cos(h * omega * j), np.sin(h * omega * j)
            if not np.allclose(np.abs(a[:, idx]), np.abs(np.cos(h * omega * t))):
                continue                               # harmonic dropped in design_matrix
            cols += [c, s] + ([ts * c, ts * s] if ncol_per == 4 else [])
            idx += ncol_per
        aa = np.stack(cols, axis=1)
        zz = z[j] - z[k]
        coef, *_ = np.linalg.lstsq(aa, zz, rcond=None)
        res.append(coef[0] + z[k])
    return np.array(res)


def score(est, truth, k0):
    e = est[k0:] - truth[k0:]
    return float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e)))


def anchored(kf: np.ndarray, ls: np.ndarray, alpha: float) -> np.ndarray:
    """kalman-iq + a one-pole low-pass (coefficient alpha) of (LS - kalman-iq): LS sets the slow part."""
    d = ls - kf
    lp = lfilter([alpha], [1.0, alpha - 1.0], d - d[0]) + d[0]
    return kf + lp


VARIANTS = [  # label, N, body_order, slopes, harmonics
    ("q60s", 60, 2, True, (1,)),            # the model, literally
    ("q40s h", 40, 2, True, (1, 3, 5)),
    ("q60s h", 60, 2, True, (1, 3, 5)),     # + 3rd/5th harmonics (the reference LS below)
    ("q80s h", 80, 2, True, (1, 3, 5)),
    ("q100s h", 100, 2, True, (1, 3, 5)),
    ("q60 h", 60, 2, False, (1, 3, 5)),     # no envelope slopes
    ("c80s h", 80, 3, True, (1, 3, 5)),     # cubic body
    ("c30 h", 30, 3, False, (1, 3, 5)),     # short window, cubic, no slopes: the radar-friendly one
    ("p4_30 h", 30, 4, False, (1, 3, 5)),
]
REF = "q60s h"        # combined with kalman-iq: mean and anchor
SHORT = "c30 h"       # combined with kalman-iq: mean
QUICK = [v for v in VARIANTS if v[0] in (REF, SHORT, "c80s h")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip", type=float, default=2.0)
    ap.add_argument("--quick", action="store_true", help="three LS variants only")
    args = ap.parse_args()
    variants = QUICK if args.quick else VARIANTS

    # 1. FIR == per-sample lstsq (on one record, a few hundred samples)
    rec = simulate("noise_strong", seconds=1.0, seed=args.seed)
    z = rec.unwrapped()
    om = 2 * np.pi * rec.params["dither_hz"] / rec.fs
    worst = 0.0
    for _, n, nb, sl, hs in variants:
        kw = dict(body_order=nb, slopes=sl, harmonics=hs)
        taps = ls_taps(n, om, **kw)
        ks = np.arange(2000, 2300)
        d = ls_direct(z, ks, n, om, **kw)
        worst = max(worst, float(np.max(np.abs(ls_fir(z, taps)[ks] - d))))
    print(f"FIR vs per-sample lstsq: max |difference| = {worst:.2e} pulses")
    print("taps: N, sum(h), white-noise gain sum(h^2), quantisation floor sqrt(sum h^2 / 12)")
    for lab, n, nb, sl, hs in variants:
        h = ls_taps(n, om, body_order=nb, slopes=sl, harmonics=hs)
        print(f"  {lab:<14} N={n:<3} sum={h.sum():.12f} wng={np.sum(h*h):.3f} "
              f"floor={np.sqrt(np.sum(h*h)/12):.3f}")

    extra = [f"mean KF,{REF}", f"KF anch {REF}", f"mean KF,{SHORT}"]
    labels = ["kalman-iq"] + [v[0] for v in variants] + extra
    print(f"\nseconds={args.seconds:g} seed={args.seed} error after {args.skip:g} s, pulses RMS/max; "
          "LS: q/c/p4 = quadratic/cubic/quartic body, "
          "then N (window, samples), s = envelope slopes, h = 3rd+5th harmonics")
    print(f"{'scenario':<14}" + "".join(f"{lab:>15}" for lab in labels))
    for name in SCENARIOS:
        rec = simulate(name, seconds=args.seconds, seed=args.seed)
        z = rec.unwrapped()
        k0 = int(args.skip * rec.fs)
        om = 2 * np.pi * rec.params["dither_hz"] / rec.fs
        kf = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits).zero_lag
        kf = kf + (z[0] - rec.counts[0])               # same origin as the unwrapped counts
        cells = [score(kf, rec.truth, k0)]
        outs = []
        for _, n, nb, sl, hs in variants:
            out = ls_fir(z, ls_taps(n, om, body_order=nb, slopes=sl, harmonics=hs))
            outs.append(out)
            cells.append(score(out, rec.truth, k0))
        ref = outs[[v[0] for v in variants].index(REF)]
        short = outs[[v[0] for v in variants].index(SHORT)]
        cells.append(score(0.5 * (kf + ref), rec.truth, k0))
        cells.append(score(anchored(kf, ref, 0.01), rec.truth, k0))
        cells.append(score(0.5 * (kf + short), rec.truth, k0))
        print(f"{name:<14}" + "".join(f"{r:>9.3f}/{m:<5.2f}" for r, m in cells), flush=True)


if __name__ == "__main__":
    main()
