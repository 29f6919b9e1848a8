"""Kalman-iq's noise parameters from the record itself: the tuning search and its guards.

:func:`tune_iqkf` runs each candidate (``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor``) of
:data:`TUNE_CANDIDATES` behind the C core and scores it against the aligned FIR (the seed paper's
yardstick, no truth needed), then by the innovations' likelihood; :func:`tune_for_stream` is the
policy a demodulator applies (where to tune, the manoeuvre-safe floor :data:`Q_BODY_SAFE`).
The estimator itself, its design and NumPy reference, is :mod:`rlgdemod.methods.kalman_iq`;
docs/zero_latency_estimator.md, sections 5 and 6, says why each criterion is there.

Examples
--------
>>> from rlgdemod.methods.kalman_iq_tuning import Q_BODY_SAFE, TUNE_CANDIDATES
>>> Q_BODY_SAFE, len(TUNE_CANDIDATES)
(0.001, 44)
"""

from __future__ import annotations

import contextlib
import contextvars
import math

import numpy as np

from rlgdemod.core import binding as _core
from rlgdemod.errors import InputError
from rlgdemod.design.autoconfig import detect_vibration_lines
from rlgdemod.methods.kalman_iq import DEFAULT_IQ, design_iqkf
from rlgdemod.threads import on_one_blas_thread

#: Tuning runs each candidate with agility at this threshold, sigma: shocks (tens of sigma) still
#: start an episode, so a shock in the window does not wreck the candidate's score, but the ordinary
#: manoeuvres that the candidates themselves must follow do not.
TUNE_AGILE_SIGMA = 20.0

#: Smoothed FIR acceleration, pulses/sample^2, from which on motion is a shock (agility's business):
#: 1 pulse/sample^2 = 2071 deg/s^2 at 4 kHz and 0.466 arcsec/pulse, 5x the radar scan's 400 deg/s^2
#: steps; the simulator's 200 deg/s shock with 5 ms edges reads 9.9. Tuning scores no sample within
#: SHOCK_PAD samples of one, and the manoeuvre guard does not take one for a manoeuvre.
SHOCK_ACCEL = 1.0

#: Samples around a shock that tuning leaves out (the FIR's length and the smoothing, each side).
SHOCK_PAD = 128

#: Candidates whose score is within this fraction of the best one's, with the same dither model and
#: a body up to Q_BODY_SAFE, are a tie, and the most agile body among them is taken: within the
#: window they are equal, and beyond it (the rest of the record, where tuning did not look) the more
#: agile body follows a harder manoeuvre (dropped_samples, seed 5: q_b 3e-4 and 1e-3 scored 0.2408
#: and 0.2429 on the first 4 s; 1.02 and 0.73 pulses max at 4.75 s). Not beyond Q_BODY_SAFE: there
#: the quieter body is the better one (radar_scan, seed 1: 1e-3 and 3e-3 tie, 0.209 and 0.227 RMS).
TIE_FRACTION = 0.01

#: When the best body is already one for manoeuvres (q_b at least MANOEUVRE_TIE_BODY: the window
#: has them), the tie is TIE_FRACTION_MANOEUVRE wide: there the FIR-aligned scores of neighbouring
#: bodies differ by noise while their maxima do not. The turntable (bench/field_sweep.py's, 6 s,
#: default gyro), q_b 1e-3 against 3e-4: scores -2.6, -1.1, +2.3 and +1.4 % apart (seeds 1, 40, 41,
#: 45), maxima after 1 s 0.72-0.93 against 1.00-1.13 pulses on seeds 40-46 (2-3 % of the score
#: apart, 3e-4 picked: 1.02-1.13). Not for quiet bodies: on fast sine tracking (5 deg at 1 Hz) seed
#: 27, 3e-6 and 1e-5 are 2.1 % apart, and 1e-5 is 11 % worse RMS (0.109 against 0.121).
MANOEUVRE_TIE_BODY = 1e-4
TIE_FRACTION_MANOEUVRE = 0.03

#: When the window held a shock (shock_seen) and the pick is the loosest dither model
#: (``iq_q_phasor`` 0.5, LOOSEST_DITHER), the next one (0.2, SHOCK_DITHER) with the same body is
#: taken if its score is within this fraction of the pick's: the score leaves the shock's samples
#: out (shock_free), and inside a shock the loose phasor walk takes the body's fall edge for a
#: dither change (the error rings at the dither frequency, 4-7 pulses 3-5 samples past the fall's
#: end). bench/field_sweep.py's 200 deg/s shocks, noise_mild gyro (0.2), at rest and on 30 deg/s,
#: seeds 40-59: the 17 records that picked 0.5 had 0.2 within 0.1-3.6 % of its score, and 0.2
#: gave them 1.8-5.1 pulses max instead of 3.6-6.7 (worst 6.70 -> 5.05, RMS 0.184 -> 0.141; the
#: largest 20 ms after 0.59 both). Only one step: the stiffest within 4 % (0.1 too) put seed 66
#: on 30 deg/s at 6.75 (2.68 with 0.2) and 1.32 pulses 20 ms after, a drive jump after the shock
#: that 0.1 follows too slowly. Fresh seeds 80-99: 3 records above 6 -> 1
#: (docs/zero_latency_estimator.md, section 5.2).
SHOCK_TIE_FRACTION = 0.04
LOOSEST_DITHER = (0.03, 0.5)
SHOCK_DITHER = (0.01, 0.2)

#: Tuning's second criterion, the innovations' likelihood: when a candidate with the same dither
#: model and a more agile body explains the innovations better than the FIR-aligned choice by more
#: than this (mean negative log-likelihood per sample, nats), it is taken instead: body vibration
#: that the FIR's 30 Hz pass band hides is angle (docs/zero_latency_estimator.md, section 5.3).
NLL_MARGIN = 0.05

#: The least agile of the vibration bodies (the candidates from here up): a body this agile is
#: needed only where the body moves faster than the FIR's 30 Hz pass band shows, and there the
#: FIR-aligned scores of all of them are within noise of each other (5.376 to 5.470 pulses for
#: q_b 0.03 to 0.3 on 50-150 Hz band vibration with 0.2 drive noise, seed 20; the one picked by
#: 0.1 %, q_b = 0.3, gave 0.859 / 5.42 pulses where q_b = 0.1 gives 0.539 / 3.33): once the pick is
#: one of them, the likelihood chooses among them all, of any dither model.
VIBRATION_BODY = 1e-2
#: The least agile pick whose window is searched for vibration lines (the mode search, from
#: VIBRATION_BODY down to this): a line the FIR's pass band half shows (30 pulses at 30-50 Hz) is
#: followed by the FIR-aligned pick with a body of only 1e-4 to 3e-3, never reaching the vibration
#: bodies, and 0.17-0.23 pulse RMS where a mode gives ~0.11 (docs, section 5.3). Not below: a
#: quiet pick leaves the search off where the 560 Hz gyro's spectrum shows lines of its own.
MODE_SEARCH_BODY = 1e-4

#: Candidates :func:`tune_iqkf` tries: (iq_q_body, iq_q_envelope, iq_q_phasor). Four dither models,
#: from stiff (a steady drive: the phasor hardly moves, so a step of body acceleration cannot hide in
#: it) to loose (strong noise injection), times seven body-noise levels from a gyro at rest to
#: 400 deg/s^2 acceleration steps. The stiff model is what reaches the radar scan's target: with the
#: loose ones an acceleration step is partly taken for a dither change (docs/zero_latency_estimator.md).
#: Then, for angular vibration (up to 150 Hz and 30 pulses at a 343 Hz dither), four more agile
#: bodies with the two stiffer dither models and two for drive noise whose envelope rate is loose
#: but whose phasor is not (q_p 0.02, 0.05: a loose phasor is a wide notch that competes with the
#: agile body): with the stiff ones alone the drive's amplitude wander went to the body, 3.2 / 20.7
#: pulses on 30 pulses at 150 Hz with 0.8 drive noise, seed 20; (0.02, 0.05) gives 0.92 / 7.5,
#: the loose models of the quiet bodies (0.01, 0.2) 1.02 / 8.3 and (0.03, 0.5) 1.04-1.07 /
#: 6.5-7.8. Only the likelihood criterion picks them.
TUNE_CANDIDATES = tuple((qb, qe, qp) for qb in (3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3)
                        for qe, qp in ((3e-4, 0.02), (3e-3, 0.1), (0.01, 0.2), (0.03, 0.5))) + \
    tuple((qb, qe, qp) for qb in (1e-2, 3e-2, 0.1, 0.3)
          for qe, qp in ((3e-4, 0.02), (3e-3, 0.1), (0.006, 0.02), (0.02, 0.05)))

#: Vibration modes (issue 10; docs/zero_latency_estimator.md, section 5.3): when tuning's pick is a
#: vibration body and the record shows vibration lines, these candidates (iq_q_body, iq_q_envelope,
#: iq_q_phasor) run with a mode of the body at each line, a phasor at the line's frequency with a
#: random walk of MODE_Q pulses per sample: the body can then be stiff near the dither and follow
#: the vibration all the same, so the drive noise's residue no longer passes into the angle (30
#: pulses at 150 Hz under 0.2 drive noise, seeds 20-27, NumPy prototype: 0.51-0.54 / 2.6-3.5 pulses
#: with the vibration body, 0.150-0.155 / 0.76-1.03 with a mode; bench/vibration_modes_prototype.py).
#: The dither models are the vibration bodies'. The bodies go down to the quiet ones (3e-6, 1e-5):
#: with a mode the body no longer needs to follow the line, and under drive noise injection the
#: stiffer body takes less of each drive jump (30 pulses at 150 Hz on fast tracking, 0.43 drive
#: noise, seeds 20-27: 0.177 / 1.71 pulses with 3e-5, the stiffest offered before and every
#: record's pick; 0.127 / 1.04 with 3e-6, which the likelihood then picks on every record).
MODE_CANDIDATES = tuple((qb, qe, qp) for qb in (3e-6, 1e-5, 3e-5, 1e-4, 1e-3)
                        for qe, qp in ((3e-4, 0.02), (3e-3, 0.1), (0.006, 0.02), (0.02, 0.05)))
#: The nll given to a mode search's candidate that started an agility episode on the tuning window
#: (at TUNE_AGILE_SIGMA): never the pick. 50-150 Hz band noise of 30 pulses under 0.8 drive noise,
#: seed 27, found a line at 142.5 Hz, and the quiet body with the steady drive's dither model and
#: that mode had the best nll with 3 episodes in the window: 56 / 288 pulses on the record, where
#: the vibration body gives 0.78 / 7.5.
MODE_AGILE_NLL = math.inf
#: The agility threshold, sigma, that a mode search's candidates run with (the others run with
#: TUNE_AGILE_SIGMA): a mode's body must also follow the record's manoeuvres without an episode
#: (MODE_AGILE_NLL), and at 20 sigma the turntable's 200 deg/s^2 steps start none in a body that
#: needs 8 of them on the record (q_b 1e-4 beside a 150 Hz mode: 1.35-1.54 pulses max at the steps;
#: 1e-3 0.70-0.87). Measured with bench/field_sweep.py's turntable and 30 pulses at 150 Hz, default
#: gyro, seeds 48-51 (chosen on) and 52-63: worst max 1.54 and 1.45 at 20 sigma, 0.87 and 0.89 at
#: 8; at 10 one seed of four kept 1e-4 (1.40); at the run's own 5 a false episode under 0.8 drive
#: noise dropped a mode (150 Hz tone, seed 20: 1.29 -> 1.63). Every vibration cell of the sweep's
#: gyros on seeds 20-27 is the same at 8 as at 20.
MODE_TUNE_AGILE_SIGMA = 8.0
#: The modes' random walk when the setting ``iq_q_vibration`` is not given.
MODE_Q = DEFAULT_IQ["iq_q_vibration"]
#: What tuning chooses for the modes when it takes them: settings of kalman-iq
#: (rlgdemod.settings.KalmanIQSettings), in ``chosen`` beside the three ``iq_q_*``.
MODE_KEYS = ("iq_vibration_hz", "iq_q_vibration")

#: The smallest iq_q_body that follows the simulator's manoeuvres (turntable 200 deg/s^2, radar scan
#: 400 deg/s^2 acceleration steps) at least as well as the paper's method, RMS and max: the untuned
#: default, and the floor of tuning on a record's start that contained no manoeuvre (streaming).
Q_BODY_SAFE = 1e-3

#: Smoothed angular acceleration of the aligned FIR, pulses/sample^2, above which a tuning window is
#: taken to contain a manoeuvre (0.01 pulses/sample^2 = 1.6e5 pulses/s^2 at 4 kHz, ~21 deg/s^2 at
#: 0.466 arcsec/pulse). At rest quantisation gives ~0.0015 (0.003 under strong noise injection);
#: the simulator's turntable steps give 0.1, the radar scan's 0.19.
MANOEUVRE_ACCEL = 0.01

#: Samples over which the FIR's second difference is averaged to measure the acceleration.
ACCEL_SMOOTH = 40

#: Tuning's score is RMS + MAX_WEIGHT * max of the error against the aligned FIR: a little weight on
#: the worst sample prefers the candidate that follows a manoeuvre when two are close in RMS.
MAX_WEIGHT = 0.1


def _accel_series(z: np.ndarray, taps: np.ndarray) -> np.ndarray:
    """|smoothed FIR acceleration| at each sample of ``z``, pulses/sample^2 (0 where undefined)."""
    m, d = ACCEL_SMOOTH, (len(taps) - 1) // 2
    out = np.zeros(z.shape[0])
    if z.shape[0] < len(taps) + m + 1:
        return out
    x = np.subtract(z, z[0], dtype=np.float64)  # (z - z[0]).astype(float64), in one pass
    f = np.convolve(x, taps, mode="valid")  # angle at sample j + d
    r = np.subtract(f[1:], f[:-1], out=f[:-1])  # np.diff(f), in place
    off = d + m // 2
    a = out[off:off + r.size - m]
    np.subtract(r[m:], r[:-m], out=a)  # the same operations as before, without the temporaries
    np.abs(a, out=a)
    np.divide(a, m, out=a)
    return out


def shock_samples(z: np.ndarray, taps: np.ndarray) -> np.ndarray:
    """True at each sample of ``z`` whose smoothed FIR acceleration is SHOCK_ACCEL or more: what
    :func:`shock_free` and :func:`shock_seen` are made from."""
    return _accel_series(np.asarray(z), np.asarray(taps, dtype=np.float64)) >= SHOCK_ACCEL


def shock_seen(shocks: np.ndarray) -> bool:
    """Whether a window with these :func:`shock_samples` holds a shock of the body: SHOCK_ACCEL or
    more for at least ACCEL_SMOOTH samples in a row, a rate that stayed changed over the whole
    smoothing span. A count error or a gap of the counts passes the threshold too, for a shorter
    run (the FIR's bump over one wrong count: 11-18 samples for 10000-pulse read errors and
    20-sample gaps under drive noise, against 43-55 for the 50-200 deg/s shocks of
    bench/field_sweep.py)."""
    if not shocks.any():
        return False
    run = np.convolve(shocks.astype(np.float64), np.ones(ACCEL_SMOOTH), mode="valid")
    return bool(run.max() >= ACCEL_SMOOTH - 0.5)


def _shock_dither(best, scores):
    """The pick for a window that held a shock: the loosest dither model's pick gives way to
    SHOCK_DITHER with the same body when that scored within SHOCK_TIE_FRACTION (see there)."""
    c = best[0]
    if (c["iq_q_envelope"], c["iq_q_phasor"]) != LOOSEST_DITHER or "iq_vibration_hz" in c:
        return best
    for t in scores:
        if (t[0]["iq_q_body"] == c["iq_q_body"] and "iq_vibration_hz" not in t[0]
                and (t[0]["iq_q_envelope"], t[0]["iq_q_phasor"]) == SHOCK_DITHER
                and t[1] <= (1.0 + SHOCK_TIE_FRACTION) * best[1]):
            return t
    return best


def shock_free(shocks: np.ndarray) -> np.ndarray:
    """True at each sample farther than SHOCK_PAD samples from one of the :func:`shock_samples`
    ``shocks`` (smoothed FIR acceleration of SHOCK_ACCEL or more): where the aligned FIR is a fair
    yardstick."""
    if not shocks.any():
        return np.ones(shocks.size, dtype=bool)
    return np.convolve(shocks.astype(np.float64), np.ones(2 * SHOCK_PAD + 1), mode="same") < 0.5


def fir_acceleration(counts, fir_taps, *, block: int = 1 << 18) -> tuple[float, int]:
    """The largest smoothed angular acceleration of the low-passed angle outside shocks, and where.

    The FIR output's rate (first difference) changes over ``ACCEL_SMOOTH`` samples, divided by
    ``ACCEL_SMOOTH``: pulses/sample^2 (times fs^2 for pulses/s^2). Samples within ``SHOCK_PAD`` of
    a shock (``SHOCK_ACCEL`` or more) are left out: a shock is agility's, not tuning's, and it is
    not a manoeuvre to tune for. Computed block by block, so a record of any length is scanned in
    bounded memory. Returns ``(peak abs, sample index)``; the index is that of the counts, the
    FIR's delay taken out.

    Examples
    --------
    >>> import numpy as np
    >>> k = np.arange(4000.0)
    >>> a, i = fir_acceleration(0.5 * 0.01 * k * k, np.ones(9) / 9)   # 0.01 pulses/sample^2
    >>> round(a, 3)
    0.01
    """
    z = np.asarray(counts)
    taps = np.asarray(fir_taps, dtype=np.float64)
    n = z.shape[0]
    ext = len(taps) + ACCEL_SMOOTH + SHOCK_PAD
    peak, where = 0.0, 0
    for start in range(0, n, block):
        lo, hi = max(start - ext, 0), min(start + block + ext, n)
        a = _accel_series(z[lo:hi], taps)
        bad = a >= SHOCK_ACCEL
        if bad.any():
            a = np.where(np.convolve(bad.astype(np.float64), np.ones(2 * SHOCK_PAD + 1),
                                     mode="same") < 0.5, a, 0.0)
        a = a[start - lo:start - lo + block]
        if a.size:
            j = int(np.argmax(a))
            if a[j] > peak:
                peak, where = float(a[j]), start + j
    return peak, where


def run_here(run, candidates: list) -> list:
    """``[run(c) for c in candidates]``: the candidates run one after the other, here."""
    return [run(c) for c in candidates]


#: How :func:`tune_iqkf` runs its candidates: ``f(run, candidates) -> [run(c) for c in
#: candidates]``, in order (:func:`candidates_run_by` sets another for a while). A context
#: variable, not a module global: each thread (and asyncio task) sees its own, so a cluster's
#: mapper set by one thread's parallel run is not used by another thread tuning at the same time.
_CANDIDATES_RUN_BY: contextvars.ContextVar = contextvars.ContextVar("candidates_run_by",
                                                                     default=run_here)


@contextlib.contextmanager
def candidates_run_by(mapper):
    """Within the block, :func:`tune_iqkf` hands its candidates to ``mapper(run, candidates)``,
    which must return ``[run(c) for c in candidates]`` in order (computed anywhere: each candidate
    is its own design and run, so where it runs changes no number): ``rlgdemod.dask`` spreads them
    over a cluster's workers, idle while the client configures. The mapper is this thread's
    (a context variable): another thread tuning meanwhile runs its own candidates."""
    token = _CANDIDATES_RUN_BY.set(mapper)
    try:
        yield
    finally:
        _CANDIDATES_RUN_BY.reset(token)


@on_one_blas_thread  # the designs' small Riccati solves (rlgdemod.threads)
def tune_iqkf(counts: np.ndarray, fs: float, dither_hz: float, fir_taps: np.ndarray, *,
              coupled_hz=(), seconds: float = 4.0, settle_s: float = 0.5, precision: str = "double",
              candidates=TUNE_CANDIDATES, starts=(0,), guard: bool = True, gaps=None,
              mode_search: bool = True, share_fir: bool = True,
              **settings) -> tuple[dict, list]:
    """Pick the noise parameters from the record itself: the aligned FIR, then the innovations.

    The FIR's output at sample ``k + D`` is the exact low-passed angle of sample ``k``; each candidate
    (``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor``) is run on the first ``seconds`` of the record
    and scored by ``RMS + MAX_WEIGHT max`` of ``zero_lag[k] - fir[k + D]`` after ``settle_s``. No
    truth is needed: this is the seed paper's own yardstick, turned into a criterion. With several
    ``starts`` (sample indices of windows of ``seconds``), a candidate's score is its worst window's:
    the choice must hold where the record is hardest. Each run is behind the read-error guard
    (``guard``), as the demodulation will be, so a bad count in the window scores no candidate.
    ``gaps`` (samples missing before each count, or None) are bridged as in the demodulation, and
    the FIR is aligned by sample number.

    The FIR's 30 Hz pass band hides body motion above it (vibration), so the score alone picks a
    body that filters vibration away. Each candidate's innovations' mean negative log-likelihood
    per sample, ``log S + e^2 / S`` with the steady-state innovation variance ``S`` (``e`` from the
    post-update residual, ``e = (S / r) (stripped - zero_lag)``), says when the body does more than
    the chosen model allows: the candidate with the same dither model and a more agile body that
    explains the innovations best is taken instead when it is better by more than ``NLL_MARGIN``;
    then the dither model is the likelihood's too (the FIR-aligned score that ranked them is as
    blind to the vibration): the candidate with the smallest ``nll`` among those with a body at
    least that agile, of any dither model. A pick that is a vibration body (``iq_q_body`` at least
    :data:`VIBRATION_BODY`), by either criterion, is the smallest ``nll`` among all of them: the
    FIR-aligned score ties them, and may have picked one more agile than the vibration needs.

    Candidates within ``TIE_FRACTION`` of the best score (``TIE_FRACTION_MANOEUVRE`` when the best
    body is one for manoeuvres, at least :data:`MANOEUVRE_TIE_BODY`), with its dither model and a
    body between its and :data:`Q_BODY_SAFE`, are a tie: the most agile body of them is the FIR-aligned choice
    (equal inside the window, it follows a harder manoeuvre beyond it).

    Candidates run with agility at ``TUNE_AGILE_SIGMA`` (only a shock starts an episode), and no
    sample near a shock is scored (:func:`shock_free`): the FIR cannot follow one.

    When the pick's body is at least :data:`MODE_SEARCH_BODY` and the first window shows
    vibration lines (:func:`rlgdemod.design.autoconfig.detect_vibration_lines`; ``mode_search``), the
    :data:`MODE_CANDIDATES` run with a mode of the body at each line (the settings
    ``iq_vibration_hz``, and ``iq_q_vibration`` of ``settings``, default :data:`MODE_Q`), and the
    one with the smallest ``nll`` is taken when it beats the pick by more than ``NLL_MARGIN``.
    Modes given in ``settings`` (``iq_vibration_hz``: the user knows the lines) are in every
    candidate, ``mode_search`` is then off (the caller's policy, :mod:`rlgdemod.methods.registry`),
    and the :data:`MODE_CANDIDATES` run with them whatever the pick: the one with the smallest
    ``nll`` is taken when it beats the pick by more than ``NLL_MARGIN``, as in the search.

    The FIR's output is the same in every candidate that held, followed and bridged nothing (its
    input is then the counts as read), so with ``share_fir`` it is computed once a window and
    those candidates run without it (``rlgd_iqpipe_set_fir``): the FIR costs about three times
    the estimator. A candidate whose guard held a count or followed a jump, or any window with
    gaps, runs with its own FIR, as without ``share_fir``: the scores are the same bit for bit.

    Returns ``(best settings, [(candidate dict, score pulses, nll), ...])``.
    """
    w = max(int(round(seconds * fs)), 1)
    windows = [np.ascontiguousarray(counts[int(a): int(a) + w], dtype=np.int64) for a in starts]
    holes = [None] * len(windows)
    if gaps is not None and np.any(gaps):
        holes = [np.ascontiguousarray(gaps[int(a): int(a) + w], dtype=np.int64) for a in starts]
        for h in holes:
            h[0] = 0  # a window's first sample starts it
    d = (len(fir_taps) - 1) // 2
    s0 = int(round(settle_s * fs))
    for z in windows:
        if z.shape[0] < s0 + d + int(0.25 * fs):
            raise InputError(f"tuning needs at least {(s0 + d) / fs + 0.25:.2f} s of record, have "
                             f"{z.shape[0] / fs:.2f} s")
    shocks = [shock_samples(z, fir_taps) for z in windows]  # once a window: scoring, the pick
    keeps = [shock_free(b) for b in shocks]
    # each window's FIR as a candidate that held and bridged nothing computes it (None: each
    # candidate runs its own); a window where one candidate's guard acted is run with the FIR by
    # the candidates after it here (fir_own: they are likely to act too)
    shared_fir = [None] * len(windows)
    if share_fir:
        plain = _core.IQPipeline(fir_taps, design_iqkf(fs, dither_hz, coupled_hz=coupled_hz,
                                                       **settings),
                                 precision=precision, guard=False, fs=fs)
        for a, (z, h) in enumerate(zip(windows, holes)):
            if h is None:
                plain.reset()
                shared_fir[a] = np.empty(z.shape[0])
                plain.process(z, None, shared_fir[a], None, None, None)
    fir_own = [f is None for f in shared_fir]
    keep_all = [bool(k.all()) for k in keeps]  # no shock: every sample scored, no mask to apply

    def run(cand: dict) -> tuple[dict, float, float]:
        """A candidate's (settings, FIR-aligned score, nll); its vibration modes, or the ones
        given (``settings``), by their settings' names."""
        des = design_iqkf(fs, dither_hz, coupled_hz=coupled_hz, **{**settings, **cand})
        searched_mode = "iq_vibration_hz" in cand  # a mode search's candidate (not lines given)
        pipe = _core.IQPipeline(fir_taps, des, precision=precision,
                                guard={"enabled": guard, "mark_steps": True}, fs=fs,
                                agile_sigma=MODE_TUNE_AGILE_SIGMA if searched_mode
                                else TUNE_AGILE_SIGMA)
        worst, nll, modal_agile = 0.0, -np.inf, False
        for a, (z, h, keep) in enumerate(zip(windows, holes, keeps)):
            n = z.shape[0]
            zl, fir, st = np.empty(n), np.empty(n), np.empty(n)
            held = np.zeros(n, dtype=np.uint8)
            for own in ((True,) if fir_own[a] else (False, True)):
                held[:] = 0
                pipe.set_fir(own)
                pipe.reset()
                pipe.process(z, zl, None if not own else fir, st, None, None, gaps=h,
                             rejected=held)
                if own:
                    break
                g = pipe.guard.stats()
                if not (held.any() or g["rejected"] or g["jumps"] or g["bridged"]):
                    fir = shared_fir[a]  # the counts went in as read: the shared FIR is its
                    break
                fir_own[a] = True  # the guard acted: this window's FIR is the candidate's own
            # a mode candidate that needed agility on the window (a vibration record starts no
            # episode in a design that fits it) has innovations that are not its fixed gain's,
            # so its nll says nothing: it is not a mode search's pick (MODE_AGILE_NLL)
            modal_agile = modal_agile or (searched_mode and des.agility is not None
                                          and pipe.agile_counts()[0] > 0)
            # a count the guard held has the prediction as its output, by design: the first
            # sample of a slip is then off by the slip, in every candidate that caught it;
            # scoring it would favour the candidates too loose to catch it; so is a slip below
            # the threshold until the step detector has found it (marked 2: its window), and
            # scoring that picked a more agile body, worse on the rest of the record
            if held.any():
                zl[held.astype(bool)] = np.nan
            if h is None:
                err = zl[s0:n - d] - fir[s0 + d:]
                if not keep_all[a]:
                    err = err[keep[s0:n - d]]
            else:  # fir[j] is the angle of sample number num[j] - D: pair it with that sample
                num = np.cumsum(h + 1)
                j = np.flatnonzero(np.isin(num - d, num[s0:]))
                i = np.searchsorted(num, num[j] - d)
                # leave out what a gap's bridging touched (its first D samples after it, and the
                # FIR's window over it): the score is the steady tracking, as without gaps
                after = np.cumsum(np.bincount(num[h > 0], minlength=num[-1] + 1))
                touched = after[num[j]] - after[np.maximum(num[i] - 2 * d, 0)] > 0
                err = (zl[i] - fir[j])[~touched & keep[i]]
            err = _finite(err)
            if not err.size:
                err = np.zeros(1)
            worst = max(worst, float(np.sqrt(np.mean(err * err)) + MAX_WEIGHT * np.max(np.abs(err))))
            e = (st - zl)[s0:] * (des.innovation_var / des.r)
            if not keep_all[a]:
                e = e[keep[s0:]]
            e = _finite(e)  # (held counts: no innovation)
            if not e.size:
                e = np.zeros(1)
            nll = max(nll, float(math.log(des.innovation_var)
                                 + np.mean(e * e) / des.innovation_var))
        return cand, worst, (MODE_AGILE_NLL if modal_agile else nll)

    run_all = _CANDIDATES_RUN_BY.get()  # this thread's (candidates_run_by)
    scores = run_all(run, [{"iq_q_body": qb, "iq_q_envelope": qe, "iq_q_phasor": qp}
                           for qb, qe, qp in candidates])
    best_fir = min(scores, key=lambda t: t[1])
    c0 = best_fir[0]
    tie = TIE_FRACTION_MANOEUVRE if c0["iq_q_body"] >= MANOEUVRE_TIE_BODY else TIE_FRACTION
    best_fir = max((t for t in scores if t[1] <= (1.0 + tie) * best_fir[1]
                    and t[0]["iq_q_envelope"] == c0["iq_q_envelope"]
                    and t[0]["iq_q_phasor"] == c0["iq_q_phasor"]
                    and c0["iq_q_body"] <= t[0]["iq_q_body"] <= max(Q_BODY_SAFE, c0["iq_q_body"])),
                   key=lambda t: t[0]["iq_q_body"])
    c0 = best_fir[0]
    agiler = [t for t in scores if t[0]["iq_q_envelope"] == c0["iq_q_envelope"]
              and t[0]["iq_q_phasor"] == c0["iq_q_phasor"] and t[0]["iq_q_body"] >= c0["iq_q_body"]]
    best_nll = min(agiler, key=lambda t: t[2])
    if best_fir[2] - best_nll[2] <= NLL_MARGIN:
        best = best_fir
    else:
        # body motion the FIR hides (vibration): the FIR-aligned score picked the dither model too
        # blind to it, so the likelihood now picks it as well, among bodies at least this agile
        best = min((t for t in scores if t[0]["iq_q_body"] >= best_nll[0]["iq_q_body"]),
                   key=lambda t: t[2])
    if any(shock_seen(b) for b in shocks):
        best = _shock_dither(best, scores)
    if best[0]["iq_q_body"] >= VIBRATION_BODY:
        # a vibration body, however it was reached: the FIR cannot rank these, the likelihood can
        best = min((t for t in scores if t[0]["iq_q_body"] >= VIBRATION_BODY), key=lambda t: t[2])
    if best[0]["iq_q_body"] >= MODE_SEARCH_BODY:
        # vibration lines in the window: modes of the body at their frequencies beside a stiff
        # body (docs/zero_latency_estimator.md, section 5.3), taken when the likelihood says so
        lines = (detect_vibration_lines(windows[0], fs, dither_hz, gaps=holes[0]) if mode_search
                 else [])
        q_vibration = settings.get("iq_q_vibration", MODE_Q)
        if lines:
            modal = run_all(run, [{"iq_q_body": qb, "iq_q_envelope": qe, "iq_q_phasor": qp,
                                   "iq_vibration_hz": [round(f, 4) for f in lines],
                                   "iq_q_vibration": q_vibration}
                                  for qb, qe, qp in MODE_CANDIDATES])
            scores += modal
            best = _likelier(best, modal)
    if settings.get("iq_vibration_hz"):
        # the lines given, in every candidate (whatever the pick, a vibration body too): the
        # mode search's stiff bodies beside them, chosen by the likelihood as the search chooses
        # them. Without this step the FIR-aligned pick
        # took loose dither models (30 pulses at 150 Hz, default / noise_mild / noise_strong
        # gyros, seeds 20-21: 0.20-0.25 pulses RMS); with it the search's own choice (0.13-0.19,
        # the same design as with the line found), and at 50 Hz, 10 pulses, a line the search
        # does not find, 0.10-0.15 instead of its 0.21-0.45
        ran = {tuple(sorted(t[0].items())) for t in scores}
        extra = [c for c in ({"iq_q_body": qb, "iq_q_envelope": qe, "iq_q_phasor": qp}
                             for qb, qe, qp in MODE_CANDIDATES) if tuple(sorted(c.items())) not in ran]
        scores += run_all(run, extra)
        stiff = [t for t in scores if (t[0]["iq_q_body"], t[0]["iq_q_envelope"],
                                       t[0]["iq_q_phasor"]) in MODE_CANDIDATES]
        best = _likelier(best, stiff)
    return dict(best[0]), scores


def _finite(a: np.ndarray) -> np.ndarray:
    """``a[np.isfinite(a)]``, without the copy when every element is finite (the usual case)."""
    ok = np.isfinite(a)
    return a if ok.all() else a[ok]


def _likelier(best: tuple, rivals: list) -> tuple:
    """The rival (settings, score, nll) of least nll when it beats ``best``'s by more than
    NLL_MARGIN per sample, else ``best``: how tune_iqkf takes vibration modes."""
    rival = min(rivals, key=lambda t: t[2])
    return rival if best[2] - rival[2] > NLL_MARGIN else best


def tune_for_stream(z: np.ndarray | None, fs: float, dither_hz: float, fir_taps: np.ndarray, *,
                    coupled_hz=(), precision: str = "double", whole_record: bool = False,
                    seconds: float = 4.0, guard: bool = True, gaps=None, mode_search: bool = True,
                    **iq) -> dict:
    """The tuning policy of a demodulator: :func:`tune_iqkf` on a record's first chunk ``z``
    (unwrapped counts), with its guards; returns the report (``settings["tuning"]``), whose
    ``chosen`` holds the three ``iq_q_*`` (absent when the chunk is too short to tune on).

    It tunes on the record's start and, when ``z`` is the whole record (``whole_record``), on its
    most agile stretch too (worst window's score). On a start alone that held no manoeuvre (a
    stream whose rest is unseen), ``iq_q_body`` is kept at the manoeuvre-safe floor
    :data:`Q_BODY_SAFE`. A first chunk shorter than 1 s + the FIR delay is not tuned on: the
    defaults ``iq`` are used, and the report says so. ``guard`` and ``gaps`` (samples missing
    before each count, or None) are :func:`tune_iqkf`'s; the acceleration is scanned on the
    stretches between gaps (a gap's whole increment in one sample is no acceleration).
    ``mode_search``: :func:`tune_iqkf`'s (off when the lines are given in ``iq``).
    """
    delay = (len(fir_taps) - 1) // 2
    need = int(round(1.0 * fs)) + delay
    if z is None or z.shape[0] < need:
        have = 0 if z is None else z.shape[0]
        return {"skipped": f"first chunk of {have} samples, tuning needs {need}: defaults used "
                           f"(iq_q_body {iq['iq_q_body']:g}, manoeuvre-safe)"}
    win = int(round(seconds * fs))
    to_si = fs * fs  # pulses/sample^2 -> pulses/s^2
    cuts = (np.concatenate([[0], np.flatnonzero(gaps), [z.shape[0]]])
            if gaps is not None and np.any(gaps) else None)

    def scan(x, h):
        """The peak acceleration, on the stretches between gaps (if any)."""
        if cuts is None:
            return fir_acceleration(x, h)
        best = (0.0, 0)
        for a, b in zip(cuts[:-1], cuts[1:]):
            b = min(b, x.shape[0])
            if b - a > 2 * len(h):
                acc, where = fir_acceleration(x[a:b], h)
                best = max(best, (acc, int(a) + where))
        return best
    a0, _ = scan(z[:win], fir_taps)
    starts, note = [0], None
    if whole_record and z.shape[0] > win:
        a_all, where = scan(z, fir_taps)
        if a_all >= MANOEUVRE_ACCEL and a_all > 1.5 * a0:
            starts.append(int(min(max(where - win // 2, 0), z.shape[0] - win)))
            note = (f"the record's most agile stretch (peak {a_all * to_si:.3g} pulses/s^2 at "
                    f"{where / fs:.2f} s) is later than the first {seconds:g} s (peak "
                    f"{a0 * to_si:.3g} pulses/s^2): tuned on both, worst window's score")
        else:
            note = (f"whole record scanned: peak acceleration {a_all * to_si:.3g} pulses/s^2, "
                    f"{'within' if a_all <= 1.5 * a0 or a_all < MANOEUVRE_ACCEL else 'beyond'} "
                    f"the first {seconds:g} s's {a0 * to_si:.3g}: tuned on the start")
    best, scores = tune_iqkf(z, fs, dither_hz, fir_taps, coupled_hz=coupled_hz,
                             precision=precision, seconds=seconds, starts=starts, guard=guard,
                             gaps=gaps, mode_search=mode_search, **iq)
    best = dict(best)
    if not whole_record and a0 < MANOEUVRE_ACCEL and best["iq_q_body"] < Q_BODY_SAFE:
        note = (f"no motion in the tuning window (peak acceleration {a0 * to_si:.3g} pulses/s^2, "
                f"below {MANOEUVRE_ACCEL * to_si:.3g}) and the rest of the stream unseen: "
                f"iq_q_body kept >= {Q_BODY_SAFE:g} (tuning chose {best['iq_q_body']:g}) so later "
                f"manoeuvres are followed (acceleration steps of 400 deg/s^2 at 0.466 arcsec/pulse "
                f"= 8e5 pulses/s^2 tested)")
        best["iq_q_body"] = Q_BODY_SAFE
    rep = {"criterion": "rms + 0.1 max of zero_lag - aligned FIR, pulses (worst window), then "
                        "the innovations' likelihood for a more agile body (nll per sample)",
           "samples": int(min(z.shape[0], win)), "window_starts": [int(a) for a in starts],
           "accel_first_window_pulses_s2": a0 * to_si,
           "candidates": [{**c, "score_pulses": sc, "nll": nll} for c, sc, nll in scores],
           "chosen": best}
    if note:
        rep["guard"] = note
    return rep
