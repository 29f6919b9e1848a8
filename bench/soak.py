"""Soak test: the streaming Demodulator on a long simulated record, every method, one and three gyros.

    python bench/soak.py [--hours 24] [--fs 4000] [--chunk 262144] [--methods all] [--json FILE]

The record is generated chunk by chunk (never whole): each gyro turns at a constant rate plus a slow
sinusoidal manoeuvre, with its own dither (343, 379, 411 Hz; 500, 450, 420 pulses, the amplitude
wandering by 2 %), read by an integer pulse counter; its true angle is known in closed form. Every
method's Demodulator (one gyro, and three gyros in one Demodulator with per-axis dither_hz) is fed
the same chunks; nothing of the output is kept but running statistics:

- memory: the process's resident set (VmRSS) after each chunk; growth is the last sample against
  the one after the warm-up (the first 2 % of the record, at least 2 chunks);
- drift: each method's error against the truth (zero_lag(k) - theta(t_k - lag), with lag the
  method's own: the FIR's delay for fir, half a period for integer-period, 0 for the zero-latency
  methods), averaged over windows of --window-s seconds; drift is the largest distance of a
  window's mean from the first window's, pulses;
- every output finite; the recoveries (a stripper re-initialised after blowing up) counted.

Prints one row per method and axis count, and the verdicts against the issue's bounds (RSS growth
< 5 %, drift < 1 pulse, no NaN); exit status 1 when a bound is missed. ``--hours 0.01`` is the
short run tests/test_soak.py does; the full 24 h takes some tens of minutes of one core.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np

import rlgdemod

# every method with its default output, and the strippers that default to stripping alone also in
# the paper's zero-latency combination ("+zl": fir_combination=True)
METHODS = ("kalman-iq", "kalman-paper", "fir", "integer-period", "lms", "rls", "notch", "lms+zl",
           "rls+zl", "notch+zl")
DITHER_HZ = (343.0, 379.0, 411.0)
DITHER_PULSES = (500.0, 450.0, 420.0)
RATE_PPS = (120.0, -75.0, 40.0)       # constant body rate, pulses/s
MANOEUVRE = (2000.0, 1500.0, 800.0)   # slow sinusoidal manoeuvre, pulses
MANOEUVRE_S = (600.0, 450.0, 900.0)   # its period, s


def rss_bytes() -> int:
    """The process's resident set size now (VmRSS), bytes; 0 where /proc is not available."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def truth(axis: int, t: np.ndarray) -> np.ndarray:
    """The true angle of gyro `axis` at times t (s), pulses."""
    return RATE_PPS[axis] * t + MANOEUVRE[axis] * np.sin(2 * np.pi * t / MANOEUVRE_S[axis])


def counts_chunk(axis: int, start: int, n: int, fs: float) -> np.ndarray:
    """Counter readings of gyro `axis`, samples start .. start + n - 1 (int64, pulses)."""
    k = np.arange(start, start + n, dtype=np.float64)
    t = k / fs
    amp = DITHER_PULSES[axis] * (1.0 + 0.02 * np.sin(2 * np.pi * t / 3600.0 + axis))
    dither = amp * np.sin(2 * np.pi * DITHER_HZ[axis] * t + 0.7 * axis)
    return np.floor(truth(axis, t) + dither + 0.5).astype(np.int64)


class Tally:
    """Running error statistics of one Demodulator, per axis, in windows of `window` samples."""

    def __init__(self, name: str, axes: int, lags: list, window: int, fs: float):
        self.name, self.axes, self.lags, self.window, self.fs = name, axes, lags, window, fs
        self.sums = np.zeros(axes)
        self.n_in = 0
        self.first = None      # the first complete window's mean error, per axis
        self.drift = np.zeros(axes)
        self.worst_abs = np.zeros(axes)
        self.nonfinite = 0
        self.seconds = 0.0

    def add(self, start: int, zl: np.ndarray, other: tuple) -> None:
        zl = zl.reshape(len(zl), self.axes)
        for a in (zl, *other):
            self.nonfinite += int(np.count_nonzero(~np.isfinite(a)))
        k = np.arange(start, start + len(zl), dtype=np.float64)
        err = np.stack([zl[:, i] - truth(i, (k - self.lags[i]) / self.fs)
                        for i in range(self.axes)], axis=1)
        # skip the start-up (filters filling, kalman-iq converging): the first window is the
        # reference, from 10 s on
        skip = int(10 * self.fs)
        pos = 0
        while pos < len(err):
            g = start + pos
            if g < skip:
                pos += skip - g
                continue
            take = min(self.window - self.n_in, len(err) - pos)
            block = err[pos:pos + take]
            self.sums += block.sum(axis=0)
            self.worst_abs = np.maximum(self.worst_abs, np.abs(block).max(axis=0))
            self.n_in += take
            pos += take
            if self.n_in == self.window:
                mean = self.sums / self.window
                if self.first is None:
                    self.first = mean
                else:
                    self.drift = np.maximum(self.drift, np.abs(mean - self.first))
                self.sums[:] = 0
                self.n_in = 0


def lag_of(method: str, fs: float, delay: int, dither_hz: float) -> float:
    """How late the method's zero_lag output is, samples: the FIR alone and the notch's strip-then-
    filter by the FIR's delay, the moving average by half a period, the rest not at all."""
    if method in ("fir", "notch"):
        return float(delay)
    if method == "integer-period":
        return fs / dither_hz / 2.0
    return 0.0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=24.0, help="record length, hours")
    ap.add_argument("--fs", type=float, default=4000.0, help="sample rate, Hz")
    ap.add_argument("--chunk", type=int, default=1 << 18, help="samples per chunk")
    ap.add_argument("--window-s", type=float, default=None,
                    help="drift window, s (default: a tenth of the record, at most 3600)")
    ap.add_argument("--methods", default="all", help="comma list (default: every method)")
    ap.add_argument("--axes", default="1,3", help="gyro counts to run, comma list (1 and/or 3)")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    ap.add_argument("--progress", type=float, default=60.0, help="print progress every N s")
    args = ap.parse_args(argv)

    fs = args.fs
    n_total = int(round(args.hours * 3600 * fs))
    window_s = args.window_s or min(3600.0, max(args.hours * 3600 / 10, 1.0))
    window = max(int(window_s * fs), 1)
    methods = METHODS if args.methods == "all" else tuple(args.methods.split(","))
    axes_list = [int(a) for a in args.axes.split(",")]
    first_chunk = max(args.chunk, int(5 * fs))  # kalman-iq tunes on its first 4 s, as the CLI

    demods, tallies, recs = [], [], []
    for axes in axes_list:
        for m in methods:
            dither = list(DITHER_HZ[:axes]) if axes > 1 else DITHER_HZ[0]
            name, combined = (m[:-3], True) if m.endswith("+zl") else (m, None)
            d = rlgdemod.Demodulator(fs=fs, method=name, n_gyros=axes, dither_hz=dither,
                                     fir_combination=combined)
            demods.append((m, axes, d))
            tallies.append(None)
            recs.append(0)

    rss = []
    t0 = time.perf_counter()
    last_print = t0
    start = 0
    chunk_i = 0
    # SIGINT or SIGTERM ends the run early with the figures of what was done (stated as such)
    import signal

    stop = {"now": False}

    def on_signal(signum, frame):
        stop["now"] = True

    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, on_signal)
    while start < n_total and not stop["now"]:
        n = min(first_chunk if start == 0 else args.chunk, n_total - start)
        gyros = [counts_chunk(i, start, n, fs) for i in range(max(axes_list))]
        for j, (m, axes, d) in enumerate(demods):
            c = gyros[0] if axes == 1 else np.stack(gyros[:axes], axis=1)
            tt = time.perf_counter()
            out = d.process(c)
            if tallies[j] is None:  # each axis late by its own lag (integer-period: its period)
                tallies[j] = Tally(m, axes, [lag_of(m, fs, out.delay, DITHER_HZ[i])
                                             for i in range(axes)], window, fs)
            tal = tallies[j]
            tal.add(start, out.zero_lag, (out.fir, out.stripped))
            tal.seconds += time.perf_counter() - tt
            recs[j] = sum(int(s.get("recoveries", 0) or 0) for s in out.settings
                          if isinstance(s, dict))
            del out
        start += n
        chunk_i += 1
        rss.append((start, rss_bytes()))
        now = time.perf_counter()
        if now - last_print >= args.progress:
            last_print = now
            print(f"  {start / fs / 3600:.2f} h of {args.hours:g} h, RSS {rss[-1][1] / 2**20:.1f} MiB, "
                  f"{now - t0:.0f} s", flush=True)

    if stop["now"]:
        print(f"soak: stopped early by a signal after {start / fs / 3600:.3f} h of the "
              f"{args.hours:g} h asked: the figures below are for that length", flush=True)
        args.hours = start / fs / 3600
        n_total = start
    warm = max(2, int(0.02 * len(rss)))
    base = rss[min(warm, len(rss) - 1)][1]
    growth = (rss[-1][1] - base) / base if base else 0.0
    peak = max(r for _, r in rss) if rss else 0
    elapsed = time.perf_counter() - t0

    print(f"soak: {args.hours:g} h at {fs:g} Hz ({n_total} samples per gyro) in {len(rss)} chunks, "
          f"{elapsed:.0f} s wall; drift windows of {window_s:g} s")
    print(f"RSS after warm-up {base / 2**20:.1f} MiB, at the end {rss[-1][1] / 2**20:.1f} MiB "
          f"(growth {100 * growth:+.2f} %), peak {peak / 2**20:.1f} MiB")
    print(f"{'method':16s} {'gyros':>5s} {'drift (pulses)':>22s} {'worst |err|':>14s} "
          f"{'non-finite':>10s} {'recoveries':>10s} {'C+Py s':>8s}")
    rows = []
    ok = growth < 0.05
    for (m, axes, _), tal, rec in zip(demods, tallies, recs):
        drift = " ".join(f"{v:.3f}" for v in tal.drift)
        worst = max(tal.worst_abs)
        print(f"{m:16s} {axes:5d} {drift:>22s} {worst:14.1f} {tal.nonfinite:10d} {rec:10d} "
              f"{tal.seconds:8.1f}")
        rows.append({"method": m, "gyros": axes, "drift_pulses": tal.drift.tolist(),
                     "worst_abs_error_pulses": float(worst), "nonfinite": tal.nonfinite,
                     "recoveries": rec, "seconds": tal.seconds,
                     "windows": tal.first is not None})
        ok &= bool(tal.nonfinite == 0 and np.all(tal.drift < 1.0))
    print(f"verdict: RSS growth {'<' if growth < 0.05 else '>='} 5 %, "
          f"drift {'<' if all(np.all(r['drift_pulses'] < np.array(1.0)) for r in rows) else '>='} "
          f"1 pulse, non-finite outputs {sum(r['nonfinite'] for r in rows)}: "
          f"{'PASS' if ok else 'FAIL'}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"hours": args.hours, "fs": fs, "samples_per_gyro": n_total,
                       "rss_base_bytes": base, "rss_end_bytes": rss[-1][1], "rss_peak_bytes": peak,
                       "rss_growth": growth, "rss_samples": rss[:: max(1, len(rss) // 200)],
                       "window_s": window_s, "wall_s": elapsed, "rows": rows, "pass": ok}, fh,
                      indent=1)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
