"""The Dask engine of the command line: a local cluster or an existing scheduler, and ``demod
--workers N`` (one record in parallel segments, :mod:`rlgdemod.parallel.segments`).

``--workers N`` starts a ``LocalCluster`` of N single-threaded worker processes (default: one per
core); ``--scheduler ADDRESS`` (``tcp://host:8786``) uses a running ``dask.distributed`` cluster
(``dask scheduler`` on one machine, ``dask worker tcp://host:8786`` on each), whose workers read the
inputs by path: give paths they see (a shared file system).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import importlib
import logging
import os
import sys
import time

from rlgdemod.cli.args import record_warnings, save_settings_from_run, writer_options
from rlgdemod.core.library import library
from rlgdemod.errors import InputError
from rlgdemod.io.readers import open_counts
from rlgdemod.io.writers import ResultWriter
from rlgdemod.metrics.passes import THREADS_ENVIRON
from rlgdemod.parallel.blocks import register_reader
from rlgdemod.parallel.segments import iter_segments


def add_cluster_arguments(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--workers", type=int, default=None, metavar="N",
                        help=f"{what} on a local Dask cluster of N worker processes (default: one "
                        f"per core, {os.cpu_count()} here)")
    parser.add_argument("--scheduler", metavar="ADDRESS", default=None,
                        help="use a running dask.distributed cluster (e.g. tcp://host:8786; start "
                        "it with 'dask scheduler' and 'dask worker ADDRESS'); the workers read "
                        "the inputs by path")


def have_dask() -> bool:
    try:
        import dask  # noqa: F401
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


#: What a worker imports when it joins (:func:`warm_up`): the tasks' own modules, and the scipy
#: modules the package imports lazily (scipy.signal alone takes 1 to 2 s on a loaded machine);
#: matplotlib's Figure (the batch summary's plots) where it is installed.
WARM_MODULES = ("rlgdemod.cli.batch", "rlgdemod.parallel.segments", "scipy.signal",
                "scipy.linalg")
WARM_OPTIONAL = ("matplotlib.figure", "matplotlib.backends.backend_agg")


def warm_up() -> float:
    """Run on every worker when the cluster starts: import :data:`WARM_MODULES` and load the C
    core, so that a worker's first file or segment does not pay it (once per worker process, like
    the process's own start). Returns the seconds it took (0 on a worker already warm)."""
    t = time.perf_counter()
    for name in WARM_MODULES:
        importlib.import_module(name)
    for name in WARM_OPTIONAL:
        try:
            importlib.import_module(name)
        except ImportError:
            pass
    library("double")
    return time.perf_counter() - t


#: glibc's allocator in the workers of the clusters rlgdemod starts (docs/scaling.md). Dask sets
#: ``MALLOC_TRIM_THRESHOLD_=65536`` (memory back to the kernel at every free), which also fixes the
#: mmap threshold at 128 kB: every array a task makes (a 60 s record's are 2 MB) is a fresh mapping,
#: faulted in page by page and unmapped at its free: a batch file's task spent a third of its CPU
#: in the kernel, more with two workers faulting at once. Arrays up to 32 MB (glibc's largest mmap
#: threshold) come from the heap instead, and up to 64 MB of free heap is kept for the next task:
#: a worker's peak grows by that at most, once (measured: the same for a 4 h and an 8 h record).
WORKER_MALLOC_ENVIRON = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20),
                         "MALLOC_TRIM_THRESHOLD_": str(64 << 20)}

#: Everything the workers of the clusters rlgdemod starts get in their environment: the allocator
#: above, and the metrics' passes on one thread (``metrics.passes``): a worker is one of the
#: cluster's cores, and a second thread per worker only trades the GIL against the other workers.
WORKER_ENVIRON = {**WORKER_MALLOC_ENVIRON, THREADS_ENVIRON: "1"}

#: ``dask.config`` of the local clusters rlgdemod starts: the environment above (a variable already
#: in this process's environment wins, as Dask's own rule has it), no statistical profiler in
#: the workers (a thread sampling every 10 ms, for a dashboard page nobody reads here: ~1 % of a
#: core per worker, measured), and Dask's own bookkeeping less often: every server (the scheduler,
#: each nanny, each worker) measures its event loop's latency every 20 ms (``admin.tick``: only
#: for a log line when the loop was blocked for 3 s, and a metric) and samples its process's CPU,
#: memory, disk and network every 500 ms (``admin.system-monitor``: the dashboard's plots). A
#: two-worker cluster idle cost 11 % of a core with Dask's defaults (the client's process, which
#: holds the scheduler and the nannies, 6 %; each worker 2.5 %) and 2 to 3 % with these
#: (docs/scaling.md): on a machine whose cores are the workers', that was taken from them. The
#: nannies' memory monitor (100 ms, what keeps a runaway worker from the machine's memory) and
#: the heartbeats are left as they are. And a worker is handed a queued task when it has a thread
#: free, not one more (``scheduler.worker-saturation`` 1.0, Dask's 1.1 rounds up to a second task
#: on a one-thread worker): a batch's last files then go to whichever worker is free first,
#: rather than wait behind a slower worker's file while the other idles.
LOCAL_CLUSTER_CONFIG = {"distributed.worker.profile.enabled": False,
                        "distributed.scheduler.worker-saturation": 1.0,
                        "distributed.admin.tick.interval": "1s",
                        "distributed.admin.system-monitor.interval": "2s",
                        **{f"distributed.nanny.pre-spawn-environ.{k}": v
                           for k, v in WORKER_ENVIRON.items()}}


@contextlib.contextmanager
def dask_client(workers: int | None, scheduler: str | None):
    """A ``distributed.Client``: of ``scheduler``, else of a new LocalCluster of ``workers``
    single-threaded processes (no dashboard: the machine may run several); its workers warmed up
    (:func:`warm_up`)."""
    import dask
    from distributed import Client, LocalCluster

    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    if scheduler is not None:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as e:
            raise InputError(f"--scheduler {scheduler}: cannot connect ({e})") from None
        with client:
            _warm(client)
            yield client
        return
    n = workers or os.cpu_count() or 1
    with dask.config.set(LOCAL_CLUSTER_CONFIG), \
            LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                         dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        _warm(client)
        yield client


def _warm(client) -> None:
    """:func:`warm_up` on every worker; a worker that cannot (rlgdemod or scipy missing there)
    is left to its tasks, whose errors say what is wrong, file by file."""
    try:
        client.run(warm_up)
    except Exception:
        pass


def run_demod(args, src, fs: float, settings: dict, method: str, zero_lag, pickoff,
              first: int, progress) -> int | None:
    """``demod --workers N`` / ``--scheduler``: the record in parallel segments through the same
    ResultWriter as the serial path, configured on its ``first`` samples as that path is;
    ``progress`` the demod's progress bar. None (after saying why on stderr) when it cannot run
    in parallel, and the serial path goes on."""
    why = None
    if getattr(args, "settings", None) is not None:
        why = "--settings configures the whole record at once (not yet in parallel segments)"
    elif pickoff is not None:
        why = "a pickoff streams with the counts"
    elif src.fmt in ("csv", "npz", "mat", "h5"):
        why = (f"a .{src.fmt} input cannot be read at an offset by the workers (use .npy or a "
               f"raw dump)")
    elif not have_dask():
        why = "dask is not installed (pip install \"rlgdemod[dask]\")"
    if why is not None:
        print(f"rlgdemod demod: --workers: {why}; one process", file=sys.stderr)
        return None
    x = source_array(src, args, args.segment_samples or (1 << 20))
    # A local cluster's workers write their segments straight into the writer's memory-mapped
    # arrays (the same page cache); a remote one's results, or a CSV's rows, come back here.
    # The paths are filled in once the writer exists (it needs the FIR delay that configuration
    # gives), before the first segment is submitted.
    local_npz = args.scheduler is None and str(args.output).lower().endswith(".npz")
    paths: dict | None = {} if local_npz else None
    with dask_client(args.workers, args.scheduler) as client:
        it = iter_segments(x, fs, method, fir_combination=zero_lag,
                           counter_bits=src.counter_bits, segment_samples=args.segment_samples,
                           configure_samples=first, client=client, where=str(src.path),
                           out_paths=paths, **settings)
        run = next(it)
        for note in run.notes:
            print(f"rlgdemod demod: {note}", file=sys.stderr)
        done = 0
        with ResultWriter(args.output, src.n_samples, src.n_axes, fs=fs, delay=run.delay,
                          method=method, input_path=src.path,
                          input_counter_bits=src.counter_bits,
                          **writer_options(args)(src)) as out:
            if paths is not None:
                paths.update(out.scratch_paths())
            for _, stop, res, counts in it:
                if res is not None:
                    out.write(res, counts)
                else:
                    out.wrote(stop)
                done = stop
                progress.update(done)
            # demodulated: what reading left unread printed, the input's warnings kept per gyro
            record_warnings(src, run.settings)
            out.set_settings([{**s, "parallel_notes": run.notes} for s in run.settings])
            save_settings_from_run(args, run.settings, out.gyro_names)
        progress.close()
    if done != src.n_samples:
        raise InputError(f"{src.path}: read {done} samples, expected {src.n_samples}")
    if not args.quiet:
        p = run.plan
        how = (f"{p.rule} overlap {p.overlap} samples, segments of {p.segment}"
               if p.rule != "serial" else "serially")
        print(f"{args.output}: {done} samples x {src.n_axes} axis(es) demodulated (method "
              f"{method}, fs {fs:g} Hz, FIR delay {run.delay} samples{src.unwrap_note}; parallel: "
              f"{how})")
    return 0


def source_array(src, args, chunk_samples: int):
    """A Dask array of the recording ``src`` whose tasks open it by path and read their own
    samples (memory-mapped: nothing of the file is in the task graph); a segment task reads its
    window by offset the same way."""
    import dask.array as dask_array
    from dask import delayed

    path = str(src.path.resolve())
    opener = {"fmt": args.format, "column": args.column, "counter_bits": args.counter_bits,
              "axes": getattr(args, "axes", None), "byte_order": getattr(args, "byte_order", None)}
    shape_tail = () if src.n_axes == 1 else (src.n_axes,)
    parts = []
    for b in range(0, src.n_samples, chunk_samples):
        e = min(src.n_samples, b + chunk_samples)
        d = delayed(read_block, pure=True)(path, opener, b, e)
        parts.append(dask_array.from_delayed(d, shape=(e - b,) + shape_tail, dtype="int64"))
    x = dask_array.concatenate(parts, axis=0) if len(parts) > 1 else parts[0]
    register_reader(x, functools.partial(read_block, path, opener))
    return x


def read_block(path: str, opener: dict, start: int, stop: int):
    """Task: samples ``start .. stop`` of a recording, as stored (the counter not unwrapped)."""
    return open_counts(path, **opener).raw_block(start, stop)
