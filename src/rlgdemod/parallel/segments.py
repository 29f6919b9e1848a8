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
  1e-12 pulse. When it does not agree within the chunk, the record runs serially, and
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

import copy
import math
from concurrent.futures import ThreadPoolExecutor
import os
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod.api import DEFAULT_METHOD, Demodulator
from rlgdemod.core.counter import CounterUnwrapper, as_counts
from rlgdemod.errors import InputError
from rlgdemod.result import DemodResult

#: The state difference (pulses) below which a warm-started segment counts as the serial pass.
FORGET_PULSES = 1e-12

#: What a checked cut must agree to, pulses (plus two ulps of the angle's magnitude).
SEAM_PULSES = 1e-9

#: Samples of the first chunk the forgetting measurement reads (65 s at 4 kHz).
MEASURE_MAX_SAMPLES = 1 << 18

#: Default segment length, samples (2^20: 4.4 min at 4 kHz; ~70 MB of work arrays per axis), or
#: SEGMENT_OVERLAPS overlaps when that is longer (the warm-up then costs at most 1/12 more work).
DEFAULT_SEGMENT_SAMPLES = 1 << 20
SEGMENT_OVERLAPS = 12

#: The measured overlap is this many times the samples the measurement took to forget (every cut
#: is checked, so the margin buys fewer recomputed cuts, not correctness).
MEASURE_MARGIN = 1.25

#: Default samples read for configuration (the command line's: 2^23, 35 min at 4 kHz).
DEFAULT_CONFIGURE_SAMPLES = 1 << 23

_FIELDS = ("zero_lag", "fir", "stripped", "gains")


def _dask():
    try:
        import dask  # noqa: F401  (the real dask: imports here are absolute)
        import dask.array  # noqa: F401
    except ImportError:
        raise InputError("parallel demodulation needs Dask: pip install \"rlgdemod[dask]\"") from None
    return sys.modules["dask"]


# --------------------------------------------------------------------------------------------------
# a configured demodulator, shipped to the workers


def build_demodulator(configured: Demodulator) -> Demodulator:
    """A fresh copy of the demodulator configured on the record's first chunk, at sample 0 (a
    Demodulator pickles and deep-copies with its compiled state): each segment starts from it.
    On a worker the task's argument is already its own unpickled copy; the copy here keeps tasks
    that share a process (threads) apart."""
    return copy.deepcopy(configured)


# --------------------------------------------------------------------------------------------------
# how much overlap


def _align_up(n: int, block: int) -> int:
    return -(-int(n) // block) * block


def _track_block(demod: Demodulator) -> int:
    """The frequency tracker updates every ``iq_track_block`` samples counted from the record's
    start: warm-up starts on that grid keep its phase."""
    if demod.method != "kalman-iq":
        return 1
    blocks = {int(s["iq_track_block"]) for s in demod.settings if s["iq_track_gain"] > 0}
    return math.lcm(*blocks) if blocks else 1


def _state_scale(head: np.ndarray, demod: Demodulator) -> float:
    """Ten times the largest state the record shows: its per-sample increment (rate) and the
    dither's amplitude (from the increment's peak, amplitude ~ peak * fs / (2 pi f_d))."""
    z = head.reshape(head.shape[0], -1).astype(np.float64)
    n = min(z.shape[0], int(demod.fs))
    inc = np.abs(np.diff(z[:n], axis=0)).max() if n > 1 else 1.0
    fd = min(float(s["dither_hz"]) for s in demod.settings)
    return 10.0 * max(1.0, float(inc), float(inc) * demod.fs / (2 * math.pi * fd))


def _closed_loop_overlap(design, scale: float) -> tuple[int, float]:
    """The least n with ||((I - K H) F)^n||_2 * scale < FORGET_PULSES, and the spectral radius."""
    F, H, K = design.F, design.H, design.gain
    A = (np.eye(F.shape[0]) - np.outer(K, H)) @ F
    rho = float(np.max(np.abs(np.linalg.eigvals(A))))
    if not rho < 1:
        return -1, rho
    step = 16
    As = np.linalg.matrix_power(A, step)
    P = np.eye(A.shape[0])
    n = 0
    while np.linalg.norm(P, 2) * scale >= FORGET_PULSES:
        P = As @ P
        n += step
        if n > 1 << 26:
            return -1, rho
    return n, rho


def _differs(a: DemodResult, b: DemodResult, a0: int, tol_extra: float = 0.0) -> np.ndarray:
    """Per sample of ``b``: whether any output differs from ``a``'s (from ``a0`` on) by more than
    SEAM_PULSES... FORGET_PULSES + two ulps (``tol_extra`` chooses the pulses)."""
    n = len(b)
    bad = np.zeros(n, dtype=bool)
    for f in _FIELDS:
        x = np.asarray(getattr(a, f))[a0:a0 + n].reshape(n, -1)
        y = np.asarray(getattr(b, f)).reshape(n, -1)
        both_nan = np.isnan(x) & np.isnan(y)
        tol = tol_extra + 2 * np.spacing(np.abs(x))
        bad |= ((np.abs(x - y) > tol) & ~both_nan).any(axis=1)
    return bad


def _measured_overlap(spec: dict, head: np.ndarray, block: int) -> tuple[int | None, str]:
    m = min(head.shape[0], MEASURE_MAX_SAMPLES)
    s = _align_up(m // 4, block)
    if m - s < 1024:
        return None, f"the first chunk ({head.shape[0]} samples) is too short to measure"
    with ThreadPoolExecutor(2) as pool:  # the C core releases the GIL: both runs at once
        a = pool.submit(build_demodulator(spec).process, head[:m])
        b = pool.submit(build_demodulator(spec).process, head[s:m])
        serial, fresh = a.result(), b.result()
    bad = np.flatnonzero(_differs(serial, fresh, s, FORGET_PULSES))
    n = 0 if bad.size == 0 else int(bad[-1]) + 1
    if n > (m - s) * 3 // 4:
        return None, (f"a demodulator started at sample {s} of the first chunk had not "
                      f"forgotten its start {m - s} samples later (more than {FORGET_PULSES:g} "
                      f"pulse from the serial pass up to sample {s + n - 1})")
    return n, f"started at sample {s} of the first chunk, equal to the serial pass after {n} samples"


@dataclass
class Plan:
    """How a record is cut: ``rule`` (exact, analytic, measured, serial), ``overlap`` and
    ``check`` samples, the segment length, and what the rule measured (``details``)."""

    rule: str
    overlap: int
    check: int
    segment: int
    block: int = 1
    details: dict = field(default_factory=dict)

    def report(self) -> dict:
        return {"rule": self.rule, "overlap_samples": self.overlap, "check_samples": self.check,
                "segment_samples": self.segment, "warmup_grid_samples": self.block,
                **self.details}


def plan_segments(demod: Demodulator, head: np.ndarray, segment_samples: int | None) -> Plan:
    """The overlap that makes a warm-started segment the serial pass, for the configured
    ``demod`` and the record's unwrapped first chunk ``head`` (see the module's notes); segments
    of ``segment_samples``, or by default of DEFAULT_SEGMENT_SAMPLES or SEGMENT_OVERLAPS
    overlaps, the longer."""
    plan = _plan(demod, head, segment_samples or DEFAULT_SEGMENT_SAMPLES)
    if segment_samples is None:
        plan.segment = max(plan.segment, _align_up(SEGMENT_OVERLAPS * plan.overlap, plan.block))
    return plan


def _plan(demod: Demodulator, head: np.ndarray, segment_samples: int) -> Plan:
    spec = demod
    block = _track_block(demod)
    taps = max(int(s["fir_taps"]) for s in demod.settings)
    seg = _align_up(max(int(segment_samples), 1), block)
    check = _align_up(256, block)
    method = demod.method
    if method == "fir":
        return Plan("exact", _align_up(taps, block), check, seg, block,
                    {"why": "the FIR's window: fir_taps samples"})
    if method == "integer-period":
        period = max(float(s.get("period_samples_used") or s["fs_hz"] / s["dither_hz"])
                     for s in demod.settings)
        n = taps + int(math.ceil(period)) + 1
        return Plan("exact", _align_up(n, block), check, seg, block,
                    {"why": "the FIR's window and the moving average's period (an exact integer sum)"})
    if method == "kalman-iq" and block == 1:  # no tracking: linear and time-invariant
        scale = _state_scale(head, demod)
        worst, rhos = 0, []
        for ax in demod._channels:  # each axis's designed filter (F, H, K): no public accessor yet
            n, rho = _closed_loop_overlap(ax.core.design, scale)
            rhos.append(rho)
            if n < 0:
                return Plan("serial", 0, 0, seg, block, {
                    "why": f"the closed loop (I-KH)F does not decay (spectral radius {rho:.6g})"})
            worst = max(worst, n)
        return Plan("analytic", _align_up(max(worst, taps), block), check, seg, block, {
            "why": f"||((I-KH)F)^n|| * {scale:.3g} pulses < {FORGET_PULSES:g} pulse",
            "spectral_radius": rhos, "state_scale_pulses": scale})
    n, how = _measured_overlap(spec, head, block)
    why = ("the frequency tracker's state" if method == "kalman-iq" else
           "the adaptive gains' state")
    if n is None:
        return Plan("serial", 0, 0, seg, block, {
            "why": f"method {method!r}: {why} forgets at a rate the data sets (never without "
                   f"dither); {how}: run serially"})
    return Plan("measured", _align_up(max(int(MEASURE_MARGIN * n), taps), block), check, seg,
                block, {
        "why": f"{why} forgets only while the dither excites it (no bound for every record): "
               f"{MEASURE_MARGIN:g} times the samples measured, every cut checked",
        "measured": how, "measured_samples": n})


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


def step_total(raw, bits: int, first_sample: int, where: str) -> np.ndarray:
    """Task: unwrapped(last) - unwrapped(first) of a raw block (per axis), exact int64."""
    raw = as_counts(np.asarray(raw), where=where, first_sample=first_sample)
    shift = 64 - bits
    step = ((raw[1:] - raw[:-1]) << shift) >> shift
    return step.sum(axis=0)


def segment_task(spec: dict, raw, warm: int, begin: int, end: int, start_count, bits,
                 where: str, check: int, out_paths: dict | None = None) -> dict:
    """Task: demodulate raw samples ``warm .. end + check`` from a fresh configured demodulator.

    The outputs of ``begin .. end`` (and the ``counts``) are returned, or with ``out_paths``
    (name -> a ``.npy`` file of the whole record's shape, on a file system this worker sees)
    written into those files in place (memory-mapped: only this segment's pages), so that they do
    not travel back; written again, the same, when the task is retried. Always returned: the
    first ``check`` outputs of ``begin ..`` (``head``) and those past ``end`` (``tail``, the raw
    block's last samples), which the cuts are checked with."""
    raw = as_counts(np.asarray(raw), where=where, first_sample=warm)
    z = _unwrap_block(raw, None if start_count is None else np.asarray(start_count), bits)
    res = build_demodulator(spec).process(z, where=where)
    k, m = begin - warm, end - warm
    fields = _FIELDS + (("rejected",) if res.rejected is not None else ())
    kept = {f: getattr(res, f)[k:m] for f in fields}
    out = {"tail": {f: np.ascontiguousarray(getattr(res, f)[m:]) for f in fields},
           "head": {f: np.ascontiguousarray(kept[f][:check]) for f in fields},
           "settings": res.settings}
    kept["counts"] = z[k:m]
    if out_paths is None:
        out.update({f: np.ascontiguousarray(a) for f, a in kept.items()})
    else:
        for f, a in kept.items():
            if f not in out_paths:
                continue
            target = np.load(out_paths[f], mmap_mode="r+")
            target[begin:end] = a
            target.flush()
            del target
    return out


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


def _configure(x, fs, method, zero_lag, configure_samples, counter_bits, where, settings):
    n = int(x.shape[0])
    n_axes = 1 if x.ndim == 1 else int(x.shape[1])
    first = min(n, int(configure_samples))
    demod = Demodulator(fs=fs, method=method, n_gyros=n_axes, fir_combination=zero_lag,
                        whole_record=first >= n, **settings)
    # read here (threads), not through a cluster: the first chunk would travel back from it
    head_raw = as_counts(np.asarray(x[:first].compute(scheduler="threads")
                                    if hasattr(x, "compute") else x[:first]), where=where)
    head = CounterUnwrapper(counter_bits).process(head_raw) if counter_bits else head_raw
    # as process() would with this first chunk; with everything given, designed from the settings
    demod.configure(head, where=where)
    return demod, head


def iter_segments(x, fs: float = 4000.0, method: str | None = None, *, zero_lag=None,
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
    import dask.array as dask_array
    from dask import delayed

    method = method or DEFAULT_METHOD
    if not hasattr(x, "dask"):
        x = dask_array.from_array(np.asarray(x),
                                  chunks=max(1, int(segment_samples or DEFAULT_SEGMENT_SAMPLES)))
    if x.ndim not in (1, 2) or x.shape[0] == 0:
        raise InputError(f"{where}: counts must be 1-D or 2-D and not empty, got shape {x.shape}")
    if counter_bits is not None and not (2 <= int(counter_bits) <= 64):
        raise InputError(f"counter_bits must be a whole number from 2 to 64, got {counter_bits!r}")
    bits = None if counter_bits is None or int(counter_bits) >= 64 else int(counter_bits)
    n = int(x.shape[0])
    demod, head = _configure(x, fs, method, zero_lag, configure_samples, bits, where, settings)
    spec = demod  # configured, at sample 0: what every segment starts from
    plan = plan_segments(demod, head, segment_samples)
    del head
    runner = _Runner(client, scheduler, workers, retries)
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
                for f in _FIELDS + ("counts", "rejected"):
                    if f not in out_paths or (f == "rejected" and res.rejected is None):
                        continue
                    target = np.load(out_paths[f], mmap_mode="r+")
                    target[b:b + len(res)] = z if f == "counts" else getattr(res, f)
                    target.flush()
                    del target
                yield b, b + len(res), None, None
            return
        starts = [i * plan.segment for i in range(n_seg)]
        warms = [max(0, b - plan.overlap) for b in starts]
        counts_at = _start_counts(x, warms, bits, where, runner, delayed)

        def make(i, overlap=plan.overlap):
            b = starts[i]
            e = min(n, b + plan.segment)
            w = max(0, b - overlap)
            c = min(n, e + plan.check)
            sc = counts_at(w) if bits is not None else None
            return delayed(segment_task, pure=False)(spec, x[w:c], w, b, e, sc, bits, where,
                                                     plan.check, out_paths)

        window = 2 * runner.parallelism + 1
        prev_tail = None
        last = None
        for i, seg in enumerate(_in_order(runner, make, n_seg, window)):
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
    first = as_counts(np.asarray(x[:1].compute()), where=where)[0]
    totals = {}

    def make(j):
        a = anchors[j]
        b = anchors[j + 1] if j + 1 < len(anchors) else a
        return delayed(step_total, pure=False)(x[a:b + 1], bits, a, where)

    value = np.asarray(first, dtype=np.int64)
    for j, t in enumerate(_in_order(runner, make, len(anchors), 2 * runner.parallelism + 1)):
        totals[anchors[j]] = value.copy()
        value = value + t

    def count_at(w: int):
        if w not in totals:  # a recomputed cut's earlier start: from the anchor before it
            a = max(k for k in totals if k <= w)
            t = runner.submit(delayed(step_total, pure=False)(x[a:w + 1], bits, a, where))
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
    for f in _FIELDS:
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
        raw = as_counts(np.asarray(x[b:b + seg].compute()), where=where, first_sample=b)
        z = unwrap.process(raw) if unwrap is not None else raw
        res = demod.process(z, where=where)
        for s, t in zip(run.settings, res.settings):
            if "dither_hz_tracked" in t:
                s["dither_hz_tracked"] = t["dither_hz_tracked"]
        res.settings = run.settings
        yield b, res, z


def demodulate(x, fs: float = 4000.0, method: str | None = None, *, zero_lag=None,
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
    fs, method, zero_lag, **settings
        As :func:`rlgdemod.demodulate` (no ``pickoff``).
    counter_bits : int, optional
        The counts are a wrapping counter of that width: unwrapped exactly across segments.
    out : str or Path, optional
        A folder: the outputs are written there segment by segment as memory-mapped ``.npy``
        files (``zero_lag.npy``, ``fir.npy``, ``stripped.npy``, ``gains.npy``, ``counts.npy``,
        ``rejected.npy``: where the read-error guard held the estimate) and
        returned memory-mapped, so that a record larger than memory never is in memory whole.
        Without it the result is gathered in memory.
    segment_samples : int, optional
        Samples per task (default: 2^20, or 12 overlaps when that is longer).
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
    n = int(x.shape[0])
    shape = (n,) if len(x.shape) == 1 else (n, int(x.shape[1]))
    shapes = {f: shape + (2,) if f == "gains" else shape for f in _FIELDS}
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
            np.lib.format.open_memmap(out_paths[f], mode="w+", shape=shp,
                                      dtype=dtypes.get(f, np.float64)).flush()
        arrays = None
    else:
        arrays = {f: np.zeros(shp, dtype=dtypes.get(f, np.float64)) for f, shp in shapes.items()}
    it = iter_segments(x, fs, method, zero_lag=zero_lag, counter_bits=counter_bits,
                       segment_samples=segment_samples, configure_samples=configure_samples,
                       client=client, scheduler=scheduler, workers=workers, retries=retries,
                       out_paths=out_paths, **settings)
    run = next(it)
    done = 0
    for start, stop, res, counts in it:
        if arrays is not None:
            for f in _FIELDS:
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
                       rejected=arrays["rejected"].astype(bool))


def from_npy(path, chunk_samples: int = DEFAULT_SEGMENT_SAMPLES):
    """A Dask array of a ``.npy`` file whose tasks memory-map it by path (so that a cluster's
    workers read their own chunks; nothing of the file travels in the task graph)."""
    _dask()
    import dask.array as dask_array
    from dask import delayed

    path = str(Path(path).resolve())
    a = np.load(path, mmap_mode="r", allow_pickle=False)
    n = a.shape[0]
    parts = []
    for b in range(0, n, chunk_samples):
        e = min(n, b + chunk_samples)
        d = delayed(_read_npy, pure=True)(path, b, e)
        parts.append(dask_array.from_delayed(d, shape=(e - b,) + a.shape[1:], dtype=a.dtype))
    return dask_array.concatenate(parts, axis=0) if len(parts) > 1 else parts[0]


def _read_npy(path: str, start: int, stop: int) -> np.ndarray:
    return np.array(np.load(path, mmap_mode="r", allow_pickle=False)[start:stop])
