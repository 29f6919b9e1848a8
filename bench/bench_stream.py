"""The cost of one streaming call: Demodulator.process on short chunks, beside the C core's own time.

    python bench/bench_stream.py [--samples 4] [--calls 20000] [--method kalman-iq] [--repeats 3]

A Demodulator configured up front (dither_hz given, kalman-iq untuned) is fed --calls successive
chunks of --samples samples each, timing every call: the median and the 99th percentile, in
microseconds, for

* ``process(chunk)``: a new result per call;
* ``process(chunk, out=result)``: an earlier result's arrays reused (the core writes into them);
* the bound block call alone: the one ctypes call the fast path makes per chunk (the guarded core's
  block function on the kept buffers' addresses, Demodulator._fast.run), fed the same successive
  chunks: the floor of a ctypes binding, what the Python around it adds is the difference;
* the C core's own time for the same samples: a 400 000-sample run through the same guarded core in
  one call (best of 3, into outputs already written once), per sample, times --samples (no
  per-call cost at all).

Each row is also given as a ratio to the C core's time in the same run. The whole is repeated
--repeats times (each row: the run with the lowest median). The load average is printed first; on
a shared machine the percentiles are the machine's as much as the code's. Nothing is asserted.
"""

from __future__ import annotations

import argparse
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
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    fs, m = 4000.0, a.samples
    n = 4000 + a.calls * m
    counts = synthetic_record(max(n, 400_000), fs)[0]
    kw = {"tune": False} if a.method == "kalman-iq" else {}
    chunks = [counts[4000 + i * m:4000 + (i + 1) * m] for i in range(a.calls)]
    clock = time.perf_counter

    def started():
        d = rlgdemod.Demodulator(fs=fs, method=a.method, dither_hz=343.0, **kw)
        d.process(counts[:4000 - m])
        return d, d.process(counts[4000 - m:4000])

    def stream(reuse: bool):
        d, res = started()
        out = res if reuse else None
        ts = []
        for c in chunks:
            t0 = clock()
            d.process(c, out=out)
            ts.append(clock() - t0)
        return ts

    def bound_call():
        d, _ = started()
        fast = d._fast  # the fast path: its kept buffers and the bound block function
        buf, run = fast.buffers, fast.run
        at = buf.addresses(m)
        ts = []
        for c in chunks:
            buf.counts[:m] = c
            t0 = clock()
            run(m, *at)
            ts.append(clock() - t0)
        return ts

    def core_alone():
        d, _ = started()
        core = d._channels[0].core
        big = np.ascontiguousarray(counts[:400_000])
        # outputs written once before (no first-touch page faults in the timing), best of 3
        outs = [np.zeros(big.size), np.zeros(big.size), np.zeros(big.size),
                np.zeros((big.size, 2))]
        rejected = np.zeros(big.size, dtype=np.uint8)
        best = float("inf")
        for _ in range(3):
            core.reset()
            t0 = clock()
            core.process(big, None, *outs, rejected=rejected)
            best = min(best, clock() - t0)
        return best / big.size * m * 1e6

    labels = ("Demodulator.process(chunk)", "Demodulator.process(chunk, out=res)",
              "the bound block call alone (one ctypes call)")
    best: dict = {}
    c_us = float("inf")
    for _ in range(a.repeats):
        for label, run in zip(labels, (lambda: stream(False), lambda: stream(True), bound_call)):
            med, p99 = percentiles(run())
            if label not in best or med < best[label][0]:
                best[label] = (med, p99)
        c_us = min(c_us, core_alone())

    print("load average (1, 5, 15 min):", " ".join(f"{v:.2f}" for v in os.getloadavg()),
          f"on {os.cpu_count()} CPUs")
    print(f"{a.method}, chunks of {m} samples, {a.calls} calls, best of {a.repeats} runs; "
          f"microseconds per call")
    print(f"{'':46} {'median':>8} {'p99':>8} {'median/C':>9} {'p99/C':>7}")
    for label in labels:
        med, p99 = best[label]
        print(f"{label:46} {med:8.2f} {p99:8.2f} {med / c_us:9.1f} {p99 / c_us:7.1f}")
    print(f"{'C core alone, same samples (long run)':46} {c_us:8.2f}")


if __name__ == "__main__":
    main()
