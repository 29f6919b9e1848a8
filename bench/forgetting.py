"""How fast each method forgets its starting state: a demodulator started n samples before sample
40000 of the paper's turntable (20 s, seed 1, 4 kHz) against the serial pass; the table in
docs/scaling.md.

    python bench/forgetting.py

Each method gets the settings configured from the record (the dither frequency found, kalman-iq's
tuned noise), given explicitly, so that both runs are the same demodulator. Printed: the largest
difference of zero_lag, fir and stripped after the warm-up / of the gains, pulses.
"""

import numpy as np

import rlgdemod
from rlgdemod.sim.simulator import simulate

K0 = 40000
OVERLAPS = (100, 500, 1000, 2000, 4000, 8000, 16000, 32000)


def main() -> None:
    rec = simulate("turntable", seconds=20.0, seed=1)
    z = np.asarray(rec.counts, dtype=np.int64)
    s = rlgdemod.demodulate(z, fs=rec.fs).settings[0]
    tuned = {k: s[k] for k in ("iq_q_body", "iq_q_phasor", "iq_q_envelope")}
    cases = [("kalman-iq", tuned), ("kalman-iq", {**tuned, "iq_track_gain": 0.0}),
             ("kalman-paper", {}), ("lms", {}), ("rls", {}), ("notch", {}), ("fir", {}),
             ("integer-period", {})]
    print("method, overlap n: angles / gains difference, pulses")
    for method, extra in cases:
        kw = dict(fs=rec.fs, method=method, dither_hz=s["dither_hz"], **extra)
        ser = rlgdemod.demodulate(z, **kw)
        row = []
        for n in OVERLAPS:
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
