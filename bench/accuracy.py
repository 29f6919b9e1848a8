"""Accuracy of the zero-latency output against the simulator's truth, scenario by scenario.

    python bench/accuracy.py [--seconds 6] [--seed 1] [--settle 2] [--method kalman] [scenario ...]

Error = zero_lag - truth after the first --settle seconds, in pulses (and arcsec at the scenario's
pulse size), for every named scenario of rlgdemod.simulate (or those given). Nothing is asserted:
the tests check the targets; this prints the numbers for notes and the README.
"""

from __future__ import annotations

import argparse

import numpy as np

import rlgdemod
from rlgdemod.simulate import list_scenarios, simulate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenarios", nargs="*")
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--settle", type=float, default=2.0, help="seconds excluded at the start")
    ap.add_argument("--method", default="kalman")
    args = ap.parse_args()
    names = args.scenarios or list(list_scenarios())
    print(f"method {args.method}, {args.seconds:g} s per record, seed {args.seed}, "
          f"error after {args.settle:g} s")
    print(f"{'scenario':<16} {'axes':>4} {'RMS pulses':>11} {'max pulses':>11} {'RMS arcsec':>11}")
    for name in names:
        rec = simulate(name, seconds=args.seconds, seed=args.seed)
        settings = {}
        if np.ndim(rec.params["dither_hz"]) or rec.params["dither_hz"] != 343.0:
            settings["dither_hz"] = rec.params["dither_hz"]
            lowest = float(np.min(rec.params["dither_hz"]))
            if lowest <= 320.0:
                settings["fir_stop_hz"] = lowest - 30.0
        out = rlgdemod.demodulate(rec.counts, fs=rec.fs, method=args.method,
                                  counter_bits=rec.counter_bits, **settings)
        start = int(args.settle * rec.fs)
        err = (out.zero_lag - rec.truth)[start:]
        rms = float(np.sqrt(np.mean(err ** 2)))
        print(f"{name:<16} {1 if err.ndim == 1 else err.shape[1]:>4} {rms:>11.3f} "
              f"{float(np.abs(err).max()):>11.2f} {rms * rec.params['pulse_arcsec']:>11.3f}")


if __name__ == "__main__":
    main()
