"""How fast each method forgets its starting state: a demodulator started n samples before sample
40000 of the paper's turntable (20 s, seed 1, 4 kHz) against the serial pass; the table in
docs/scaling.md.

    python bench/forgetting.py
    python bench/forgetting.py --seconds 12 --overlaps 1000 8000 --methods kalman-iq fir  # a part

Each method gets the settings configured from the record (the dither frequency found, kalman-iq's
tuned noise), given explicitly, so that both runs are the same demodulator. Printed: the largest
difference of zero_lag, fir and stripped after the warm-up / of the gains, pulses.
"""

import argparse

import numpy as np

import rlgdemod
from rlgdemod.sim.simulator import simulate

K0 = 40000
OVERLAPS = (100, 500, 1000, 2000, 4000, 8000, 16000, 32000)
METHODS = ("kalman-iq", "kalman-paper", "lms", "rls", "notch", "fir", "integer-period")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0,
                    help="the record's length, s (the start compared is sample 40000)")
    ap.add_argument("--overlaps", type=int, nargs="+", default=list(OVERLAPS),
                    help="warm-ups, samples (at most 40000)")
    ap.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS,
                    help="kalman-iq gives two rows, with and without tracking")
    args = ap.parse_args()
    if args.seconds * 4000.0 <= K0 or max(args.overlaps) > K0:
        ap.error(f"the record must be longer than {K0} samples and the warm-ups at most {K0}")
    rec = simulate("turntable", seconds=args.seconds, seed=1)
    z = np.asarray(rec.counts, dtype=np.int64)
    s = rlgdemod.demodulate(z, fs=rec.fs).settings[0]
    tuned = {k: s[k] for k in ("iq_q_body", "iq_q_phasor", "iq_q_envelope")}
    cases = [("kalman-iq", tuned), ("kalman-iq", {**tuned, "iq_track_gain": 0.0}),
             ("kalman-paper", {}), ("lms", {}), ("rls", {}), ("notch", {}), ("fir", {}),
             ("integer-period", {})]
    cases = [(m, extra) for m, extra in cases if m in args.methods]
    print("method, overlap n: angles / gains difference, pulses")
    for method, extra in cases:
        kw = dict(fs=rec.fs, method=method, dither_hz=s["dither_hz"], **extra)
        ser = rlgdemod.demodulate(z, **kw)
        row = []
        for n in args.overlaps:
            out = rlgdemod.Demodulator(**kw).process(z[K0 - n:])
            e = max(float(np.max(np.abs(getattr(out, f)[n:] - getattr(ser, f)[K0:])))
                    for f in ("zero_lag", "fir", "stripped"))
            g = np.abs(out.gains[n:] - ser.gains[K0:])
            eg = float(np.nanmax(g)) if np.isfinite(g).any() else 0.0
            row.append(f"{n}: {e:.1e} / {eg:.0e}")
        label = method + (" (no tracking)" if extra.get("iq_track_gain") == 0.0 else "")
        print(f"{label:28s} " + "  ".join(row))


if __name__ == "__main__":
    main()
