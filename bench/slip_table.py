"""Small counter slips under strong dither-noise injection: the table of
docs/zero_latency_estimator.md section 8.3, reproduced.

    python bench/slip_table.py                       # seeds 1-6, slips of +-3, +-4, +-5 pulses
    python bench/slip_table.py --seeds 3 --slips -4  # one cell

Each record is ``simulate("noise_strong", seconds=4.0, seed=s, slip_samples=[10000],
slip_values=[v])`` (343 Hz, 4 kHz, a slip at 2.5 s), demodulated with the defaults (kalman-iq,
nothing configured). A cell is the largest |zero_lag - truth| in pulses from 5 ms (20 samples) after
the slip to the end, and in brackets how the read-error guard took it: ``found`` (its step detector
followed it as a slip), ``held`` (rejected, then followed as a jump) or ``through`` (neither). The
"no slip" column is the same record without the slip, over the same samples: the estimator's own
error there, the floor a slip's figure can reach. The issue's target is 1 pulse.
"""

from __future__ import annotations

import argparse

import numpy as np

from rlgdemod import demodulate
from rlgdemod.sim import simulate

SLIP_SAMPLE = 10000
FROM_SAMPLE = SLIP_SAMPLE + 20  # 5 ms at 4 kHz


def worst_after_slip(seed: int, pulses: int) -> tuple[float, str]:
    kw = {} if pulses == 0 else {"slip_samples": [SLIP_SAMPLE], "slip_values": [pulses]}
    rec = simulate("noise_strong", seconds=4.0, seed=seed, **kw)
    out = demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    guard = out.settings[0]["read_error_guard"]
    # a jump with nothing rejected is the step detector's find; a held slip is rejected first
    how = ("held" if guard["rejected"] else "found" if guard["jumps"] else "through")
    return float(np.abs(out.zero_lag - rec.truth)[FROM_SAMPLE:].max()), how


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5, 6])
    ap.add_argument("--slips", type=int, nargs="+", default=[3, -3, 4, -4, 5, -5],
                    help="slip sizes in pulses")
    args = ap.parse_args()
    print("max |error| in pulses from 5 ms after a slip at 2.5 s, noise_strong, 4 s, defaults")
    print(f"{'seed':>4}  {'no slip':>8}  " + "  ".join(f"{v:+d} pulses".rjust(17) for v in args.slips))
    for seed in args.seeds:
        clean, _ = worst_after_slip(seed, 0)
        cells = []
        for v in args.slips:
            worst, how = worst_after_slip(seed, v)
            cells.append(f"{worst:6.2f} ({how})".rjust(17))
        print(f"{seed:>4}  {clean:8.2f}  " + "  ".join(cells))


if __name__ == "__main__":
    main()
