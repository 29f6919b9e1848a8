"""Many short gaps, as a logger drops them: the default estimator across hundreds of them.

    python bench/logger_gaps.py [--seeds 1 2] [--seconds 6] [--motions rest tracking turntable]

Each record is ``simulate("static", seconds, seed, drop_samples=..., drop_lengths=...)`` on a motion
(at rest, fast sine tracking 5 deg at 1 Hz, or bench/field_sweep.py's turntable), its gaps at random
places from 1.05 s on (a seeded draw on a grid twice the longest gap apart, so that no two touch),
demodulated as a user would: ``rlgdemod.demodulate(counts, fs, counter_bits, t=sample_numbers)``,
nothing else configured. A row: the gaps (how many, their lengths in samples), the share of samples
missing, and per seed the RMS and max of ``zero_lag - sensed()`` in pulses from 1 s on, every given
sample included (also those right after a gap, which issue 10's target leaves out for 10 ms), with
what the read-error guard did (samples rejected, jumps followed: both 0 on a record without faults)
and the seconds ``demodulate`` took. The first row of each motion is the same record without gaps.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import rlgdemod
from field_sweep import FAST_TRACKING, TURNTABLE  # bench/field_sweep.py's motions
from rlgdemod.sim import simulate

FS = 4000.0
MOTIONS = {"rest": {}, "tracking": FAST_TRACKING, "turntable": TURNTABLE}

#: (how many gaps, shortest, longest in samples)
GAPS = [(0, 0, 0), (200, 1, 3), (600, 1, 5), (2000, 1, 2), (60, 10, 20)]

FIRST_GAP_SAMPLE = 4200  # 1.05 s: the tuning window's first second without gaps


def gap_overrides(count: int, shortest: int, longest: int, seconds: float, seed: int) -> dict:
    """``drop_samples`` and ``drop_lengths`` of ``count`` gaps, none touching another."""
    if count == 0:
        return {}
    rng = np.random.default_rng(seed)
    slots = np.arange(FIRST_GAP_SAMPLE, int(seconds * FS) - 2 * longest, max(8, 2 * longest))
    if slots.size < count:
        raise SystemExit(f"{count} gaps of up to {longest} samples do not fit in {seconds:g} s")
    starts = np.sort(rng.choice(slots, size=count, replace=False))
    lengths = rng.integers(shortest, longest + 1, size=count)
    return {"drop_samples": [int(a) for a in starts], "drop_lengths": [int(v) for v in lengths]}


def measure(motion: str, gaps: tuple, seconds: float, seed: int) -> dict:
    rec = simulate("static", seconds=seconds, seed=seed, **MOTIONS[motion],
                   **gap_overrides(*gaps, seconds, seed))
    t0 = time.perf_counter()
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                              t=rec.sample_numbers)
    took = time.perf_counter() - t0
    numbers = np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers
    e = (out.zero_lag - rec.sensed())[numbers >= int(rec.fs)]
    guard = out.settings[0]["read_error_guard"]
    return {"rms": float(np.sqrt(np.mean(e * e))), "max": float(np.abs(e).max()),
            "missing": 1.0 - len(rec) / (seconds * FS), "rejected": int(sum(out.n_rejected)),
            "jumps": int(guard["jumps"]), "seconds": took}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--motions", nargs="+", choices=list(MOTIONS), default=list(MOTIONS))
    ap.add_argument("--gaps", type=int, nargs="+", help="rows of GAPS to run (by index)")
    args = ap.parse_args()
    rows = [GAPS[i] for i in args.gaps] if args.gaps else GAPS
    print(f"demodulate(counts, fs, counter_bits, t=sample_numbers), nothing configured; "
          f"zero_lag - sensed() after 1 s, pulses, every given sample; seeds "
          f"{' '.join(map(str, args.seeds))}, {args.seconds:g} s")
    print(f"{'motion':<10} {'gaps':>5} {'length':>7} {'missing':>8}  "
          + "  ".join(f"{'seed ' + str(s) + ': RMS / max':>20} {'rej':>3} {'jmp':>3} {'s':>5}"
                      for s in args.seeds), flush=True)
    for motion in args.motions:
        for gaps in rows:
            figs = [measure(motion, gaps, args.seconds, seed) for seed in args.seeds]
            length = "-" if gaps[0] == 0 else f"{gaps[1]}-{gaps[2]}"
            print(f"{motion:<10} {gaps[0]:>5} {length:>7} {figs[0]['missing']:>7.1%}  "
                  + "  ".join(f"{f['rms']:>12.3f} / {f['max']:<5.2f} {f['rejected']:>3} "
                              f"{f['jumps']:>3} {f['seconds']:>5.2f}" for f in figs), flush=True)


if __name__ == "__main__":
    main()
