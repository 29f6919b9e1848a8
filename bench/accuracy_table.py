"""The accuracy table of docs/zero_latency_estimator.md: both zero-latency methods on every scenario.

    python bench/accuracy_table.py [--seconds 6] [--seed 1] [--skip 2] [--only SCENARIO ...]
                                   [--no-guard] [--rejected]

Columns: the paper's method, kalman-iq as configured by default, and kalman-iq with tune=False (its
untuned defaults, what a C user of design_iqkf(fs, f_d) gets).

Each record is rlgdemod.sim.simulator.simulate(name, seconds, seed, **overrides); each method gets only the
counts, fs and counter_bits (everything else is configured from the record). Error zero_lag - truth
after the first --skip seconds, pulses: RMS / max abs.

The field rows (issue 10: read errors, slips, dropped samples, shocks, vibration) pass the record's
sample numbers as ``t``; on them the error leaves out what the targets leave out: the 5 ms after
each slip began and the 10 ms after each gap (the read errors' samples are kept: the target is every
sample). ``--rejected`` adds, to each cell, the samples the read-error guard rejected;
``--no-guard`` runs every method without it (the figures before it, in the same run).
"""

from __future__ import annotations

import argparse

import numpy as np

import rlgdemod
from rlgdemod.metrics.table import format_error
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
         # field faults (issue 10)
         ("read_errors", {}), ("read_errors", {"motion": "turntable", "accel_deg_s2": 200.0}), ("slips", {}),
         ("dropped_samples", {}), ("shock", {}), ("vibration", {}), ("vibration_band", {}),
         ("field", {}), ("vibration", {"vibration_pulses": 30.0, "vibration_hz": [150.0]})]


def scored(rec) -> np.ndarray:
    """The samples the error is measured on (by sample number): all but the 5 ms after each slip
    began and the 10 ms after each gap (the targets of issue 10 start there)."""
    numbers = np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers
    keep = np.ones(len(rec), dtype=bool)
    p = rec.params
    slips = p.get("slip_samples") or []
    for k in (x for axis in slips for x in (axis if isinstance(axis, list) else [axis])):
        keep &= ~((numbers >= k) & (numbers < k + int(0.005 * rec.fs)))
    for k, length in zip(p.get("drop_samples") or [], p.get("drop_lengths") or []):
        keep &= ~((numbers >= k) & (numbers < k + length + int(0.010 * rec.fs)))
    return keep


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip", type=float, default=2.0, help="settling span left out, s")
    ap.add_argument("--only", nargs="+", metavar="SCENARIO", help="these scenarios' rows only")
    ap.add_argument("--no-guard", action="store_true", help="every method without the guard")
    ap.add_argument("--rejected", action="store_true", help="add the guard's rejected samples")
    args = ap.parse_args()
    methods = (("kalman-paper", {}), ("kalman-iq", {}), ("kalman-iq", {"tune": False}))
    print(f"seconds={args.seconds:g} seed={args.seed} error after {args.skip:g} s, pulses RMS / max")
    print(f"{'scenario':<14} {'overrides':<20} " + " ".join(f"{m + (' tune=False' if x else ''):>28}" for m, x in methods))
    for name, kw in CASES:
        if args.only and name not in args.only:
            continue
        rec = simulate(name, seconds=args.seconds, seed=args.seed, **kw)
        numbers = np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers
        keep = scored(rec) & (numbers >= int(args.skip * rec.fs))
        cells = []
        for m, x in methods:
            out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method=m, counter_bits=rec.counter_bits,
                                      t=rec.sample_numbers, guard=not args.no_guard, **x)
            cell = format_error(out.zero_lag[keep] - rec.truth[keep])
            if args.rejected:
                cell += f" [{sum(out.n_rejected)}]"
            cells.append(cell)
        label = ",".join(f"{k}={v:g}" if not isinstance(v, str) else f"{k}={v}"
                         for k, v in kw.items() if not isinstance(v, list))
        print(f"{name:<14} {label:<20} " + " ".join(f"{c:>28}" for c in cells))


if __name__ == "__main__":
    main()
