"""The read-error guard's cost: each method's C core with and without it, interleaved, in one run.

    python bench/bench_guard.py [--seconds 60] [--repeat 15]

Rows: kalman-iq (the default; the guard predicts with the estimator's own state), the paper's
pipeline and the FIR alone (the guard runs a kalman-iq predictor beside them). "without" is the
method's own *_process, the loop main has; "with" is rlgd_guard_*_process. Runs alternate (without,
with, without, ...) and the best of --repeat is kept, so that a shared machine's load falls on both
alike; then the same through demodulate() (guard=False / True). Nothing is asserted.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rlgdemod
from bench_common import synthetic_record
from rlgdemod.core import binding as core
from rlgdemod.design import design_filters
from rlgdemod.methods.kalman_iq import design_iqkf
from rlgdemod.methods.reference import DEFAULT_KALMAN


def best_pair(a, b, repeat: int) -> tuple[float, float]:
    ta = tb = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        a()
        t1 = time.perf_counter()
        b()
        t2 = time.perf_counter()
        ta, tb = min(ta, t1 - t0), min(tb, t2 - t1)
    return ta, tb


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="record length, s at 4 kHz")
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    fs = 4000.0
    n = int(args.seconds * fs)
    z = np.ascontiguousarray(synthetic_record(n, fs)[0])
    d = design_filters(fs, dither_hz=343.0)
    des = design_iqkf(fs, 343.0)
    zl, fir, st, om = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    gains, rej = np.empty((n, 2)), np.zeros(n, dtype=np.uint8)

    plain = core.IQPipeline(d.fir_taps, des, guard=False, fs=fs)
    guarded = core.IQPipeline(d.fir_taps, des, guard=True, fs=fs)
    rows = []

    def iq(p, r):
        def run():
            p.reset()
            p.process(z, zl, fir, st, None, om, rejected=r)
        return run
    rows.append(("kalman-iq core", *best_pair(iq(plain, None), iq(guarded, rej), args.repeat)))

    kal = {key: DEFAULT_KALMAN[key] for key in DEFAULT_KALMAN}
    side = core.Guard(np.sqrt(des.innovation_var), d.delay_samples, fs, predictor=des,
                      settings={"k_sigma": core.K_SIGMA_UNTUNED})
    pp = core.Pipeline(d.fir_taps, d.bandpass_sos, kal)
    pg = core.Pipeline(d.fir_taps, d.bandpass_sos, kal, guard=side)

    def pipe(p, r):
        def run():
            p.reset()
            p.process(z, zl, fir, st, gains, rejected=r)
        return run
    rows.append(("kalman-paper pipeline", *best_pair(pipe(pp, None), pipe(pg, rej), args.repeat)))

    side2 = core.Guard(np.sqrt(des.innovation_var), d.delay_samples, fs, predictor=des,
                       settings={"k_sigma": core.K_SIGMA_UNTUNED})
    fp = core.Demod("fir", d.fir_taps, None, {"yardstick": True})
    fg = core.Demod("fir", d.fir_taps, None, {"yardstick": True}, guard=side2)

    def dem(p, r):
        def run():
            p.reset()
            p.process(z, None, zl, fir, st, gains, rejected=r)
        return run
    rows.append(("fir (rlgd_demod)", *best_pair(dem(fp, None), dem(fg, rej), args.repeat)))

    for method, kw in (("kalman-iq", {"tune": False}), ("kalman-paper", {})):
        def call(guard, method=method, kw=kw):
            return lambda: rlgdemod.demodulate(z, fs=fs, method=method, dither_hz=343.0,
                                               guard=guard, **kw)
        rows.append((f"{method} demodulate()", *best_pair(call(False), call(True),
                                                          max(3, args.repeat // 3))))

    print(f"{n} samples at {fs:g} Hz, best of {args.repeat}, runs interleaved")
    print(f"{'':<26} {'without, ns/sample':>19} {'with guard':>11} {'ratio':>6}")
    for name, t0, t1 in rows:
        print(f"{name:<26} {1e9 * t0 / n:>19.1f} {1e9 * t1 / n:>11.1f} {t1 / t0:>6.2f}")


if __name__ == "__main__":
    main()
