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
same plain writes and in the same pieces as the tasks'). The load average is printed before and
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

Each comparison is ``--repeat`` pairs of runs (default 5), the order within a pair alternating
(1 worker then 2, then 2 then 1, ...; serial then parallel, then parallel then serial, ...), every
run whole and on the clock as before (a fleet run on a cluster of its own, started off the clock;
the long record's runs into fresh output folders). The ratio printed first is the median of the
pairs' own ratios (two runs minutes apart see the same machine more often than two runs far
apart); beside it, the ratio of the best (least) time of each side, the usual estimate of a
program's undisturbed time where disturbances only add time, which one lucky run of one side
skews (09:01 UTC: the fleet's first 1-worker run caught a fast host, 3.13 s of CPU against 3.9 to
4.4 in the other four, and the best-of ratio was 1.31 against a median of 1.75). Why: this
VM's vCPUs run at speeds that change by up to 2 times within seconds, whatever the process does
(a register-only integer loop, no memory touched, took 0.34 to 0.73 ns an iteration over 30
consecutive 0.1 s rounds on 17 December 2026 at 07:46 UTC; the C core's kalman-iq 78 to 170 ns
a sample in the same hour, alone or beside a second copy on the other vCPU): the host's other
tenants, not this machine's load, which one pair cannot average out.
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
from rlgdemod.parallel.blocks import RowWriter, create_npy  # noqa: E402
from rlgdemod.parallel.overlap import PIECE_SAMPLES  # noqa: E402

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
    in order, with the tasks' plain writes (one :class:`RowWriter` a file) and in the tasks'
    pieces (``PIECE_SAMPLES``: since the tasks stream their windows in pieces, so does the serial
    stream, which had taken the first chunk, 2^23 samples and 411 MB of fresh output arrays, in
    one call, and 2^20 samples at a time after it); its time and CPU seconds. ``segment`` is no
    longer used (kept for the callers)."""
    del segment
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
        create_npy(files[f], (n, 2) if f == "gains" else (n,), dtype)  # as the parallel run
    first = min(n, configure)
    demod = rlgdemod.Demodulator(fs=FS, n_gyros=1, whole_record=first >= n, **settings)
    demod.configure(np.asarray(x[:first]))
    writers = {f: RowWriter(p) for f, p in files.items()}
    try:
        for b in range(0, n, PIECE_SAMPLES):
            z = np.array(x[b:b + PIECE_SAMPLES])  # read, as a task reads its piece
            res = demod.process(z)
            for f, w in writers.items():
                a = z if f == "counts" else getattr(res, f)
                if a is not None:
                    w.write(b, a)
    finally:
        for w in writers.values():
            w.close()
    return time.perf_counter() - t, _usage()[0] - cpu0


def _pair_order(i: int, first, second):
    """Pair ``i``'s two runs, the order alternating (AB BA AB ...), so that a drift of the
    machine's speed over the run (the host's other tenants) does not favour either side."""
    return (first, second) if i % 2 == 0 else (second, first)


def _best_and_median(pairs):
    """From ``[(a seconds, b seconds), ...]``: the ratio of the best (least) times, and the median
    of the pairs' own ratios."""
    best = min(a for a, _ in pairs) / min(b for _, b in pairs)
    return best, statistics.median(a / b for a, b in pairs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fleet-files", type=int, default=8)
    ap.add_argument("--fleet-seconds", type=float, default=60.0)
    ap.add_argument("--long-seconds", type=float, default=3600.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=5,
                    help="pairs of runs per comparison, their order alternating (see the notes)")
    ap.add_argument("--tasks", type=int, default=500, help="no-op tasks for the overhead")
    ap.add_argument("--prime-mb", type=int, default=PRIME_MB,
                    help="MB touched and freed before each timed run (0: none; see prime_memory)")
    ap.add_argument("--segment-samples", type=int, default=None,
                    help="default: rlgdemod.dask's (one segment a worker when the tasks write "
                    "their outputs, as here)")
    args = ap.parse_args()
    reps = max(1, args.repeat)
    load0 = os.getloadavg()
    print(f"machine: {os.cpu_count()} cores, load average {load0[0]:.2f} {load0[1]:.2f} "
          f"{load0[2]:.2f} (1, 5, 15 min) at the start; {reps} pairs of runs per comparison")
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
        fleet_runs = []  # per pair: {workers: (wall, start, warm, cpu)}
        for i in range(reps):
            runs = {}
            for w in _pair_order(i, 1, args.workers):
                runs[w] = fleet(tmp, args.fleet_files, args.fleet_seconds, w, args.prime_mb)
            fleet_runs.append(runs)
        samples = args.fleet_files * args.fleet_seconds * FS
        print(f"fleet, {args.fleet_files} records x {args.fleet_seconds:g} s (rlgdemod batch: demod "
              f"+ metrics per file, then the summary), {reps} pairs:")
        for i, runs in enumerate(fleet_runs):
            for w in _pair_order(i, 1, args.workers):
                t, st, wu, cpu = runs[w]
                print(f"  {w} worker{'s:' if w > 1 else ': '} {t:8.2f} s  {samples / t / 1e6:6.2f} M "
                      f"samples/s   {cpu}   (cluster start {st:.1f} s + worker warm-up {wu:.1f} "
                      f"s, not counted)")
        pairs = [(r[1][0], r[args.workers][0]) for r in fleet_runs]
        best, med = _best_and_median(pairs)
        alone = statistics.median(r[1][3].alone() / r[args.workers][3].alone() for r in fleet_runs)
        print(f"  ratio {med:.2f}x, the median of {reps} alternating pairs' ratios (the best time "
              f"of each side: {best:.2f}x)   (target >= 1.7x on {args.workers} workers); from the "
              f"CPU seconds, if every process had a core: {alone:.2f}x (an estimate, median of the "
              f"pairs)")

        path = tmp / "long.npy"
        np.save(path, record(args.long_seconds, 12345))
        n = int(args.long_seconds * FS)
        configure = 1 << 23
        seg = args.segment_samples or (1 << 20)
        # configured from the record (kalman-iq's tuning: 36 candidate runs, serial in both), and
        # with every setting given (nothing to configure: the engine's own scaling)
        given = {"dither_hz": 343.0, "iq_q_body": 1e-3, "iq_q_phasor": 0.02, "iq_q_envelope": 3e-4}
        c, client, _, _ = cluster(args.workers)
        rows = []
        try:
            batch_s, trip_s = task_overhead(client, args.tasks)
            # the client's own first use of the parallel path (dask.array's import, the graph
            # machinery: ~1 to 2 s of CPU once per process) and of each configuration (the
            # tuning's first run in a process costs ~0.15 s more than the next: imports, caches),
            # off the clock as the workers' is, so that neither run of a pair pays it alone
            t = time.perf_counter()
            np.save(tmp / "warm.npy", record(5.0, 1))
            for kw in ({}, given):
                rdask.demodulate(rdask.from_npy(tmp / "warm.npy", 8192), fs=FS,
                                 segment_samples=8192, client=client, out=tmp / "warm", **kw)
            warm_here += time.perf_counter() - t
            for i, (label, kw) in enumerate((("configured from the record", {}),
                                             ("settings given", given))):
                runs = []
                for k in range(reps):
                    # fresh output folders (removed after, off the clock): truncating the last
                    # run's files would free their pages inside the next run's timing
                    ser_dir, par_dir = tmp / f"serial{i}-{k}", tmp / f"par{i}-{k}"
                    got = {}
                    for side in _pair_order(k, "serial", "parallel"):
                        if side == "serial":
                            got["serial"] = serial_long(path, ser_dir, seg, configure,
                                                        args.prime_mb, **kw)
                            continue
                        prime_memory(args.prime_mb)
                        with CPU(client) as cpu:
                            t = time.perf_counter()
                            par = rdask.demodulate(rdask.from_npy(path, seg), fs=FS,
                                                   segment_samples=args.segment_samples,
                                                   configure_samples=configure, client=client,
                                                   out=par_dir, **kw)
                            got["parallel"] = (time.perf_counter() - t, cpu)
                    ser = {f: np.load(ser_dir / f"{f}.npy", mmap_mode="r")
                           for f in ("zero_lag", "fir", "stripped")}
                    worst = max(float(np.max(np.abs(np.asarray(getattr(par, f)) - ser[f])))
                                for f in ser)
                    ulp = float(np.spacing(np.max(np.abs(ser["zero_lag"]))))
                    (ts, cpu_s), (tp, cpu) = got["serial"], got["parallel"]
                    runs.append((ts, cpu_s, tp, cpu, par.settings[0]["parallel"], worst, ulp,
                                 _pair_order(k, "serial", "parallel")[0]))
                    del par, ser
                    shutil.rmtree(ser_dir)
                    shutil.rmtree(par_dir)
                rows.append((label, runs))
        finally:
            client.close()
            c.close()
        print(f"one record of {args.long_seconds:g} s ({n / 1e6:.1f} M samples), first chunk "
              f"{min(n, configure)} samples, {reps} pairs:")
        longest = 0
        for label, runs in rows:
            print(f"  {label}:")
            for ts, cpu_s, tp, cpu, p, worst, ulp, first in runs:
                tasks = -(-n // p["segment_samples"]) if p["rule"] != "serial" else 0
                longest = max(longest, p["segment_samples"] + p["overlap_samples"])
                print(f"    serial stream: {ts:8.2f} s  {n / ts / 1e6:6.2f} M samples/s   CPU "
                      f"{cpu_s:.2f} s;   {args.workers} workers: {tp:8.2f} s  "
                      f"{n / tp / 1e6:6.2f} M samples/s   {cpu}   ({first} first; {p['rule']} "
                      f"overlap {p['overlap_samples']} samples, segments of "
                      f"{p['segment_samples']}: {tasks} tasks; largest difference from the "
                      f"serial stream {worst:.2g} pulses, one ulp of its largest angle "
                      f"{ulp:.2g}; workers' peak memory {cpu.peak_rss_mb:.0f} MB)")
            best, med = _best_and_median([(r[0], r[2]) for r in runs])
            alone = statistics.median(r[1] / r[3].alone() for r in runs)
            print(f"    ratio {med:.2f}x, the median of {reps} alternating pairs' ratios (the best "
                  f"time of each side: {best:.2f}x)   (target >= 1.6x on {args.workers} workers); "
                  f"from the CPU seconds, if every process had a core: {alone:.2f}x (an estimate, "
                  f"median of the pairs)")
        if longest:
            print(f"  a task's window: at most {longest} samples, read and demodulated "
                  f"{PIECE_SAMPLES} at a time ({PIECE_SAMPLES * 8 / 2**20:.0f} MB of counts), "
                  f"the record {n * 8 / 2**20:.0f} MB (peak memory: the largest of the workers' "
                  f"peak resident sizes since they started)")
        print(f"  this process's warm-up (imports, its first parallel runs, not counted): "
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
