"""Scaling on Dask, as ratios measured in one run: a fleet on 1 and 2 workers, one long record in
parallel segments against the serial stream, and the per-task overhead that docs/scaling.md's
model of a large cluster starts from.

    python bench/bench_scale.py                    # 8 x 60 s fleet, a 1 h record, 2 workers
    python bench/bench_scale.py --fleet-files 2 --fleet-seconds 3 --long-seconds 20 --tasks 20

Records: synthetic dithered counts (343 Hz, 500 pulses, a slow rate and a random-walk angle, one
seed per record), int64 .npy at 4 kHz, demodulated with the defaults (kalman-iq, configured from
each record). The fleet goes through ``rlgdemod batch`` (demod + metrics per file) on a
LocalCluster of N single-threaded worker processes, started before the clock; the long record
through :func:`rlgdemod.dask.demodulate` (segments written by the workers into .npy files) against
the serial stream (one Demodulator, the same first chunk, written into the same files with the
same plain writes as the tasks'). The load average is printed before and
after: on a shared machine the ratios are what the other users left; the CPU seconds (user + sys,
this process and the workers) of each run beside the wall clock are less sensitive to that.

Every process runs BLAS single-threaded, as Dask's workers do by default (threaded BLAS on the
small Riccati solves of kalman-iq's tuning is slower, badly so on a loaded machine). Before any
clock: the clusters start and their workers import what the tasks need (``rlgdemod.cli.cluster.
warm_up``, printed: once per worker process), and this process imports what its own part needs
(the configuration's scipy, matplotlib for the summary's plots, and the parallel path once on a
5 s record: dask.array's import), so that neither run of a pair pays a start the other does not.
And just before each timed run, 1.5 GB is touched and freed (``prime_memory``, ``--prime-mb``):
this VM's kernel gives memory free for more than ~2 s back to the host, and the run that
allocates such pages (the page cache its outputs go into) pays a host fault for each.
"""

from __future__ import annotations

import argparse
import logging
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy: as in Dask's workers (see above)

import resource  # noqa: E402
import shutil  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import rlgdemod  # noqa: E402
import rlgdemod.dask as rdask  # noqa: E402
from rlgdemod.cli import main as cli_main  # noqa: E402
from rlgdemod.cli.cluster import LOCAL_CLUSTER_CONFIG, warm_up  # noqa: E402
from rlgdemod.parallel.blocks import write_rows  # noqa: E402

FS = 4000.0


def record(seconds: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    n = int(seconds * FS)
    k = np.arange(n)
    angle = 0.02 * k + np.cumsum(rng.standard_normal(n)) * 0.005
    dither = 500.0 * np.sin(2 * np.pi * 343.0 * k / FS + rng.uniform(0, 2 * np.pi))
    return np.floor(angle + dither + rng.uniform()).astype(np.int64)


#: Memory touched and freed before each timed run (MB; --prime-mb): see :func:`prime_memory`.
PRIME_MB = 1536


def prime_memory(mb: int) -> None:
    """Touch ``mb`` MB and free it, just before a timed run. This machine is a Firecracker VM whose
    kernel reports free memory to the host (``page_reporting.page_reporting_order=11`` on its
    command line): a page free for more than ~2 s is given back, and allocating it again costs a
    host fault, 3 to 5 times the kernel's own cost (measured: 704 MB written into the page cache,
    sys 0.5 to 0.9 s after 4 s free, 0.17 to 0.19 s right after other pages were freed). Without
    this, whichever run of a pair comes first takes the pages the previous run just freed, and
    the other pays the host; with it, both start from the same state: pages freed a moment ago."""
    if mb > 0:
        a = np.ones(mb << 20, dtype=np.uint8)  # written: every page faulted in
        del a  # a mapping of its own (glibc: above the mmap threshold): back to the kernel now


def cluster(n: int):
    """A LocalCluster of n single-threaded workers, warmed up; its start and the workers'
    warm-up (seconds, the largest of them)."""
    from distributed import Client, LocalCluster

    import dask

    t = time.perf_counter()
    with dask.config.set(LOCAL_CLUSTER_CONFIG):  # as rlgdemod's own: allocator, no profiler
        c = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                         dashboard_address=":0", silence_logs=logging.ERROR)
    client = Client(c)
    start = time.perf_counter() - t
    warm = max(client.run(warm_up).values())
    return c, client, start, warm


def _usage() -> tuple[float, int]:
    """This process's CPU seconds (user + sys) and peak resident memory, kB (VmHWM: its own;
    ``ru_maxrss`` would carry the spawning process's, which a worker's fork and exec inherit)."""
    r = resource.getrusage(resource.RUSAGE_SELF)
    with open("/proc/self/status") as fh:
        peak = next((int(line.split()[1]) for line in fh if line.startswith("VmHWM")), 0)
    return r.ru_utime + r.ru_stime, peak


class CPU:
    """CPU seconds, user + sys, of this process and of every worker, over a block."""

    def __init__(self, client):
        self.client = client

    def __enter__(self):
        self.w0, self.c0 = self.client.run(_usage), _usage()[0]
        return self

    def __exit__(self, *exc):
        w1 = self.client.run(_usage)
        per = [w1[k][0] - self.w0[k][0] for k in w1 if k in self.w0]
        self.workers, self.busiest = sum(per), max(per)
        self.here = _usage()[0] - self.c0
        self.peak_rss_mb = max(v[1] for v in w1.values()) / 1024

    def __str__(self):
        return f"CPU {self.here + self.workers:.2f} s (here {self.here:.2f}, workers {self.workers:.2f})"

    def alone(self) -> float:
        """The run's seconds if every process had a core to itself: the busiest worker's CPU
        plus all of this process's (as if none of it overlapped the workers). An estimate from
        CPU seconds, for a shared machine, not a measurement."""
        return self.busiest + self.here


def fleet(folder: Path, files: int, seconds: float, workers: int, prime_mb: int = PRIME_MB):
    c, client, start, warm = cluster(workers)
    try:
        out = folder / f"out{workers}"
        prime_memory(prime_mb)
        with CPU(client) as cpu:
            t = time.perf_counter()
            rc = cli_main(["batch", str(folder / "fleet"), "--fs", "4000", "-o", str(out),
                           "--scheduler", c.scheduler_address, "--force", "-q"])
            wall = time.perf_counter() - t
        if rc != 0:
            sys.exit(f"batch failed with status {rc}")
    finally:
        client.close()
        c.close()
    return wall, start, warm, cpu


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


def serial_long(path: Path, out: Path, segment: int, configure: int, prime_mb: int = PRIME_MB,
                **settings):
    """The serial stream: one Demodulator, configured on the same first chunk, into the .npy
    files the parallel run writes (the four outputs, the counts and the guard's rejections),
    in order, with the tasks' plain writes (``write_rows``); its time and CPU seconds."""
    prime_memory(prime_mb)
    cpu0 = _usage()[0]
    t = time.perf_counter()
    x = np.load(path, mmap_mode="r")
    n = x.shape[0]
    out.mkdir(exist_ok=True)
    files = {}
    for f, dtype in (("zero_lag", np.float64), ("fir", np.float64), ("stripped", np.float64),
                     ("gains", np.float64), ("counts", np.int64), ("rejected", np.uint8)):
        files[f] = out / f"{f}.npy"
        np.lib.format.open_memmap(files[f], mode="w+", dtype=dtype,
                                  shape=(n, 2) if f == "gains" else (n,)).flush()
    first = min(n, configure)
    demod = rlgdemod.Demodulator(fs=FS, n_gyros=1, whole_record=first >= n, **settings)
    demod.configure(np.asarray(x[:first]))
    b = 0
    while b < n:
        e = min(n, b + (first if b == 0 else segment))
        z = np.asarray(x[b:e])
        res = demod.process(z)
        for f, p in files.items():
            a = z if f == "counts" else getattr(res, f)
            if a is not None:
                write_rows(p, b, a)
        b = e
    return time.perf_counter() - t, _usage()[0] - cpu0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleet-files", type=int, default=8)
    ap.add_argument("--fleet-seconds", type=float, default=60.0)
    ap.add_argument("--long-seconds", type=float, default=3600.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--tasks", type=int, default=500, help="no-op tasks for the overhead")
    ap.add_argument("--prime-mb", type=int, default=PRIME_MB,
                    help="MB touched and freed before each timed run (0: none; see prime_memory)")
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
        # this process's own imports, before either clock (see the module's notes)
        warm_here = warm_up()
        try:
            from matplotlib.figure import Figure  # noqa: F401  (the summary's plots)
        except ImportError:
            pass
        t1, s1, w1, cpu1 = fleet(tmp, args.fleet_files, args.fleet_seconds, 1, args.prime_mb)
        tn, sn, wn, cpun = fleet(tmp, args.fleet_files, args.fleet_seconds, args.workers,
                                 args.prime_mb)
        samples = args.fleet_files * args.fleet_seconds * FS
        print(f"fleet, {args.fleet_files} records x {args.fleet_seconds:g} s (rlgdemod batch: demod "
              f"+ metrics per file, then the summary):")
        print(f"  1 worker:  {t1:8.2f} s  {samples / t1 / 1e6:6.2f} M samples/s   {cpu1}   "
              f"(cluster start {s1:.1f} s + worker warm-up {w1:.1f} s, not counted)")
        print(f"  {args.workers} workers: {tn:8.2f} s  {samples / tn / 1e6:6.2f} M samples/s   "
              f"{cpun}   (cluster start {sn:.1f} s + worker warm-up {wn:.1f} s, not counted)")
        print(f"  ratio {t1 / tn:.2f}x   (target >= 1.7x on 2 workers); from the CPU seconds, "
              f"if every process had a core: {cpu1.alone() / cpun.alone():.2f}x (an estimate)")

        path = tmp / "long.npy"
        np.save(path, record(args.long_seconds, 12345))
        n = int(args.long_seconds * FS)
        configure = 1 << 23
        seg = args.segment_samples or (1 << 20)
        # configured from the record (kalman-iq's tuning: 28 Riccati solves, serial in both), and
        # with every setting given (nothing to configure: the engine's own scaling)
        given = {"dither_hz": 343.0, "iq_q_body": 1e-3, "iq_q_phasor": 0.02, "iq_q_envelope": 3e-4}
        c, client, _, _ = cluster(args.workers)
        rows = []
        try:
            batch_s, trip_s = task_overhead(client, args.tasks)
            # the client's own first use of the parallel path (dask.array's import, the graph
            # machinery: ~1 to 2 s of CPU once per process), off the clock as the workers' is
            t = time.perf_counter()
            np.save(tmp / "warm.npy", record(5.0, 1))
            rdask.demodulate(rdask.from_npy(tmp / "warm.npy", 8192), fs=FS, segment_samples=8192,
                             client=client, out=tmp / "warm", **given)
            warm_here += time.perf_counter() - t
            for i, (label, kw) in enumerate((("configured from the record", {}),
                                             ("settings given", given))):
                # fresh output folders (removed after, off the clock): truncating the last
                # run's files would free their pages inside the next run's timing
                ser_dir, par_dir = tmp / f"serial{i}", tmp / f"par{i}"
                ts, cpu_s = serial_long(path, ser_dir, seg, configure, args.prime_mb, **kw)
                prime_memory(args.prime_mb)
                with CPU(client) as cpu:
                    t = time.perf_counter()
                    par = rdask.demodulate(rdask.from_npy(path, seg), fs=FS,
                                           segment_samples=args.segment_samples,
                                           configure_samples=configure, client=client,
                                           out=par_dir, **kw)
                    tp = time.perf_counter() - t
                ser = {f: np.load(ser_dir / f"{f}.npy", mmap_mode="r")
                       for f in ("zero_lag", "fir", "stripped")}
                worst = max(float(np.max(np.abs(np.asarray(getattr(par, f)) - ser[f])))
                            for f in ser)
                ulp = float(np.spacing(np.max(np.abs(ser["zero_lag"]))))
                rows.append((label, ts, cpu_s, tp, cpu, par.settings[0]["parallel"], worst, ulp))
                del par, ser
                shutil.rmtree(ser_dir)
                shutil.rmtree(par_dir)
        finally:
            client.close()
            c.close()
        print(f"one record of {args.long_seconds:g} s ({n / 1e6:.1f} M samples), first chunk "
              f"{min(n, configure)} samples:")
        for label, ts, cpu_s, tp, cpu, p, worst, ulp in rows:
            tasks = -(-n // p["segment_samples"]) if p["rule"] != "serial" else 0
            print(f"  {label}:")
            print(f"    serial stream: {ts:8.2f} s  {n / ts / 1e6:6.2f} M samples/s   CPU "
                  f"{cpu_s:.2f} s")
            print(f"    {args.workers} workers:     {tp:8.2f} s  {n / tp / 1e6:6.2f} M samples/s   "
                  f"{cpu}   ({p['rule']} overlap {p['overlap_samples']} samples, segments of "
                  f"{p['segment_samples']}: {tasks} tasks)")
            print(f"    ratio {ts / tp:.2f}x   (target >= 1.6x on 2 workers); from the CPU "
                  f"seconds, if every process had a core: {cpu_s / cpu.alone():.2f}x (an "
                  f"estimate)")
            print(f"    largest difference "
                  f"from the serial stream {worst:.2g} pulses (one ulp of its largest angle: "
                  f"{ulp:.2g}); workers' peak memory {cpu.peak_rss_mb:.0f} MB")
        if max(r[5]["segment_samples"] for r in rows) and rows:
            longest = max(r[5]["segment_samples"] + r[5]["overlap_samples"] for r in rows)
            print(f"  a task's window: at most {longest} samples = {longest * 8 / 2**20:.0f} MB "
                  f"of counts, the record {n * 8 / 2**20:.0f} MB (peak memory: the largest of "
                  f"the workers' peak resident sizes since they started)")
        print(f"  this process's warm-up (imports, its first parallel run, not counted): "
              f"{warm_here:.1f} s")
        print(f"per-task overhead on {args.workers} local workers: {1e3 * batch_s:.2f} ms a task "
              f"submitted in bulk ({args.tasks} no-op tasks), {1e3 * trip_s:.2f} ms a round trip "
              f"(median of one at a time)")
    load1 = os.getloadavg()
    print(f"load average {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} at the end"
          + ("  (a shared machine: the ratios carry the other users' load)"
             if max(load0[0], load1[0]) > 0.5 else ""))


if __name__ == "__main__":
    main()
