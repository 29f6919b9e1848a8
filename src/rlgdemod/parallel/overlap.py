"""How much overlap makes a warm-started segment the serial pass: the rule per method, measured or
derived from the record's first chunk, and the :class:`Plan` of the cuts.

:mod:`rlgdemod.parallel.segments` explains the rules and runs the segments; this module decides
them (:func:`plan_segments`) and builds each segment's demodulator (:func:`build_demodulator`).
"""

from __future__ import annotations

import copy
import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from rlgdemod.api import Demodulator
from rlgdemod.result import DemodResult

#: The state difference (pulses) below which a warm-started segment counts as the serial pass: the
#: analytic rule's bound on the closed loop.
FORGET_PULSES = 1e-12

#: ... and the measured rule's, on the outputs. Not 1e-12: kalman-iq's phasor (about 500 pulses)
#: between two runs settles at 0.5-1.5e-12 (5-15 of its ulps) and stays there, the rounding of the
#: tracker's learned drift, a loop that contracts by only 1 - gain/2 a block (docs/scaling.md);
#: every cut is checked to 1e-9 besides.
MEASURED_FORGET_PULSES = 1e-10

#: Samples of the first chunk the forgetting measurement reads (65 s at 4 kHz).
MEASURE_MAX_SAMPLES = 1 << 18

#: Default segment length, samples (2^20: 4.4 min at 4 kHz; ~70 MB of work arrays per axis), or
#: SEGMENT_OVERLAPS overlaps when that is longer (the warm-up then costs at most 1/12 more work).
DEFAULT_SEGMENT_SAMPLES = 1 << 20
SEGMENT_OVERLAPS = 12

#: A segment task reads and demodulates its window this many samples at a time (one demodulator:
#: a stream), so that a worker holds one piece's counts and outputs (~14 MB a piece and axis)
#: however long its segment is.
PIECE_SAMPLES = 1 << 18

#: The measured overlap is this many times the samples the measurement took to forget (every cut
#: is checked, so the margin buys fewer recomputed cuts, not correctness).
MEASURE_MARGIN = 1.25

#: The outputs a segment hands on and the cuts are checked on.
OUTPUT_FIELDS = ("zero_lag", "fir", "stripped", "gains")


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
    n = min(head.shape[0], int(demod.fs))
    z = head.reshape(head.shape[0], -1)[:n].astype(np.float64)  # the first second's only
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
    ``tol_extra`` pulses plus two ulps of ``a``'s value (two NaNs agree; a NaN against a number
    is not counted, as no difference is larger than a tolerance)."""
    n = len(b)
    bad = np.zeros(n, dtype=bool)
    for f in OUTPUT_FIELDS:
        x = np.asarray(getattr(a, f))[a0:a0 + n].reshape(n, -1)
        y = np.asarray(getattr(b, f)).reshape(n, -1)
        diff = np.abs(x - y)
        # the ulps (np.spacing, the costly part) only where the difference is above tol_extra:
        # the same samples, since the ulps are never negative (0.02 s less before any task)
        rows, cols = np.nonzero(diff > tol_extra)
        if rows.size:
            tol = tol_extra + 2 * np.spacing(np.abs(x[rows, cols]))
            bad[rows[diff[rows, cols] > tol]] = True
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
    bad = np.flatnonzero(_differs(serial, fresh, s, MEASURED_FORGET_PULSES))
    n = 0 if bad.size == 0 else int(bad[-1]) + 1
    if n > (m - s) * 3 // 4:
        return None, (f"a demodulator started at sample {s} of the first chunk had not "
                      f"forgotten its start {m - s} samples later (more than "
                      f"{MEASURED_FORGET_PULSES:g} pulse from the serial pass up to sample "
                      f"{s + n - 1})")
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


def balance_segments(plan: Plan, n: int, parallelism: int) -> Plan:
    """The default segments (no ``segment_samples`` given) evened out for ``parallelism`` workers:
    as many as the plan's length makes, rounded up to a multiple of ``parallelism`` where the
    segments stay at least SEGMENT_OVERLAPS overlaps long, all of one length (on the tracker's
    grid). A last segment shorter than the others, or one more segment than a multiple of the
    workers, leaves workers idle while the last ones run (8 segments of a 1 h record on 2 workers
    were 7 of 1.86 M samples and one of 1.36 M: 3.5 % longer than the even split)."""
    if plan.rule == "serial" or n <= 0:
        return plan
    count = -(-n // plan.segment)
    p = max(int(parallelism), 1)
    even = -(-count // p) * p
    if even != count and n / even < SEGMENT_OVERLAPS * plan.overlap:
        even = count  # shorter segments would cost more than the idle worker
    plan.segment = _align_up(-(-n // even), plan.block)
    return plan


def spread_segments(plan: Plan, n: int, parallelism: int) -> Plan:
    """The default segments (no ``segment_samples`` given) of tasks that write their own outputs:
    one a worker, all of one length (on the tracker's grid), as long as the record allows and
    at least the plan's (SEGMENT_OVERLAPS overlaps, or DEFAULT_SEGMENT_SAMPLES). A task's
    memory is its piece's (PIECE_SAMPLES), not its segment's, so nothing bounds the length but
    the work: each cut costs an overlap of extra work and each task a round trip, and every
    worker must have as much to do. The 1 h record of bench/bench_scale.py on 2 workers: 2
    segments of 7.2 M samples, one overlap (1 % more work), where the 2^20-sample segments were
    8 or 9 (7 or 8 overlaps: 7 to 9 % more, and 9 segments gave one worker 5 of them)."""
    if plan.rule == "serial" or n <= 0:
        return plan
    p = max(int(parallelism), 1)
    floor = plan.segment
    count = max(1, min(p, n // max(floor, 1)))
    plan.segment = max(_align_up(-(-n // count), plan.block), plan.block)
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
