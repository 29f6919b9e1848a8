"""Scaling on Dask, as ratios measured in one run: a fleet on 1 and 2 workers, one long record in
parallel segments against the serial stream, and the per-task overhead that docs/scaling.md's
model of a large cluster starts from.

    python bench/bench_scale.py                    # 8 x 60 s fleet, a 1 h record, 2 workers
    python bench/bench_scale.py --fleet-files 2 --fleet-seconds 3 --long-seconds 20 --tasks 20

Records: synthetic dithered counts (343 Hz, 500 pulses, a slow rate and a random-walk angle, one
seed per record), int64 .npy at 4 kHz, demodulated with the defaults (kalman-iq, configured from
each record). The fleet goes through ``rlgdemod batch`` (demod + metrics per file) on a
LocalCluster of N single-threaded worker processes, started before the clock; the long record
through :func:`rlgdemod.dask.demodulate` (segments written by the workers into memory-mapped .npy
files) against the serial stream (one Demodulator, the same first chunk, written into the same kind
of files). The load average is printed before and after: on a shared machine the ratios are what
the other users left.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import rlgdemod
import rlgdemod.dask as rdask
from rlgdemod.cli import main as cli_main

FS = 4000.0


def record(seconds: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    n = int(seconds * FS)
    k = np.arange(n)
    angle = 0.02 * k + np.cumsum(rng.standard_normal(n)) * 0.005
    dither = 500.0 * np.sin(2 * np.pi * 343.0 * k / FS + rng.uniform(0, 2 * np.pi))
    return np.floor(angle + dither + rng.uniform()).astype(np.int64)


def cluster(n: int):
    from distributed import Client, LocalCluster

    t = time.perf_counter()
    c = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                     silence_logs=logging.ERROR)
    client = Client(c)
    return c, client, time.perf_counter() - t


def fleet(folder: Path, files: int, seconds: float, workers: int) -> tuple[float, float]:
    c, client, start = cluster(workers)
    try:
        out = folder / f"out{workers}"
        t = time.perf_counter()
        rc = cli_main(["batch", str(folder / "fleet"), "--fs", "4000", "-o", str(out), "--scheduler",
                       c.scheduler_address, "--force", "-q"])
        wall = time.perf_counter() - t
        if rc != 0:
            sys.exit(f"batch failed with status {rc}")
    finally:
        client.close()
        c.close()
    return wall, start


def task_overhead(client, n: int) -> tuple[float, float]:
    """Seconds per task: submitted all at once (throughput) and one at a time (round trip)."""
    def noop(i):
        return i

    t = time.perf_counter()
    futs = [client.submit(noop, i, pure=False) for i in range(n)]
    client.gather(futs)
    batch = (time.perf_counter() - t) / n
    trips = []
    for i in range(min(n, 50)):
        t = time.perf_counter()
        client.submit(noop, i, pure=False).result()
        trips.append(time.perf_counter() - t)
    return batch, statistics.median(trips)


def serial_long(path: Path, out: Path, segment: int, configure: int, **settings) -> float:
    """The serial stream: one Demodulator, configured on the same first chunk, into memory-mapped
    .npy outputs (what the parallel run writes)."""
    t = time.perf_counter()
    x = np.load(path, mmap_mode="r")
    n = x.shape[0]
    out.mkdir(exist_ok=True)
    arrays = {f: np.lib.format.open_memmap(out / f"{f}.npy", mode="w+", dtype=np.float64,
                                           shape=(n, 2) if f == "gains" else (n,))
              for f in ("zero_lag", "fir", "stripped", "gains")}
    first = min(n, configure)
    demod = rlgdemod.Demodulator(fs=FS, n_gyros=1, whole_record=first >= n, **settings)
    demod.configure(np.asarray(x[:first]))
    b = 0
    while b < n:
        e = min(n, b + (first if b == 0 else segment))
        res = demod.process(np.asarray(x[b:e]))
        for f, a in arrays.items():
            a[b:e] = getattr(res, f)
        b = e
    for a in arrays.values():
        a.flush()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleet-files", type=int, default=8)
    ap.add_argument("--fleet-seconds", type=float, default=60.0)
    ap.add_argument("--long-seconds", type=float, default=3600.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tasks", type=int, default=500, help="no-op tasks for the overhead")
    ap.add_argument("--segment-samples", type=int, default=None,
                    help="default: rlgdemod.dask's (2^20, or 12 overlaps when longer)")
    args = ap.parse_args()
    load0 = os.getloadavg()
    print(f"machine: {os.cpu_count()} cores, load average {load0[0]:.2f} {load0[1]:.2f} "
          f"{load0[2]:.2f} (1, 5, 15 min) at the start")
    with tempfile.TemporaryDirectory(prefix="rlgdemod-bench-scale-") as tmp:
        tmp = Path(tmp)
        (tmp / "fleet").mkdir()
        for i in range(args.fleet_files):
            np.save(tmp / "fleet" / f"rec{i:03d}.npy", record(args.fleet_seconds, i))
        t1, s1 = fleet(tmp, args.fleet_files, args.fleet_seconds, 1)
        tn, sn = fleet(tmp, args.fleet_files, args.fleet_seconds, args.workers)
        samples = args.fleet_files * args.fleet_seconds * FS
        print(f"fleet, {args.fleet_files} records x {args.fleet_seconds:g} s (rlgdemod batch: demod "
              f"+ metrics per file):")
        print(f"  1 worker:  {t1:8.2f} s  {samples / t1 / 1e6:6.2f} M samples/s   (cluster start "
              f"{s1:.1f} s, not counted)")
        print(f"  {args.workers} workers: {tn:8.2f} s  {samples / tn / 1e6:6.2f} M samples/s   "
              f"(cluster start {sn:.1f} s, not counted)")
        print(f"  ratio {t1 / tn:.2f}x   (target >= 1.7x on 2 workers)")

        path = tmp / "long.npy"
        np.save(path, record(args.long_seconds, 12345))
        n = int(args.long_seconds * FS)
        configure = 1 << 23
        seg = args.segment_samples or (1 << 20)
        # configured from the record (kalman-iq's tuning: 28 Riccati solves, serial in both), and
        # with every setting given (nothing to configure: the engine's own scaling)
        given = {"dither_hz": 343.0, "iq_q_body": 1e-3, "iq_q_phasor": 0.02, "iq_q_envelope": 3e-4}
        c, client, _ = cluster(args.workers)
        rows = []
        try:
            batch_s, trip_s = task_overhead(client, args.tasks)
            for label, kw in (("configured from the record", {}), ("settings given", given)):
                ts = serial_long(path, tmp / "serial", seg, configure, **kw)
                t = time.perf_counter()
                par = rdask.demodulate(rdask.from_npy(path, seg), fs=FS,
                                       segment_samples=args.segment_samples,
                                       configure_samples=configure, client=client, out=tmp / "par",
                                       **kw)
                tp = time.perf_counter() - t
                ser = {f: np.load(tmp / "serial" / f"{f}.npy", mmap_mode="r")
                       for f in ("zero_lag", "fir", "stripped")}
                worst = max(float(np.max(np.abs(np.asarray(getattr(par, f)) - ser[f])))
                            for f in ser)
                ulp = float(np.spacing(np.max(np.abs(ser["zero_lag"]))))
                rows.append((label, ts, tp, par.settings[0]["parallel"], worst, ulp))
                del par, ser
        finally:
            client.close()
            c.close()
        print(f"one record of {args.long_seconds:g} s ({n / 1e6:.1f} M samples), first chunk "
              f"{min(n, configure)} samples:")
        for label, ts, tp, p, worst, ulp in rows:
            print(f"  {label}:")
            print(f"    serial stream: {ts:8.2f} s  {n / ts / 1e6:6.2f} M samples/s")
            print(f"    {args.workers} workers:     {tp:8.2f} s  {n / tp / 1e6:6.2f} M samples/s   "
                  f"({p['rule']} overlap {p['overlap_samples']} samples, segments of "
                  f"{p['segment_samples']}: {-(-n // p['segment_samples'])} tasks)")
            print(f"    ratio {ts / tp:.2f}x   (target >= 1.6x on 2 workers); largest difference "
                  f"from the serial stream {worst:.2g} pulses (one ulp of its largest angle: "
                  f"{ulp:.2g})")
        print(f"per-task overhead on {args.workers} local workers: {1e3 * batch_s:.2f} ms a task "
              f"submitted in bulk ({args.tasks} no-op tasks), {1e3 * trip_s:.2f} ms a round trip "
              f"(median of one at a time)")
    load1 = os.getloadavg()
    print(f"load average {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} at the end"
          + ("  (a shared machine: the ratios carry the other users' load)"
             if max(load0[0], load1[0]) > 0.5 else ""))


if __name__ == "__main__":
    main()
