"""The read-error guard's float build against its double build on fault records (issue 15).

    python bench/guard_precision.py [--save out.npz] [--compare before.npz] [--only NAME ...]
                                    [--field-seeds 20 21 ...] [--gyros default noise_strong]

Each record is simulated with the seed given (rlgdemod.sim) and demodulated as a user would
(``rlgdemod.demodulate(counts, fs, counter_bits, t)``: the default method, kalman-iq tuned on the
record, behind the guard; a few with another method, whose guard runs its own predictor), once with
``precision="double"`` and once with ``"float"``. Per record and precision: the error
``zero_lag - truth`` in pulses after the first second, RMS and max, leaving out each slip's sample
and the 19 after it (a slip's first sample is held: its output is the prediction, the slip's size
off; as tests/methods/test_robustness.py, from 5 ms after), and the guard's counts (held, read
errors, jumps, released, bridged). ``same`` says whether the float build's decisions are the
double build's: the same samples held (``rejected``) and the same counts.

``--field-seeds`` runs instead the cells of bench/field_sweep.py (each line's hardest magnitudes:
read errors, shocks, vibration, gaps) on the gyros of ``--gyros`` with those seeds.

``--save`` writes every output (zero_lag, fir, stripped, rejected, the counts and the threshold)
to an .npz; ``--compare`` reads one written by another build of the core (RLGDEMOD_CORE_DIR) and
says, per record, whether the double outputs are bit for bit the same and how far the float ones
moved (max |difference|, pulses).
"""

from __future__ import annotations

import argparse

import numpy as np

import rlgdemod
from rlgdemod.sim import simulate

COUNTS = ("rejected", "read_errors", "jumps", "released", "bridged")

#: name -> (scenario, seconds, seed, overrides, method)
RECORDS = {
    "read_errors s1": ("read_errors", 6.0, 1, {}, None),
    "read_errors s2": ("read_errors", 6.0, 2, {}, None),
    "read_errors s3": ("read_errors", 6.0, 3, {}, None),
    "read_errors 10-50 p s1": ("read_errors", 6.0, 1, {"read_error_pulses": [10.0, 50.0]}, None),
    "read_errors 60-100 p s3": ("read_errors", 6.0, 3, {"read_error_pulses": [60.0, 100.0]}, None),
    "read_errors 10000 p s20": ("static", 6.0, 20, {
        "read_errors": 4, "read_error_pulses": [10000.0, 10000.0], "motion": "sine",
        "amplitude_deg": 1.0, "freq_hz": 0.1}, None),
    "read_errors from 2^40 s3": ("read_errors", 4.0, 3, {"counter_bits": 64,
                                                          "counter_start": 2 ** 40}, None),
    "read_errors 2^35 p s1": ("read_errors", 4.0, 1, {
        "counter_bits": 64, "read_error_samples": [6000, 10000],
        "read_error_values": [2 ** 35, -(2 ** 35) - 3]}, None),
    "read_errors s2 kalman-paper": ("read_errors", 4.0, 2, {}, "kalman-paper"),
    "read_errors s2 fir": ("read_errors", 4.0, 2, {}, "fir"),
    "slips 5-100 p s1": ("slips", 6.0, 1, {"slip_pulses": [5, 100]}, None),
    "slips 5-100 p s2": ("slips", 6.0, 2, {"slip_pulses": [5, 100]}, None),
    "slips 5-100 p s3": ("slips", 6.0, 3, {"slip_pulses": [5, 100]}, None),
    "slip +3 static s1": ("static", 4.0, 1, {"slip_samples": [10000], "slip_values": [3]}, None),
    "slip -4 slow_tracking s2": ("slow_tracking", 4.0, 2, {"slip_samples": [10000],
                                                           "slip_values": [-4]}, None),
    "slip 2^30+7 from 2^40 s1": ("static", 4.0, 1, {
        "counter_bits": 64, "counter_start": 2 ** 40, "slip_samples": [10000],
        "slip_values": [2 ** 30 + 7]}, None),
    "noise_strong slip +3 s1": ("noise_strong", 4.0, 1, {"slip_samples": [10000],
                                                         "slip_values": [3]}, None),
    "noise_strong slip -5 s2": ("noise_strong", 4.0, 2, {"slip_samples": [10000],
                                                         "slip_values": [-5]}, None),
    "noise_strong slip +3 s9": ("noise_strong", 4.0, 9, {"slip_samples": [10000],
                                                         "slip_values": [3]}, None),
    "noise_strong slip -5 s11": ("noise_strong", 4.0, 11, {"slip_samples": [10000],
                                                           "slip_values": [-5]}, None),
    "noise_strong slip +6 s16": ("noise_strong", 4.0, 16, {"slip_samples": [10000],
                                                           "slip_values": [6]}, None),
    "shock +200 at rest s20": ("static", 10.0, 20, {
        "shocks": 2, "shock_rate_deg_s": 200.0, "shock_rise_ms": 5.0, "shock_hold_ms": 10.0},
        None),
    "shock +200 on 30 deg/s s21": ("static", 10.0, 21, {
        "shocks": 2, "shock_rate_deg_s": 200.0, "shock_rise_ms": 5.0, "shock_hold_ms": 10.0,
        "motion": "rate", "rate_deg_s": 30.0}, None),
    "shock s20 noise 0.8": ("shock", 10.0, 20, {"noise_injection": 0.8}, None),
    "dropped_samples s1": ("dropped_samples", 6.0, 1, {}, None),
    "field s1": ("field", 10.0, 1, {}, None),
}


def field_records(seeds, gyros) -> dict:
    """bench/field_sweep.py's hardest cells, as RECORDS."""
    from field_sweep import GYROS, LINES

    out = {}
    for line, (seconds, cells) in LINES.items():
        for label, hardest, kw in cells:
            if hardest:
                for gyro in gyros:
                    for seed in seeds:
                        out[f"{line} {label} {gyro} s{seed}"] = ("static", seconds, seed,
                                                                 {**GYROS[gyro], **kw}, None)
    return out


def run(name: str, precision: str):
    scenario, seconds, seed, kw, method = RECORDS[name]
    rec = simulate(scenario, seconds=seconds, seed=seed, **kw)
    extra = {} if method is None else {"method": method}
    out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                              t=rec.sample_numbers, precision=precision, **extra)
    return rec, out


def scored(rec) -> np.ndarray:
    """The samples scored: after the first second, less each slip's first 20 samples."""
    numbers = np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers
    keep = numbers >= rec.fs
    for k in np.atleast_1d(rec.params.get("slip_samples", [])):
        keep &= ~((numbers >= k) & (numbers < k + 20))
    return keep


def outputs(out) -> dict:
    g = out.settings[0]["read_error_guard"]
    arrays = {k: np.asarray(getattr(out, k)).copy() for k in ("zero_lag", "fir", "stripped")}
    arrays["rejected"] = np.asarray(out.rejected).copy()
    arrays["counts"] = np.array([g[k] for k in COUNTS], dtype=np.int64)
    arrays["threshold"] = np.array([g["threshold_pulses"]])
    return arrays


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--save")
    ap.add_argument("--compare")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--field-seeds", type=int, nargs="*")
    ap.add_argument("--gyros", nargs="*", default=["default", "noise_strong"])
    args = ap.parse_args()
    if args.field_seeds:
        RECORDS.clear()
        RECORDS.update(field_records(args.field_seeds, args.gyros))
    names = args.only or list(RECORDS)
    before = dict(np.load(args.compare)) if args.compare else None
    saved = {}
    width = max(28, max(map(len, names)))
    print(f"{'record':<{width}} {'double RMS':>10} {'max':>7}  {'float RMS':>9} {'max':>7}  "
          f"{'held/rd/jmp/rel/brg double':>26} {'float':>14} same"
          + ("  dbl bits  flt moved" if before else ""))
    for name in names:
        row, res = [], {}
        for prec in ("double", "float"):
            rec, out = run(name, prec)
            e = (np.asarray(out.zero_lag) - rec.truth)[scored(rec)]
            res[prec] = outputs(out)
            row.append((np.sqrt(np.mean(e * e)), np.abs(e).max()))
            for k, v in res[prec].items():
                saved[f"{name}|{prec}|{k}"] = v
        d, f = res["double"], res["float"]
        same = (np.array_equal(d["rejected"], f["rejected"])
                and np.array_equal(d["counts"], f["counts"]))
        line = (f"{name:<{width}} {row[0][0]:10.3f} {row[0][1]:7.3f}  {row[1][0]:9.3f} {row[1][1]:7.3f}"
                f"  {'/'.join(map(str, d['counts'])):>26} {'/'.join(map(str, f['counts'])):>14}"
                f" {'yes' if same else 'NO'}")
        if before is not None:
            bits = all(np.array_equal(before[f"{name}|double|{k}"], d[k], equal_nan=True)
                       for k in d)
            moved = max(np.nanmax(np.abs(before[f"{name}|float|{k}"] - f[k]))
                        for k in ("zero_lag", "fir", "stripped"))
            line += f"  {'same' if bits else 'DIFFER':>8}  {moved:9.2e}"
        print(line, flush=True)
    if args.save:
        np.savez_compressed(args.save, **saved)


if __name__ == "__main__":
    main()
