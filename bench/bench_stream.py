"""The cost of one streaming call: Demodulator.process on short chunks, beside the C core's own time.

    python bench/bench_stream.py [--samples 4] [--calls 20000] [--method kalman-iq]

A Demodulator configured up front (dither_hz given, kalman-iq untuned) is fed --calls chunks of
--samples samples each, timing every call: the median and the 99th percentile, in microseconds,
for

* ``process(chunk)``: a new result per call;
* the binding alone: one ctypes call of the block function on kept addresses, declared with
  plain-address arguments on a handle of its own (the floor of any ctypes binding: what the Python
  around it adds is the difference);
* the C core's own time for the same samples: a 400 000-sample run through the same core, per
  sample, times --samples (no per-call cost at all).

The load average is printed first; on a shared machine the percentiles are the machine's as much
as the code's. Nothing is asserted.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import time

import numpy as np

import rlgdemod
from bench_common import synthetic_record


def percentiles(ts) -> tuple[float, float]:
    a = np.asarray(ts) * 1e6
    return float(np.median(a)), float(np.percentile(a, 99))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=4)
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--method", default="kalman-iq")
    a = ap.parse_args()
    fs, m = 4000.0, a.samples
    n = 4000 + a.calls * m
    counts = synthetic_record(max(n, 400_000), fs)[0]
    kw = {"tune": False} if a.method == "kalman-iq" else {}
    chunks = [counts[4000 + i * m:4000 + (i + 1) * m] for i in range(a.calls)]

    def stream():
        d = rlgdemod.Demodulator(fs=fs, method=a.method, dither_hz=343.0, **kw)
        res = d.process(counts[:4000 - m])
        res = d.process(counts[4000 - m:4000])
        ts, clock = [], time.perf_counter
        for c in chunks:
            t0 = clock()
            d.process(c)
            ts.append(clock() - t0)
        return ts, d

    rows = []
    ts, d = stream()
    rows.append(("Demodulator.process(chunk)", *percentiles(ts)))

    # the binding alone: the block function on kept addresses, on a handle of its own (its own
    # argtypes: the package's are left alone)
    core = d._channels[0].core
    obj = getattr(core, "_p", core)
    kind = type(obj).__name__
    lib = ctypes.CDLL(obj._lib._name)
    v, p, i64 = None, ctypes.c_void_p, ctypes.c_int64
    z = np.ascontiguousarray(counts[:m])
    outb = np.empty(6 * m)
    za, ob, st = z.ctypes.data, outb.ctypes.data, obj._state.copy()
    sa = st.ctypes.data
    if kind == "IQPipeline":
        fn = lib.rlgd_iqpipe_process
        fn.argtypes, fn.restype = [p, p, i64, p, p, p, p, p], v
        args = (sa, za, m, ob, ob + 8 * m, ob + 16 * m, ob + 24 * m, ob + 40 * m)
    elif kind == "Pipeline":
        fn = lib.rlgd_pipeline_process
        fn.argtypes, fn.restype = [p, p, i64, p, p, p, p], v
        args = (sa, za, m, ob, ob + 8 * m, ob + 16 * m, ob + 24 * m)
    else:
        fn = lib.rlgd_demod_process
        fn.argtypes, fn.restype = [p, p, p, i64, p, p, p, p], v
        args = (sa, za, None, m, ob, ob + 8 * m, ob + 16 * m, ob + 24 * m)
    ts, clock = [], time.perf_counter
    for _ in range(a.calls):
        t0 = clock()
        fn(*args)
        ts.append(clock() - t0)
    rows.append(("one ctypes call on kept addresses", *percentiles(ts)))

    # the C core itself, per sample, on a long run (best of 5)
    big = np.ascontiguousarray(counts[:400_000])
    outs = [np.empty(big.size), np.empty(big.size), np.empty(big.size), np.empty((big.size, 2))]
    best = float("inf")
    for _ in range(5):
        core.reset()
        t0 = time.perf_counter()
        core.process(big, None, *outs)
        best = min(best, time.perf_counter() - t0)
    c_us = best / big.size * m * 1e6

    print("load average (1, 5, 15 min):", " ".join(f"{v:.2f}" for v in os.getloadavg()),
          f"on {os.cpu_count()} CPUs")
    print(f"{a.method}, chunks of {m} samples, {a.calls} calls; microseconds per call")
    print(f"{'':42} {'median':>8} {'p99':>8}")
    for label, med, p99 in rows:
        print(f"{label:42} {med:8.2f} {p99:8.2f}")
    print(f"{'C core alone, same samples (long run)':42} {c_us:8.2f}")


if __name__ == "__main__":
    main()
