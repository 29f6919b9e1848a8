"""Where a long record's parallel run spends its CPU, part by part, beside the serial stream's.

    python bench/scale_parts.py                       # a 1 h record, 2 workers, both settings
    python bench/scale_parts.py --long-seconds 20 --segment-samples 16000

The same record, cluster and serial stream as ``bench/bench_scale.py`` (its functions), one run
each of the pair per setting. Timed with thread CPU seconds (``time.thread_time``), which a shared
machine disturbs less than the wall clock: on the workers, wrappers installed with ``client.run``
around the segment task, ``Demodulator.process`` and ``RowWriter.write`` (the demodulation, the
writes, and the rest of the task: reading its window, unwrapping, copying the demodulator, the seam
slices); each worker's process CPU outside its tasks (Dask's own: the event loop, deserializing,
heartbeats); in this process, the configuration and the overlap's plan (the client's serial part,
before any task starts) and the client's CPU over the whole call. The serial stream is split the
same way (demodulation, writes, rest). The figures are sums over all tasks; ns a sample are per
sample of the record (the demodulation also per sample actually demodulated, overlap included).
"""

from __future__ import annotations

import argparse
import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")  # before numpy: as in Dask's workers

import resource  # noqa: E402
import shutil  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import rlgdemod  # noqa: E402
import rlgdemod.dask as rdask  # noqa: E402
from rlgdemod.cli.cluster import warm_up  # noqa: E402
from rlgdemod.parallel import overlap as _overlap  # noqa: E402
from rlgdemod.parallel import segments as _segments  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_scale  # noqa: E402

FS = bench_scale.FS
GIVEN = {"dither_hz": 343.0, "iq_q_body": 1e-3, "iq_q_phasor": 0.02, "iq_q_envelope": 3e-4}


def _thread_usage() -> tuple[float, float, int]:
    r = resource.getrusage(resource.RUSAGE_THREAD)
    return r.ru_utime, r.ru_stime, r.ru_minflt


class Parts:
    """Thread CPU seconds spent inside wrapped functions of this process, by name; their sys
    seconds and minor page faults under ``name + " sys"`` and ``name + " faults"``."""

    def __init__(self):
        self.seconds: dict[str, float] = {}

    def wrap(self, owner, name: str, label: str):
        orig = getattr(owner, name)
        orig = getattr(orig, "_unwrapped", orig)

        def timed(*a, **k):
            u0 = _thread_usage()
            try:
                return orig(*a, **k)
            finally:
                u1 = _thread_usage()
                for key, v in ((label, u1[0] + u1[1] - u0[0] - u0[1]),
                               (label + " sys", u1[1] - u0[1]),
                               (label + " faults", u1[2] - u0[2])):
                    self.seconds[key] = self.seconds.get(key, 0.0) + v

        timed._unwrapped = orig
        setattr(owner, name, timed)

    def take(self) -> dict[str, float]:
        out, self.seconds = self.seconds, {}
        return out


def _install() -> None:
    """On a worker: time the segment task and its parts (run with ``client.run``)."""
    from rlgdemod.api import Demodulator
    from rlgdemod.parallel import segments

    parts = Parts()
    segments._bench_parts = parts
    parts.wrap(segments, "segment_task", "task")
    parts.wrap(Demodulator, "process", "demodulation")
    from rlgdemod.parallel.blocks import RowWriter

    parts.wrap(RowWriter, "write", "writes")  # the tasks' rows, a piece at a time


def _collect() -> tuple[dict[str, float], float]:
    """On a worker: the parts since the last call, and the process's CPU seconds."""
    from rlgdemod.parallel import segments

    return segments._bench_parts.take(), sum(os.times()[:2])


def _ns(seconds: float, samples: int, parts: dict | None = None, label: str = "") -> str:
    text = f"{seconds:6.3f} s ({1e9 * seconds / samples:5.1f} ns a sample)"
    if parts is not None and label + " sys" in parts:
        text += (f" [sys {parts[label + ' sys']:.3f} s, {parts[label + ' faults']:.0f} minor "
                 f"faults]")
    return text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--long-seconds", type=float, default=3600.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--segment-samples", type=int, default=None)
    ap.add_argument("--prime-mb", type=int, default=bench_scale.PRIME_MB,
                    help="MB touched and freed before each timed run (bench_scale.prime_memory)")
    args = ap.parse_args()
    bench_scale.PRIME_MB = args.prime_mb
    load0 = os.getloadavg()
    print(f"machine: {os.cpu_count()} cores, load average {load0[0]:.2f} at the start")
    here = Parts()
    here.wrap(rlgdemod.Demodulator, "process", "demodulation")
    from rlgdemod.parallel.blocks import RowWriter

    here.wrap(RowWriter, "write", "writes")  # the serial stream's rows
    here.wrap(_segments, "_configure", "configure")
    here.wrap(_segments, "plan_segments", "plan (the overlap)")
    warm_up()
    with tempfile.TemporaryDirectory(prefix="rlgdemod-scale-parts-") as tmp:
        tmp = Path(tmp)
        path = tmp / "long.npy"
        np.save(path, bench_scale.record(args.long_seconds, 12345))
        n = int(args.long_seconds * FS)
        c, client, _, _ = bench_scale.cluster(args.workers)
        try:
            client.run(_install)
            np.save(tmp / "warm.npy", bench_scale.record(5.0, 1))  # first use, off the clock
            rdask.demodulate(rdask.from_npy(tmp / "warm.npy", 8192), fs=FS, segment_samples=8192,
                             client=client, out=tmp / "warm", **GIVEN)
            client.run(_collect)
            here.take()
            for i, (label, kw) in enumerate((("configured from the record", {}),
                                             ("settings given", GIVEN))):
                ser_dir, par_dir = tmp / f"serial{i}", tmp / f"par{i}"
                bench_scale.prime_memory(bench_scale.PRIME_MB)  # off the clock
                t0 = time.thread_time()
                ts, cpu_s = bench_scale.serial_long(path, ser_dir, args.segment_samples or 1 << 20,
                                                    1 << 23, 0, **kw)
                ser = here.take()
                ser["all"] = time.thread_time() - t0
                bench_scale.prime_memory(bench_scale.PRIME_MB)  # as the serial stream's
                w0 = client.run(_collect)
                c0 = sum(os.times()[:2])
                t = time.perf_counter()
                par = rdask.demodulate(rdask.from_npy(path, 1 << 20), fs=FS,
                                       segment_samples=args.segment_samples,
                                       configure_samples=1 << 23, client=client, out=par_dir, **kw)
                tp = time.perf_counter() - t
                client_cpu = sum(os.times()[:2]) - c0
                cli = here.take()
                w1 = client.run(_collect)
                tasks = {}
                for parts, _ in w1.values():
                    for k, v in parts.items():
                        tasks[k] = tasks.get(k, 0.0) + v
                worker_cpu = sum(w1[k][1] - w0[k][1] for k in w1 if k in w0)
                p = par.settings[0]["parallel"]
                n_tasks = -(-n // p["segment_samples"]) if p["rule"] != "serial" else 0
                seg, ov, ck = p["segment_samples"], p["overlap_samples"], p["check_samples"]
                demodulated = sum(min(n, b + seg + ck) - max(0, b - ov)
                                  for b in range(0, n, seg)) if n_tasks else n
                print(f"{label} ({n / 1e6:.1f} M samples; {p['rule']} overlap "
                      f"{p['overlap_samples']}, {n_tasks} tasks of {p['segment_samples']}: "
                      f"{demodulated / 1e6:.2f} M samples demodulated):")
                print(f"  serial stream: wall {ts:.2f} s, CPU {cpu_s:.2f} s")
                print(f"    demodulation   {_ns(ser.get('demodulation', 0.0), n, ser, 'demodulation')}")
                print(f"    writes         {_ns(ser.get('writes', 0.0), n, ser, 'writes')}")
                rest = ser["all"] - ser.get("demodulation", 0.0) - ser.get("writes", 0.0)
                print(f"    the rest       {_ns(rest, n)}  (configuration, reading)")
                print(f"  {args.workers} workers: wall {tp:.2f} s, CPU {client_cpu + worker_cpu:.2f} s "
                      f"(client {client_cpu:.2f}, workers {worker_cpu:.2f}), ratio {ts / tp:.2f}x")
                print(f"    client, before any task: configure {cli.get('configure', 0.0):.3f} s, "
                      f"plan {cli.get('plan (the overlap)', 0.0):.3f} s (thread CPU); the rest of "
                      f"its CPU is Dask's client and the graph")
                dem = tasks.get("demodulation", 0.0)
                print(f"    tasks: demodulation {_ns(dem, n, tasks, 'demodulation')}, "
                      f"{1e9 * dem / demodulated:.1f} ns a sample demodulated")
                print(f"           writes       {_ns(tasks.get('writes', 0.0), n, tasks, 'writes')}")
                print(f"           the rest     {_ns(tasks.get('task', 0.0) - dem - tasks.get('writes', 0.0), n)}"
                      f"  (reading the window, unwrapping, the demodulator's copy, the seams)")
                print(f"    workers outside their tasks: {worker_cpu - tasks.get('task', 0.0):.3f} s "
                      f"(Dask's own)")
                del par
                shutil.rmtree(ser_dir)
                shutil.rmtree(par_dir)
        finally:
            client.close()
            c.close()
    load1 = os.getloadavg()
    print(f"load average {load1[0]:.2f} at the end (a shared machine: compare CPU seconds)")


if __name__ == "__main__":
    main()
