"""The accuracy table of docs/zero_latency_estimator.md: both zero-latency methods on every scenario.

    python bench/accuracy_table.py [--seconds 6] [--seed 1] [--skip 2] [--only SCENARIO ...]

Columns: the paper's method, kalman-iq as configured by default, and kalman-iq with tune=False (its
untuned defaults, what a C user of design_iqkf(fs, f_d) gets).

Each record is rlgdemod.sim.simulator.simulate(name, seconds, seed, **overrides); each method gets only the
counts, fs and counter_bits (everything else is configured from the record). Error zero_lag - truth
after the first --skip seconds, pulses: RMS / max abs.
"""

from __future__ import annotations

import argparse

import numpy as np

import rlgdemod
from rlgdemod.sim.simulator import simulate

CASES = [("static", {}), ("slow_tracking", {}), ("fast_tracking", {}), ("high_rate", {}),
         ("turntable", {}), ("radar_scan", {}), ("noise_mild", {}), ("noise_strong", {}),
         ("harmonics", {}), ("dither_drift", {}), ("far_dither", {}), ("three_axes", {}),
         ("static", {"dither_hz": 200.0}), ("static", {"dither_hz": 800.0}),
         ("fast_tracking", {"dither_hz": 250.0}), ("noise_strong", {"dither_hz": 700.0}),
         ("lock_in", {}), ("counter_wrap", {}),
         # at rest through the 4 s tuning window, then the turntable steps (200 deg/s^2), and
         # scan-like +-90 deg/s reversals at 400 deg/s^2
         ("turntable", {"static_s": 4.5}),
         ("turntable", {"static_s": 4.5, "accel_deg_s2": 400.0,
                        "turntable_rates_deg_s": [90.0, -90.0, 90.0, -90.0, 90.0],
                        "turntable_step_s": 0.5}),
         # the radar scan on a gyro with drive noise injection: manoeuvres and dither jumps at once
         ("radar_scan", {"noise_injection": 0.2}), ("radar_scan", {"noise_injection": 0.8}),
         # issue 10: two 200 deg/s shocks (5 ms edges) at rest; angular vibration on tracking
         ("shock", {}), ("vibration", {}), ("vibration_band", {}),
         ("vibration", {"vibration_pulses": 30.0, "vibration_hz": [150.0]})]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip", type=float, default=2.0, help="settling span left out, s")
    ap.add_argument("--only", nargs="+", metavar="SCENARIO", help="these scenarios' rows only")
    args = ap.parse_args()
    methods = (("kalman-paper", {}), ("kalman-iq", {}), ("kalman-iq", {"tune": False}))
    print(f"seconds={args.seconds:g} seed={args.seed} error after {args.skip:g} s, pulses RMS / max")
    print(f"{'scenario':<14} {'overrides':<20} " + " ".join(f"{m + (' tune=False' if x else ''):>28}" for m, x in methods))
    for name, kw in CASES:
        if args.only and name not in args.only:
            continue
        rec = simulate(name, seconds=args.seconds, seed=args.seed, **kw)
        k0 = int(args.skip * rec.fs)
        cells = []
        for m, x in methods:
            out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method=m, counter_bits=rec.counter_bits,
                                      **x)
            e = out.zero_lag[k0:] - rec.truth[k0:]
            rms = np.atleast_1d(np.sqrt(np.mean(e * e, axis=0)))
            peak = np.atleast_1d(np.max(np.abs(e), axis=0))
            cells.append(" ".join(f"{a:.3f}" for a in rms) + " / " + " ".join(f"{b:.2f}" for b in peak))
        label = ",".join(f"{k}={v:g}" for k, v in kw.items() if not isinstance(v, list))
        print(f"{name:<14} {label:<20} " + " ".join(f"{c:>28}" for c in cells))


if __name__ == "__main__":
    main()
