"""One long record demodulated in parallel: overlapping segments on Dask, equal to one serial pass.

The record is configured once, from its first chunk, as streaming does (the dither frequency,
kalman-iq's tuning). Then segment ``i`` (samples ``b .. e``) is demodulated by a fresh demodulator of
that configuration started ``overlap`` samples earlier, at ``w = b - overlap``: long enough that the
estimator has forgotten the state it started from, so that its output over ``b .. e`` is the serial
one. What stays exact across the cut:

* the counter unwrapping: each segment is handed the exact unwrapped count at ``w`` (integer sums
  of the wrapped steps, a first pass over the record);
* the angle origin: the C cores keep their state relative to the newest count (integer
  differences), so the absolute count at ``w`` does not enter their arithmetic;
* the FIR: a window of ``fir_taps`` samples, exactly refilled by the overlap.

The overlap, per method (``settings[axis]["parallel"]`` says which rule and its figures):

* ``fir``, ``integer-period``: exact after the FIR (and the moving average's period): their
  lengths.
* ``kalman-iq`` without frequency tracking (``iq_track_gain=0``): a linear time-invariant filter;
  the difference of two runs' states evolves as ``A^n d0`` with ``A = (I - K H) F`` (the steady-state
  gain's closed loop). The overlap is the least ``n`` with ``||A^n||_2 * scale < 1e-12`` pulse,
  ``scale`` ten times the largest state the first chunk shows (dither amplitude, per-sample
  increment); the spectral radius is reported beside it.
* kalman-iq with tracking (the default), ``kalman-paper``, ``lms``, ``rls``, ``notch``: their state
  (the tracked frequency; the adaptive gains, random walks or LMS/RLS weights) forgets only while the
  dither excites it, at a rate set by the data, so no bound holds for every record (with no dither
  the gains never forget). Measured instead: on the first chunk, a demodulator started a quarter of
  the way in is compared with the serial pass; the overlap is 1.25 times the samples it took to agree to
  1e-10 pulse. When it does not agree within the chunk, the record runs serially, and
  the settings say why.

Every cut is then checked: segment ``i`` runs ``check`` samples past its end, and those must equal
segment ``i + 1``'s first samples to ``1e-9`` pulse (plus two float64 ulps of the angle: the output
is ``count + offset``, rounded once). Segment 0 starts at the record's start, so it is the serial
pass; by induction each checked cut carries that. A cut that fails is recomputed with its overlap
doubled until it passes (at worst from the record's start: serial).

Examples
--------
>>> import numpy as np, rlgdemod
>>> import dask.array as da
>>> from rlgdemod.parallel.segments import demodulate
>>> k = np.arange(40000)
>>> counts = np.floor(400 * np.sin(2 * np.pi * 343 * k / 4000) + 0.3 * k).astype(np.int64)
>>> x = da.from_array(counts, chunks=5000)
>>> par = demodulate(x, fs=4000.0, dither_hz=343.0, tune=False, iq_track_gain=0.0,
...                  segment_samples=8192, scheduler="sync")
>>> ser = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False, iq_track_gain=0.0)
>>> float(np.max(np.abs(par.zero_lag - ser.zero_lag))) < 1e-9
True
>>> par.settings[0]["parallel"]["rule"]
'analytic'
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.api import DEFAULT_METHOD, Demodulator, check_sample_rate
from rlgdemod.core.counter import CounterUnwrapper, as_counts
from rlgdemod.errors import InputError
from rlgdemod.methods import kalman_iq_tuning
from rlgdemod.parallel.blocks import (RowWriter, create_npy, pieces, read, window,
                                      write_rows)
from rlgdemod.parallel.blocks import from_npy as _blocks_from_npy
from rlgdemod.parallel import overlap as _overlap
from rlgdemod.parallel.overlap import (DEFAULT_SEGMENT_SAMPLES, OUTPUT_FIELDS, Plan,
                                       balance_segments, build_demodulator, plan_segments,
                                       spread_segments)
from rlgdemod.parallel.overlap import (FORGET_PULSES, MEASURE_MARGIN,  # noqa: F401  (importable
                                       MEASURE_MAX_SAMPLES, SEGMENT_OVERLAPS)  # here, as before)
from rlgdemod.result import DemodResult

#: What a checked cut must agree to, pulses (plus two ulps of the angle's magnitude).
SEAM_PULSES = 1e-9

#: Default samples read for configuration (the command line's: 2^23, 35 min at 4 kHz).
DEFAULT_CONFIGURE_SAMPLES = 1 << 23


def _dask():
    try:
        import dask  # noqa: F401  (the real dask: imports here are absolute)
        import dask.array  # noqa: F401
    except ImportError:
        raise InputError("parallel demodulation needs Dask: pip install \"rlgdemod[dask]\"") from None
    return sys.modules["dask"]


# --------------------------------------------------------------------------------------------------
# the tasks (run on the workers)


def _unwrap_block(raw: np.ndarray, start_count, bits: int | None) -> np.ndarray:
    """Exact int64 counts of a block whose first unwrapped value is ``start_count``."""
    if bits is None or bits >= 64:
        return raw
    shift = 64 - bits
    out = np.empty_like(raw)
    out[0] = start_count
    if raw.shape[0] > 1:
        step = ((raw[1:] - raw[:-1]) << shift) >> shift
        np.cumsum(step, axis=0, out=out[1:])
        out[1:] += out[0]
    return out


def _unwrap_after(raw: np.ndarray, prev_raw, prev_count, bits: int | None) -> np.ndarray:
    """:func:`_unwrap_block` of a block that follows one whose last sample was ``prev_raw``
    (stored) and ``prev_count`` (unwrapped): the wrapped step between them carries exactly."""
    if bits is None or bits >= 64:
        return raw
    joined = np.concatenate([np.asarray(prev_raw)[None], raw])
    return _unwrap_block(joined, prev_count, bits)[1:]


def step_total(raw, bits: int, first_sample: int, where: str,
               piece: int = 1 << 18) -> np.ndarray:
    """Task: unwrapped(last) - unwrapped(first) of a raw block (per axis), exact int64; read
    ``piece`` samples at a time (see :func:`segment_task`)."""
    shift = 64 - bits
    total, last = None, None
    for a, r in pieces(raw, first_sample, piece):
        r = as_counts(np.asarray(r), where=where, first_sample=a)
        if r.shape[0] == 0:
            continue
        joined = r if last is None else np.concatenate([last[None], r])
        step = ((joined[1:] - joined[:-1]) << shift) >> shift
        t = step.sum(axis=0)
        total = t if total is None else total + t
        last = r[-1]
    return total


def segment_task(spec: dict, raw, warm: int, begin: int, end: int, start_count, bits,
                 where: str, check: int, out_paths: dict | None = None,
                 piece: int = 1 << 18) -> dict:
    """Task: demodulate raw samples ``warm .. end + check`` from a fresh configured demodulator.

    ``raw``: those samples, or the :class:`~rlgdemod.parallel.blocks.Window` that reads them
    here. They are read and demodulated ``piece`` samples at a time by one demodulator (a stream:
    the same output as one call), so that what the task holds at once is a piece's counts and
    outputs however long its segment is. The outputs of ``begin .. end`` (and the ``counts``) are
    returned, or with ``out_paths`` (name -> a ``.npy`` file of the whole record's shape, on a
    file system this worker sees) written into those files in place, piece by piece
    (:class:`~rlgdemod.parallel.blocks.RowWriter`: only this segment's rows), so that they do not
    travel back; written again, the same, when the task is retried. Always returned: the first
    ``check`` outputs of ``begin ..`` (``head``) and those past ``end`` (``tail``, the raw
    block's last samples), which the cuts are checked with."""
    demod = build_demodulator(spec)
    fields = None
    kept, head, tail = {}, {}, {}
    writers = {} if out_paths is None else {f: RowWriter(p) for f, p in out_paths.items()}
    prev_raw = prev_count = None
    res = None
    try:
        for a, r in pieces(raw, warm, piece):
            r = as_counts(np.asarray(r), where=where, first_sample=a)
            if r.shape[0] == 0:
                continue
            if prev_raw is None:
                z = _unwrap_block(r, None if start_count is None else np.asarray(start_count),
                                  bits)
            else:
                z = _unwrap_after(r, prev_raw, prev_count, bits)
            prev_raw, prev_count = r[-1], z[-1]
            res = demod.process(z, where=where)
            if fields is None:
                fields = OUTPUT_FIELDS + (("rejected",) if res.rejected is not None else ())
            stop = a + r.shape[0]
            out = {f: getattr(res, f) for f in fields}
            out["counts"] = z
            lo, hi = max(a, begin), min(stop, end)  # this piece's rows of the segment
            if lo < hi:
                for f, v in out.items():
                    if out_paths is None:
                        kept.setdefault(f, []).append(v[lo - a:hi - a])
                    elif f in writers:
                        writers[f].write(lo, v[lo - a:hi - a])
            lo, hi = max(a, begin), min(stop, end, begin + check)  # the head
            if lo < hi:
                for f in fields:
                    head.setdefault(f, []).append(out[f][lo - a:hi - a])
            lo = max(a, end)  # the tail: past the segment's end
            if lo < stop:
                for f in fields:
                    tail.setdefault(f, []).append(out[f][lo - a:])
    finally:
        for w in writers.values():
            w.close()
    if res is None:
        raise RuntimeError(f"{where}: segment {begin}..{end} read no samples (a bug)")

    def joined(parts: dict, f: str) -> np.ndarray:
        # copies (np.concatenate), not views: a view of a contiguous slice would keep the
        # piece's whole output arrays alive in the worker for as long as the scheduler holds
        # this result
        if f in parts:
            return np.concatenate(parts[f])
        return np.array(getattr(res, f)[:0])

    result = {"tail": {f: joined(tail, f) for f in fields},
              "head": {f: joined(head, f) for f in fields},
              "settings": res.settings}
    if out_paths is None:
        result.update({f: np.concatenate(v) for f, v in kept.items()})
    return result


# --------------------------------------------------------------------------------------------------
# running them


class _Runner:
    """Submit tasks to a dask.distributed Client (``client``), or run them on a local thread pool
    with dask's synchronous scheduler per task (the C cores release the GIL); ``retries`` per task
    on a Client."""

    def __init__(self, client=None, scheduler: str | None = None, workers: int | None = None,
                 retries: int = 2):
        self.client, self.retries = client, retries
        self.scheduler = scheduler
        self._pool = None
        if client is None and scheduler != "sync":
            self._pool = ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1)

    @property
    def parallelism(self) -> int:
        if self.client is not None:
            return max(1, sum(self.client.nthreads().values()))
        return self._pool._max_workers if self._pool is not None else 1

    def submit(self, delayed_obj):
        if self.client is not None:
            return self.client.compute(delayed_obj, retries=self.retries)
        if self._pool is None:
            return _Done(delayed_obj.compute(scheduler="sync"))
        return self._pool.submit(delayed_obj.compute, scheduler="sync")

    def close(self):
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)


class _Done:
    def __init__(self, value):
        self.value = value

    def result(self):
        return self.value


def _in_order(runner: _Runner, make: Callable[[int], object], n: int,
              window: int) -> Iterator:
    """Results of tasks ``make(0) .. make(n - 1)`` in order, at most ``window`` in flight."""
    pending = {}
    nxt = 0
    for i in range(n):
        while nxt < n and nxt < i + window:
            pending[nxt] = runner.submit(make(nxt))
            nxt += 1
        yield pending.pop(i).result()


@dataclass
class ParallelRun:
    """What :func:`iter_segments` decided: the configured demodulator's settings (each axis with
    a ``parallel`` entry), the FIR delay, and the notes (the serial fallback, recomputed cuts)."""

    settings: list
    delay: int
    plan: Plan
    notes: list = field(default_factory=list)


def _candidates_on(client):
    """kalman-iq tuning's candidates spread over ``client``'s workers, one part a worker thread,
    in order: the workers are idle while the client configures, and the configuration is the
    parallel run's serial part (docs/scaling.md)."""
    parts = max(1, sum(client.nthreads().values()))

    def mapper(run, candidates):
        size = -(-len(candidates) // parts)
        futures = [client.submit(kalman_iq_tuning.run_here, run, candidates[i:i + size],
                                 pure=False)
                   for i in range(0, len(candidates), size)]
        return [r for f in futures for r in f.result()]

    return kalman_iq_tuning.candidates_run_by(mapper)


def _configure(x, fs, method, fir_combination, configure_samples, counter_bits, where, settings,
               client=None):
    n = int(x.shape[0])
    n_axes = 1 if x.ndim == 1 else int(x.shape[1])
    first = min(n, int(configure_samples))
    demod = Demodulator(fs=fs, method=method, n_gyros=n_axes, fir_combination=fir_combination,
                        whole_record=first >= n, **settings)
    # read here (threads), not through a cluster: the first chunk would travel back from it.
    # Checked by configure() (as_counts, naming ``where``), as a stream's first chunk is; only a
    # wrapping counter is checked first, to be unwrapped (a second pass over 64 MB was 10 ms)
    head = read(x, 0, first)
    if counter_bits:
        head = CounterUnwrapper(counter_bits).process(as_counts(head, where=where))
    # as process() would with this first chunk; with everything given, designed from the settings
    with _candidates_on(client) if client is not None else contextlib.nullcontext():
        demod.configure(head, where=where)
    return demod, head


def iter_segments(x, fs: float, method: str = DEFAULT_METHOD, *,
                  fir_combination: bool | None = None,
                  counter_bits: int | None = None, segment_samples: int | None = None,
                  configure_samples: int = DEFAULT_CONFIGURE_SAMPLES, client=None,
                  scheduler: str | None = None, workers: int | None = None, retries: int = 2,
                  where: str = "counts", out_paths: dict | None = None,
                  **settings) -> Iterator:
    """The segments of :func:`demodulate`, in order, as ``(start, stop, DemodResult, counts)``
    (with ``out_paths``, see :func:`segment_task`: ``None, None``, the outputs being in the files);
    first yields the :class:`ParallelRun` (the settings, the plan). Memory: a few segments at a
    time."""
    _dask()
    from dask import delayed

    method = method or DEFAULT_METHOD
    if not hasattr(x, "dask"):  # in memory: each task gets its window's slice
        x = np.asarray(x)
    if x.ndim not in (1, 2) or x.shape[0] == 0:
        raise InputError(f"{where}: counts must be 1-D or 2-D and not empty, got shape {x.shape}")
    if counter_bits is not None and not (2 <= int(counter_bits) <= 64):
        raise InputError(f"counter_bits must be a whole number from 2 to 64, got {counter_bits!r}")
    bits = None if counter_bits is None or int(counter_bits) >= 64 else int(counter_bits)
    n = int(x.shape[0])
    demod, head = _configure(x, fs, method, fir_combination, configure_samples, bits, where,
                             settings, client)
    spec = demod  # configured, at sample 0: what every segment starts from
    plan = plan_segments(demod, head, segment_samples)
    del head
    runner = _Runner(client, scheduler, workers, retries)
    if segment_samples is None:
        # tasks that write their outputs hold a piece at a time: one long segment a worker;
        # gathered, a segment's outputs travel back whole, so they stay 2^20 samples or so
        plan = (balance_segments(plan, n, runner.parallelism) if out_paths is None else
                spread_segments(plan, n, runner.parallelism))
    notes = []
    n_seg = -(-n // plan.segment) if plan.rule != "serial" else 1
    if plan.rule == "serial":
        notes.append(f"{where}: ran serially: {plan.details['why']}")
    run = ParallelRun(settings=[{**s, "parallel": plan.report()} for s in demod.settings],
                      delay=demod.delay, plan=plan, notes=notes)
    yield run
    try:
        if plan.rule == "serial":
            for b, res, z in _serial(x, spec, bits, where, run):
                if out_paths is None:
                    yield b, b + len(res), res, z
                    continue
                for f in OUTPUT_FIELDS + ("counts", "rejected"):
                    if f not in out_paths or (f == "rejected" and res.rejected is None):
                        continue
                    write_rows(out_paths[f], b, z if f == "counts" else getattr(res, f))
                yield b, b + len(res), None, None
            return
        piece = _overlap.PIECE_SAMPLES
        starts = [i * plan.segment for i in range(n_seg)]
        warms = [max(0, b - plan.overlap) for b in starts]
        counts_at = _start_counts(x, warms, bits, where, runner, delayed)

        def make(i, overlap=plan.overlap):
            b = starts[i]
            e = min(n, b + plan.segment)
            w = max(0, b - overlap)
            c = min(n, e + plan.check)
            sc = counts_at(w) if bits is not None else None
            # the task reads its own window (no chunk travels through the scheduler)
            return delayed(segment_task, pure=False)(spec, window(x, w, c), w, b, e, sc, bits,
                                                     where, plan.check, out_paths, piece)

        # results are consumed in order (each cut is checked against the one before): a window
        # of tasks in flight keeps the workers fed while an earlier one runs late. With the
        # outputs in files a result is 256 samples a side, so the window can be wide; gathered,
        # each holds its segment's outputs, so it stays narrow (the client's memory)
        in_flight = (8 if out_paths is not None else 2) * runner.parallelism + 1
        prev_tail = None
        last = None
        for i, seg in enumerate(_in_order(runner, make, n_seg, in_flight)):
            overlap = plan.overlap
            while prev_tail is not None and not _seam_ok(prev_tail, seg):
                if starts[i] - overlap <= 0:
                    raise RuntimeError(f"{where}: segment {i} from the record's start differs from "
                                       f"the previous segment's tail (a bug)")
                overlap *= 2
                notes.append(f"{where}: the cut at sample {starts[i]} did not check; recomputed "
                             f"with an overlap of {min(overlap, starts[i])} samples")
                seg = runner.submit(make(i, overlap)).result()
            prev_tail = seg.pop("tail")
            last = seg.pop("settings")
            stop = min(n, starts[i] + plan.segment)
            if out_paths is None:
                yield starts[i], stop, _as_result(seg, fs, run), seg["counts"]
            else:
                yield starts[i], stop, None, None
        for s, t in zip(run.settings, last or []):  # where the tracker ended, as serially
            if "dither_hz_tracked" in t:
                s["dither_hz_tracked"] = t["dither_hz_tracked"]
    finally:
        runner.close()


def _start_counts(x, warms, bits, where, runner, delayed):
    """The exact unwrapped count at each warm-up start (a pass of integer step sums)."""
    if bits is None:
        return None
    n = int(x.shape[0])
    anchors = sorted(set(warms))
    first = as_counts(read(x, 0, 1), where=where)[0]
    totals = {}

    def make(j):
        a = anchors[j]
        b = anchors[j + 1] if j + 1 < len(anchors) else a
        return delayed(step_total, pure=False)(window(x, a, b + 1), bits, a, where,
                                               _overlap.PIECE_SAMPLES)

    value = np.asarray(first, dtype=np.int64)
    for j, t in enumerate(_in_order(runner, make, len(anchors), 2 * runner.parallelism + 1)):
        totals[anchors[j]] = value.copy()
        value = value + t

    def count_at(w: int):
        if w not in totals:  # a recomputed cut's earlier start: from the anchor before it
            a = max(k for k in totals if k <= w)
            t = runner.submit(delayed(step_total, pure=False)(window(x, a, w + 1), bits, a, where,
                                                              _overlap.PIECE_SAMPLES))
            totals[w] = totals[a] + t.result()
        return totals[w]

    del n
    return count_at


def _seam_ok(tail: dict, seg: dict) -> bool:
    n = tail["zero_lag"].shape[0]
    if n == 0:
        return True
    if "rejected" in tail and not np.array_equal(tail["rejected"], seg["head"]["rejected"][:n]):
        return False
    for f in OUTPUT_FIELDS:
        a = tail[f].reshape(n, -1)
        b = seg["head"][f][:n].reshape(n, -1)
        tol = SEAM_PULSES + 2 * np.spacing(np.abs(a))
        if ((np.abs(a - b) > tol) & ~(np.isnan(a) & np.isnan(b))).any():
            return False
    return True


def _as_result(seg: dict, fs: float, run: ParallelRun) -> DemodResult:
    return DemodResult(zero_lag=seg["zero_lag"], fir=seg["fir"], stripped=seg["stripped"],
                       gains=seg["gains"], fs=fs, delay=run.delay,
                       method=run.settings[0]["method"], settings=run.settings,
                       rejected=seg.get("rejected"))


def _serial(x, spec, bits, where, run: ParallelRun):
    """The whole record on this process, one segment at a time, one demodulator."""
    demod = build_demodulator(spec)
    unwrap = CounterUnwrapper(bits) if bits is not None else None
    n = int(x.shape[0])
    seg = max(run.plan.segment, 1)
    for b in range(0, n, seg):
        raw = as_counts(read(x, b, min(n, b + seg)), where=where, first_sample=b)
        z = unwrap.process(raw) if unwrap is not None else raw
        res = demod.process(z, where=where)
        for s, t in zip(run.settings, res.settings):
            if "dither_hz_tracked" in t:
                s["dither_hz_tracked"] = t["dither_hz_tracked"]
        res.settings = run.settings
        yield b, res, z


def demodulate(x, fs: float, method: str = DEFAULT_METHOD, *, fir_combination: bool | None = None,
               counter_bits: int | None = None, out=None,
               segment_samples: int | None = None,
               configure_samples: int = DEFAULT_CONFIGURE_SAMPLES, client=None,
               scheduler: str | None = None, workers: int | None = None, retries: int = 2,
               **settings) -> DemodResult:
    """Demodulate one long record in parallel segments: :func:`rlgdemod.demodulate`'s output
    (configured from the first ``configure_samples`` as streaming is) to within 1e-9 pulse.

    Parameters
    ----------
    x : dask.array.Array or array_like
        Counts, shape (n,) or (n, axes), chunked in time (e.g. :func:`from_npy` of a memory-mapped
        ``.npy``, ``dask.array.from_zarr``); a NumPy array is wrapped.
    fs, method, fir_combination, **settings
        As :func:`rlgdemod.demodulate` (no ``pickoff``, no ``t``): ``fs`` is required, and
        ``zero_lag=`` is the deprecated name of ``fir_combination=`` (a DeprecationWarning).
    counter_bits : int, optional
        The counts are a wrapping counter of that width: unwrapped exactly across segments.
    out : str or Path, optional
        A folder: the outputs are written there segment by segment as memory-mapped ``.npy``
        files (``zero_lag.npy``, ``fir.npy``, ``stripped.npy``, ``gains.npy``, ``counts.npy``,
        ``rejected.npy``: where the read-error guard held the estimate) and
        returned memory-mapped, so that a record larger than memory never is in memory whole.
        Without it the result is gathered in memory.
    segment_samples : int, optional
        Samples per task. Default with ``out``: one segment a worker, all of one length, at
        least 2^20 samples or 12 overlaps (a task reads and demodulates its window 2^18 samples
        at a time, so its memory does not grow with its segment); without ``out`` (the results
        travel back whole): 2^20, or 12 overlaps when that is longer, then evened out so that
        every worker gets as many segments, all of one length.
    configure_samples : int
        Samples of the record's start that configuration reads (default 2^23, as the command line).
    client : distributed.Client, optional
        Where the tasks run (retried ``retries`` times); default: a local thread pool of
        ``workers`` threads (the C core releases the GIL), or ``scheduler="sync"``: this thread.

    Returns
    -------
    DemodResult
        ``settings[axis]["parallel"]``: the rule, the overlap and check lengths, and what they
        were derived from; ``["parallel_notes"]`` any serial fallback or recomputed cut.
    """
    check_sample_rate(fs)  # before anything is written to ``out``
    n = int(x.shape[0])
    shape = (n,) if len(x.shape) == 1 else (n, int(x.shape[1]))
    shapes = {f: shape + (2,) if f == "gains" else shape for f in OUTPUT_FIELDS}
    shapes["counts"] = shape
    shapes["rejected"] = shape
    dtypes = {"counts": np.int64, "rejected": np.uint8}
    out_paths = None
    if out is not None:  # the workers write their segments into these files
        folder = Path(out).resolve()
        folder.mkdir(parents=True, exist_ok=True)
        out_paths = {}
        for f, shp in shapes.items():
            out_paths[f] = str(folder / f"{f}.npy")
            create_npy(out_paths[f], shp, dtypes.get(f, np.float64))
        arrays = None
    else:
        arrays = {f: np.zeros(shp, dtype=dtypes.get(f, np.float64)) for f, shp in shapes.items()}
    it = iter_segments(x, fs, method, fir_combination=fir_combination, counter_bits=counter_bits,
                       segment_samples=segment_samples, configure_samples=configure_samples,
                       client=client, scheduler=scheduler, workers=workers, retries=retries,
                       out_paths=out_paths, **settings)
    run = next(it)
    done = 0
    for start, stop, res, counts in it:
        if arrays is not None:
            for f in OUTPUT_FIELDS:
                arrays[f][start:stop] = getattr(res, f)
            arrays["counts"][start:stop] = counts
            if res.rejected is not None:
                arrays["rejected"][start:stop] = res.rejected
        done = stop
    if done != n:
        raise RuntimeError(f"{done} of {n} samples demodulated (a bug)")
    if out_paths is not None:
        arrays = {f: np.load(p, mmap_mode="r") for f, p in out_paths.items()}
    settings_out = [{**s, "parallel_notes": list(run.notes)} for s in run.settings]
    return DemodResult(zero_lag=arrays["zero_lag"], fir=arrays["fir"],
                       stripped=arrays["stripped"], gains=arrays["gains"], fs=float(fs),
                       delay=run.delay, method=run.settings[0]["method"], settings=settings_out,
                       rejected=arrays["rejected"].view(bool))  # 0/1 bytes: no copy


def from_npy(path, chunk_samples: int = DEFAULT_SEGMENT_SAMPLES):
    """A Dask array of a ``.npy`` file whose tasks memory-map it by path (so that a cluster's
    workers read their own chunks; nothing of the file travels in the task graph), and whose
    segments' windows the tasks read by offset."""
    _dask()
    return _blocks_from_npy(path, chunk_samples)
