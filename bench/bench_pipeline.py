"""Samples per second of the C pipeline, side by side with baselines, in one run.

    python bench/bench_pipeline.py [--seconds 60] [--repeat 9]

Rows: the C zero-latency pipeline of the paper's method (double and float builds, through
demodulate(), including Python's validation), the resonator-IQ Kalman estimator (kalman-iq, the same
way), scipy.signal.lfilter on the same 81 taps (the FIR alone, compiled), the plain NumPy reference
of the whole method (on a short slice: it is slow), and each method of rlgdemod.compare's default
rows in the C core alone (rlgd_demod, without the yardstick FIR it does not need). The ratio column
compares each row
with the C pipeline. Timing is the best of --repeat runs; nothing here is asserted.

The last table times each method's two cores and lfilter in lockstep, block by block
(:func:`in_lockstep`): the host's speed swings by up to 2x within seconds here, which a best-of
over runs seconds apart puts into a ratio, and a round of a few ms does not. Its ratios are the
ones to read for "float at least as fast as double" and "kalman-iq at least as fast as lfilter".
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
import scipy.signal as sig

import rlgdemod
import rlgdemod.methods.registry
from bench_common import best_time, synthetic_record
from rlgdemod.api import method_settings
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS, design_filters
from rlgdemod.metrics import comparison as cmp
from rlgdemod.methods.reference import DEFAULT_KALMAN, zero_latency_reference


def guarded_iq_core(used: dict, fs: float, first_chunk: np.ndarray):
    """kalman-iq's C core as demodulate runs it: the estimator, the yardstick FIR and the
    read-error guard (with agility), built from a result's ``settings[0]`` (``used``) as
    rlgdemod.metrics.comparison.cost_core builds the bare estimator (which leaves the FIR and the
    guard out)."""
    spec = rlgdemod.methods.registry.get("kalman-iq")
    s = cmp._settings_as_used(spec, used)
    design = design_filters(fs, **{k: s[k] for k in DEFAULT_FILTER_SETTINGS})
    ctx = rlgdemod.methods.registry.AxisContext(
        fs=fs, design=design, settings={**design.settings, **method_settings(spec, s, 0)},
        precision=used["precision"], fir_combination=False, pickoff=False, yardstick=True,
        first_chunk=first_chunk)
    return spec.build(ctx)


def guarded_iq_ns(used: dict, fs: float, z: np.ndarray, repeat: int) -> float:
    """kalman-iq's C core as demodulate runs it (guarded_iq_core): best ns per sample over
    z[:COST_SAMPLES]."""
    m = min(z.size, cmp.COST_SAMPLES)
    core = guarded_iq_core(used, fs, z[:m])
    zz = np.ascontiguousarray(z[:m])
    out = [np.empty(m), np.empty(m), np.empty(m), np.empty((m, 2))]

    def run():
        core.reset()
        core.process(zz, None, *out)
    return 1e9 * best_time(run, 3 * repeat) / m


#: Lockstep timing (in_lockstep): samples per block and passes over the cost slice.
LOCKSTEP_BLOCK, LOCKSTEP_PASSES = 1 << 14, 8


def in_lockstep(cores: dict, z: np.ndarray, pk, fir_taps) -> dict:
    """Each core of ``cores`` ({"double": core, "float": core}) and scipy.signal.lfilter on the
    same taps, timed block by block in lockstep over ``z[:COST_SAMPLES]``: in each round every
    contestant processes the same block of ``LOCKSTEP_BLOCK`` samples (the cores streaming, as in
    use; their order rotating), ``LOCKSTEP_PASSES`` passes from a reset. A round takes a few ms,
    so its contestants see the host in one state (its speed swings by up to 2x within seconds,
    even on a quiet machine); the ratio of two contestants is the median over the rounds of
    their times' ratio, which that swing does not enter, and each one's own rate is its best
    round's. Returns {"rate": {name: samples/s}, "ratio": {(a, b): median of t_b / t_a}}."""
    m = min(z.size, cmp.COST_SAMPLES)
    zz = np.ascontiguousarray(z[:m])
    x = zz.astype(np.float64)
    pkk = None if pk is None else np.ascontiguousarray(pk[:m], dtype=np.float64)
    b = min(LOCKSTEP_BLOCK, m)  # a short record (a test's): one block of all of it
    out = [np.empty(b), np.empty(b), np.empty(b), np.empty((b, 2))]
    names = list(cores) + ["lfilter"]
    times = {name: [] for name in names}
    rounds = 0
    for _ in range(LOCKSTEP_PASSES):
        for core in cores.values():
            core.reset()
        for i in range(0, m - b + 1, b):
            order = names[rounds % len(names):] + names[:rounds % len(names)]
            for name in order:
                t0 = time.perf_counter()
                if name == "lfilter":
                    sig.lfilter(fir_taps, [1.0], x[i:i + b])
                else:
                    cores[name].process(zz[i:i + b], None if pkk is None else pkk[i:i + b], *out)
                times[name].append(time.perf_counter() - t0)
            rounds += 1
    t = {name: np.asarray(v) for name, v in times.items()}
    rate = {name: b / float(v.min()) for name, v in t.items()}
    ratio = {(a, c): float(np.median(t[c] / t[a])) for a in names for c in names if a != c}
    return {"rate": rate, "ratio": ratio}


def best_in_turn(ns_of, repeat: int) -> dict:
    """{"double": ns, "float": ns}: the least of ``repeat`` calls ``ns_of(build)`` per build, the
    two builds timed in turn, their order alternating. The host's speed drifts by tens of % within
    seconds here, and the runs of one build after all of the other's would put that drift into the
    float/double ratio."""
    best = {"double": float("inf"), "float": float("inf")}
    for k in range(repeat):
        for prec in (("double", "float") if k % 2 == 0 else ("float", "double")):
            best[prec] = min(best[prec], ns_of(prec))
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="record length, s at 4 kHz")
    ap.add_argument("--repeat", type=int, default=9,
                    help="best of this many runs (default 9: the float and double builds differ "
                         "by a few %%, and best of 3 still swung one row by 15 %% on a quiet "
                         "machine)")
    ap.add_argument("--reference-samples", type=int, default=20000)
    args = ap.parse_args()

    fs = 4000.0
    n = int(args.seconds * fs)
    counts, pickoff = synthetic_record(n, fs)
    d = design_filters(fs)

    rows = []
    paper = {"method": "kalman-paper", "dither_hz": 343.0}
    t = best_time(lambda: rlgdemod.demodulate(counts, fs=fs, **paper), args.repeat)
    rows.append(("C pipeline, double (demodulate)", n / t))
    t = best_time(lambda: rlgdemod.demodulate(counts, fs=fs, precision="float", **paper),
                  args.repeat)
    rows.append(("C pipeline, float (demodulate)", n / t))
    for prec in ("double", "float"):
        t = best_time(lambda: rlgdemod.demodulate(counts, fs=fs, method="kalman-iq", dither_hz=343.0,
                                                  tune=False, precision=prec), args.repeat)
        rows.append((f"kalman-iq, {prec} (demodulate)", n / t))
    # The default as a user calls it: dither found and noise tuned on the record's first 4 s
    # (44 candidate runs over 4 s, each behind the guard, against one FIR computed once: a fixed
    # start-up cost, large on a short record only).
    t = best_time(lambda: rlgdemod.demodulate(counts, fs=fs), args.repeat)
    rows.append(("kalman-iq default, configured + tuned (demodulate)", n / t))
    x = counts.astype(np.float64)
    t = best_time(lambda: sig.lfilter(d.fir_taps, [1.0], x), args.repeat)
    rows.append(("scipy.signal.lfilter, same 81 taps (FIR only)", n / t))
    m = min(args.reference_samples, n)
    t = best_time(lambda: zero_latency_reference(counts[:m], d.fir_taps, d.bandpass_sos,
                                                 DEFAULT_KALMAN), 1)
    rows.append((f"NumPy reference, whole method ({m} samples)", m / t))
    beside = []  # (label, double, float, lfilter) samples/s, for the second table
    lockstep = []  # (label, in_lockstep's result), for the third
    for label in list(cmp.DEFAULT_ROWS) + ["lms/pickoff", "rls/pickoff", "kalman/pickoff"]:
        method, zero_lag, with_pickoff = cmp.parse_label(label)
        spec = rlgdemod.methods.registry.get(method)
        zl = spec.fir_combination_default if zero_lag is None else zero_lag
        pk = pickoff if with_pickoff else None
        # the configuration a user gets (dither_hz given, as in the rows above), then its core
        # alone, in each build
        used = {prec: rlgdemod.demodulate(counts[:cmp.COST_SAMPLES], fs=fs, method=method,
                                          fir_combination=zl, precision=prec, dither_hz=343.0,
                                          pickoff=pk if pk is None else pk[:cmp.COST_SAMPLES],
                                          ).settings[0] for prec in ("double", "float")}
        best_ns = best_in_turn(lambda prec: cmp._cost_ns(method, used[prec], fs, pk, counts),
                               args.repeat)
        for prec in ("double", "float"):
            rows.append((f"C core alone: {label}, {prec}", 1e9 / best_ns[prec]))
        # lfilter again beside each method's pair: the machine is shared, its speed drifts
        t = best_time(lambda: sig.lfilter(d.fir_taps, [1.0], x[:cmp.COST_SAMPLES]), args.repeat)
        rows.append(("  scipy.signal.lfilter, same run", min(n, cmp.COST_SAMPLES) / t))
        beside.append((label, rows[-3][1], rows[-2][1], rows[-1][1]))
        lockstep.append((label, in_lockstep(
            {prec: cmp.cost_core(method, used[prec], fs, pk, counts) for prec in used},
            counts, pk, d.fir_taps)))
    # kalman-iq as rlgdemod runs it: estimator + yardstick FIR + guard (agility on), C alone
    used = {prec: rlgdemod.demodulate(counts[:cmp.COST_SAMPLES], fs=fs, method="kalman-iq",
                                      precision=prec, dither_hz=343.0, tune=False).settings[0]
            for prec in ("double", "float")}
    best_ns = best_in_turn(lambda prec: guarded_iq_ns(used[prec], fs, counts, 1), args.repeat)
    rates = [1e9 / best_ns["double"], 1e9 / best_ns["float"]]
    for prec, rate in zip(("double", "float"), rates):
        rows.append((f"C core, guarded pipeline: kalman-iq, {prec}", rate))
    t = best_time(lambda: sig.lfilter(d.fir_taps, [1.0], x[:cmp.COST_SAMPLES]), args.repeat)
    rows.append(("  scipy.signal.lfilter, same run", min(n, cmp.COST_SAMPLES) / t))
    beside.append(("kalman-iq, guarded pipeline", rates[0], rates[1], rows[-1][1]))
    lockstep.append(("kalman-iq, guarded pipeline", in_lockstep(
        {prec: guarded_iq_core(used[prec], fs, counts[:cmp.COST_SAMPLES]) for prec in used},
        counts, None, d.fir_taps)))
    c_rate = rows[0][1]
    print("load average (1, 5, 15 min):", " ".join(f"{v:.2f}" for v in os.getloadavg()),
          f"on {os.cpu_count()} CPUs")
    print(f"rlgdemod {rlgdemod.__version__} on {platform.machine()} ({platform.processor() or '?'}), "
          f"numpy {np.__version__}, scipy {__import__('scipy').__version__}; {n} samples at {fs:g} Hz")
    print(f"{'implementation':<50} {'samples/s':>14} {'C pipeline / this':>18}")
    # (the "C core alone" rows time at most compare.COST_SAMPLES samples, best of 3 inside)
    for name, rate in rows:
        print(f"{name:<50} {rate:>14,.0f} {c_rate / rate:>18.2f}")
    print()
    print("C core alone beside scipy.signal.lfilter on the same 81 taps (FIR only), timed right after "
          "each pair; M samples/s")
    print(f"{'method':<28} {'double':>8} {'float':>8} {'float/double':>13} {'lfilter':>8} "
          f"{'double/lfilter':>15} {'float/lfilter':>14}")
    for label, dbl, flt, lf in beside:
        print(f"{label:<28} {dbl / 1e6:>8.1f} {flt / 1e6:>8.1f} {flt / dbl:>13.2f} {lf / 1e6:>8.1f} "
              f"{dbl / lf:>15.2f} {flt / lf:>14.2f}")
    print()
    print(f"The same cores and lfilter in lockstep ({LOCKSTEP_BLOCK}-sample blocks, each round's "
          f"contestants back to back, {LOCKSTEP_PASSES} passes): best round's rate, M samples/s, "
          "and the median over rounds of each pair's speed ratio")
    print(f"{'method':<28} {'double':>8} {'float':>8} {'lfilter':>8} {'float/double':>13} "
          f"{'double/lfilter':>15} {'float/lfilter':>14}")
    for label, r in lockstep:
        rate, ratio = r["rate"], r["ratio"]
        print(f"{label:<28} {rate['double'] / 1e6:>8.1f} {rate['float'] / 1e6:>8.1f} "
              f"{rate['lfilter'] / 1e6:>8.1f} {ratio[('float', 'double')]:>13.2f} "
              f"{ratio[('double', 'lfilter')]:>15.2f} {ratio[('float', 'lfilter')]:>14.2f}")


if __name__ == "__main__":
    main()
