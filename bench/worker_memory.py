"""A worker's peak memory is bounded by its segment, not by the record: records of growing length
through :func:`rlgdemod.dask.demodulate` with the same segment length, each on a fresh one-worker
LocalCluster, and the worker's peak resident size printed beside the record's size.

    python bench/worker_memory.py                       # 10 min, 1 h, 4 h records, 2^20 segments
    python bench/worker_memory.py --minutes 1 5 --segment-samples 65536
    python bench/worker_memory.py --minutes 60 240 --segment-samples 0   # the default: one a worker

Records: bench_scale's kind of synthetic counts (343 Hz dither, seed 12345, made in blocks), int64 .npy at 4 kHz, the
kalman-iq settings given (no tuning: the same plan on every record), outputs into .npy files
(``out=``). The worker's peak is its VmHWM (the most it ever held), less what it held once warmed
up (imports, the C core); the client's peak is printed too (it configures on the first
2^23 samples at most and never reads the record whole).
"""

from __future__ import annotations

import argparse
import logging
import multiprocessing
import os
import sys
import tempfile
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_scale import FS  # noqa: E402

import rlgdemod.dask as rdask  # noqa: E402
from rlgdemod.cli.cluster import LOCAL_CLUSTER_CONFIG, warm_up  # noqa: E402

GIVEN = {"dither_hz": 343.0, "iq_q_body": 1e-3, "iq_q_phasor": 0.02, "iq_q_envelope": 3e-4}


def _memory() -> tuple[float, float]:
    """Resident now and at peak, MB, of this process: VmRSS and VmHWM (the peak of this
    process's own memory; ``ru_maxrss`` would carry the spawning process's, which a worker's
    fork and exec inherit)."""
    with open("/proc/self/status") as fh:
        kb = {line.split(":")[0]: int(line.split()[1]) for line in fh
              if line.startswith(("VmRSS", "VmHWM"))}
    return kb["VmRSS"] / 1024, kb["VmHWM"] / 1024


def _save_record(path: Path, seconds: float, block: int = 1 << 22) -> None:
    """bench_scale's record, generated in blocks (a 4 h one is 460 MB; generated whole, its
    temporaries would be GBs): a rate, a random-walk angle and a 343 Hz dither of 500 pulses."""
    rng = np.random.default_rng(12345)
    n = int(seconds * FS)
    phase = rng.uniform(0, 2 * np.pi)
    walk = 0.0
    with open(path, "wb") as fh:  # plain writes: no mapping of the file in this process
        np.lib.format.write_array_header_1_0(fh, {"descr": "<i8", "fortran_order": False,
                                                  "shape": (n,)})
        for b in range(0, n, block):
            k = np.arange(b, min(n, b + block))
            steps = np.cumsum(rng.standard_normal(k.shape[0])) * 0.005 + walk
            walk = float(steps[-1])
            dither = 500.0 * np.sin(2 * np.pi * 343.0 * k / FS + phase)
            np.floor(0.02 * k + steps + dither + 0.5).astype("<i8").tofile(fh)


def main() -> None:
    import dask
    from distributed import Client, LocalCluster

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, nargs="+", default=[10, 60, 240])
    ap.add_argument("--segment-samples", type=int, default=1 << 20,
                    help="0: rlgdemod.dask's default (one segment a worker, read and demodulated "
                    "2^18 samples at a time)")
    args = ap.parse_args()
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} at the start; segments of {args.segment_samples} samples")
    with tempfile.TemporaryDirectory(prefix="rlgdemod-bench-memory-") as tmp:
        tmp = Path(tmp)
        for minutes in args.minutes:
            path = tmp / "rec.npy"
            # made in a process of its own: its temporaries are not this client's peak
            maker = multiprocessing.get_context("spawn").Process(target=_save_record,
                                                                 args=(path, minutes * 60.0))
            maker.start()
            maker.join()
            n = np.load(path, mmap_mode="r").shape[0]
            with dask.config.set(LOCAL_CLUSTER_CONFIG), \
                    LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                 dashboard_address=":0", silence_logs=logging.ERROR) as c, \
                    Client(c) as client:
                client.run(warm_up)
                (warm_now, _), = client.run(_memory).values()
                par = rdask.demodulate(rdask.from_npy(path, args.segment_samples or 1 << 20),
                                       fs=FS, segment_samples=args.segment_samples or None,
                                       client=client,
                                       out=tmp / "out", **GIVEN)
                (_, peak), = client.run(_memory).values()
            p = par.settings[0]["parallel"]
            window = p["segment_samples"] + p["overlap_samples"] + p["check_samples"]
            tasks = -(-n // p["segment_samples"]) if p["rule"] != "serial" else 0
            print(f"record {minutes:g} min: {n / 1e6:6.1f} M samples, {n * 8 / 2**20:6.0f} MB of "
                  f"counts, {n * 49 / 2**20:6.0f} MB of outputs; {tasks} tasks ({p['rule']}), "
                  f"window {window} samples = {window * 8 / 2**20:.0f} MB of counts; worker peak "
                  f"{peak:.0f} MB, {peak - warm_now:.0f} MB above its warm start; client peak "
                  f"{_memory()[1]:.0f} MB")
            del par
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} at the end")


if __name__ == "__main__":
    main()
