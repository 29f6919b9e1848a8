"""The resonator-IQ Kalman demodulator ("kalman-iq"): its model, design, agility check and NumPy
reference. Its noise parameters from the record (the tuning search) are
:mod:`rlgdemod.methods.kalman_iq_tuning`'s.

The model (docs/zero_latency_estimator.md derives it; angles in pulses, time in samples):

    Z(k) = theta(k) + Re p(k) + sum_h Re t_h(k) + v(k),            var(v) = r

* the body angle ``theta`` and its first ``nb - 1`` derivatives, the highest a random walk of
  standard deviation ``iq_q_body`` per sample (``nb = iq_body_order``, 4: angle, rate, angular
  acceleration and its rate, so a sine or a turn is followed without lag);
* the dither as a phasor ``p = pI + i pQ`` (in-phase and quadrature parts) rotating by
  ``omega = 2 pi f_d / fs`` per sample, with an envelope rate ``p'`` in the rotating frame:
  ``p(k+1) = R(omega) (p(k) + p'(k)) + w_p``, ``p'(k+1) = R(omega) p'(k) + w_p'`` (random walks of
  ``iq_q_phasor`` and ``iq_q_envelope``): a resonator whose amplitude and phase wander, as noise
  injection makes them do;
* tones ``t_h``: the dither's odd harmonics up to ``iq_max_harmonic`` and, for a block of gyros, the
  other gyros' dither seen through the mechanical coupling, each a phasor rotating at its own
  frequency with a random walk of ``iq_q_tone``.

In the fixed (not rotating) frame the model is time-invariant, so the Kalman gain converges to the
steady-state gain of the discrete algebraic Riccati equation: :func:`design_iqkf` solves it once
(scipy), and the C core's per-sample step is ``x <- F x; e = Z - H x; x <- x + K e``. A frequency
tracker closes a phase-locked loop through the envelope rate (it reads the dither's phase slope).

Why this module is long (about 910 lines): the design (with the vibration modes of the body), the
agility's constants and stability check, and :func:`iqkf_reference`, the NumPy mirror of the C
core's step (agility, its rewind and provisional output included), which the tests hold the core
to at 1e-9: one thing, the estimator, that is checked against itself; the tuning search is apart
(kalman_iq_tuning).

Examples
--------
>>> from rlgdemod.methods.kalman_iq import design_iqkf
>>> d = design_iqkf(4000.0, 343.0)
>>> d.num_states, d.tones_hz
(12, [1029.0, 1715.0])
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from rlgdemod.lazy import lazy_module

from rlgdemod.core import binding as _core
from rlgdemod.errors import InputError
from rlgdemod.settings import KalmanIQSettings, defaults, positive

la = lazy_module("scipy.linalg")  # imported at the first design (rlgdemod.lazy)

#: The estimator's settings and their defaults: :class:`rlgdemod.settings.KalmanIQSettings` says
#: each one's type, unit and meaning (``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor``: the
#: untuned values; ``tune`` picks them from the record).
DEFAULT_IQ = defaults(KalmanIQSettings)

#: Agility (``rlgd_iqkf_set_agility``): the standard deviations added to the body states' covariance
#: at each trigger, pulses, pulses/sample, pulses/sample^2, pulses/sample^3 (a shock of 200 deg/s in
#: 5 ms is 19 pulses/sample^2 at 4 kHz and 0.466 arcsec/pulse; repeated triggers add more).
AGILE_INFLATE = (30.0, 30.0, 20.0, 2.0)

#: ... and the standard deviations per sample added to the body's random walks for a window after
#: each trigger (angle, rate, acceleration, jerk): a shock's edge (5-10 ms) outlasts one trigger's
#: inflation, and without it the quiet body's fixed jerk left its changes to the dither estimate
#: (200 deg/s with 10 ms edges: 6.4 pulses, 2.4 still 20 ms after; with it 4.5 and 0.6).
AGILE_MANOEUVRE = (0.0, 0.0, 1.0, 0.3)

#: ... and for a design tuned on the record (:func:`tuned_agility`), with the rewind: a half-sine
#: edge steps the jerk by ~4.8 pulses/sample^3 at both of its ends, and under drive noise the loose
#: dither model took what the body could not follow (docs/zero_latency_estimator.md, section 8.5).
#: Not for the untuned design: on the 30-pulse vibration row it made that design's max (already 25
#: times the target) 10 % worse.
AGILE_MANOEUVRE_TUNED = (0.0, 0.0, 2.0, 0.6)

#: ... and past the window, for a tuned design (rlgd_iqkf_set_agility_hold), held on the body
#: while any of its estimated derivatives from the acceleration up is beyond this many standard
#: deviations of its manoeuvre noise per sample (2 pulses/sample^2, 0.6 pulses/sample^3), until
#: the first sample where none is: a shock without a hold, or with a 10 ms rise, is still on its
#: edge when the window of its last trigger closes, and a loose dither phasor (tuning's pick under
#: drive noise) took the rest of the edge and rang at the dither frequency (200 deg/s, no hold,
#: noise 0.2: 25-34 pulses max, seeds 64-67; held: 2.2-7.9; docs/zero_latency_estimator.md,
#: section 8.5). 0.5 and 0.7 gave the same maxima to within 0.8 pulse; 1.5 let a 10 ms rise to 5.5.
AGILE_MANOEUVRE_HOLD_SIGMA_TUNED = 1.0

#: ... and, in a tuned design whose dither model is made for drive changes (a phasor walk of at
#: least AGILE_LOOSE_PHASOR), this standard deviation per sample (pulses/sample) added to each of
#: the dither's envelope-rate states, with the body's, for the window of an episode's first
#: trigger (the C core adds it there only): a drive jump of noise injection at a shock's onset
#: steps the envelope rate, and with only the body made agile the body took that change (a ripple
#: at the dither frequency in its acceleration) while the phasor, at its quiet covariance, learnt
#: nothing until the window closed (bench/field_sweep.py's noise_mild record, seed 26: the drive
#: level steps by -0.29 of nominal 4 samples after the second shock's onset; 40 samples on the
#: phasor's amplitude is 7 pulses high, the 6.68-pulse max; with the drive held over the shock
#: 1.11; with this 5.58). At later triggers (a fall edge) it let the edge's end into the envelope
#: (+0.1 to +0.3 pulse on most records). 0.02 on seeds 20-39: 0.017 left seed 26 at 5.82, 0.03
#: put seed 33 at 6.15 (both at every trigger). Not for the stiff dither models of a steady drive,
#: whose envelope does not jump and where a loose one takes the shock (250 Hz gyro: 1.59 -> 56
#: pulses with 0.032; docs/zero_latency_estimator.md, section 5.2).
AGILE_MANOEUVRE_ENVELOPE_TUNED = 0.02

#: ... the dither models it is for: phasor walk (``iq_q_phasor``) at least this, pulses/sample
#: (tuning's (3e-3, 0.1), (0.01, 0.2), (0.03, 0.5); not the stiff 0.02 nor the vibration bodies' 0.05).
AGILE_LOOSE_PHASOR = 0.1

#: The rewind (rlgd_iqkf_set_agility_onset; tuned designs): at a trigger, the sample before it is re-done with the
#: inflated covariance when its innovation was already beyond this many sigma of its own predicted
#: spread: a shock's first sample, below the trigger's threshold, then goes to the body, not (73 %
#: of it, under the loose dither model noise injection needs) to the dither phasor.
AGILE_ONSET_SIGMA = 2.0

#: Agility ends when every gain is within this fraction of the largest steady-state gain ...
AGILE_GAIN_TOL = 1e-4

#: ... or after this many samples since the last trigger.
AGILE_MAX_SAMPLES = 16384

#: An episode that needs more triggers than this is no shock (a shock's edges take 4 to 7): a dither
#: the model does not describe, which the inflated body would take over. It is abandoned: the
#: fixed-gain filter, run beside it, gives its state back, and agility waits as after a reset.
AGILE_MAX_TRIGGERS = 16

#: ... but only while the fixed-gain filter beside it explains the data within this many sigma, RMS
#: over the episode: a body that really moved leaves it hundreds of pulses behind.
AGILE_TWIN_SIGMA = 30.0

#: The trigger sums the innovations over whole dither periods (the number of samples closest to a
#: whole number of periods, at most this: 35 at 343 Hz and 4 kHz, 40 at 700 Hz):
#: the dither's own residue (a drive jump of noise injection, a harmonic) averages out over it, a
#: body that moved does not (the C core's RLGD_IQ_MAX_WINDOW).
AGILE_MAX_WINDOW = 64

#: ... or when a single innovation is beyond this many sigma: a shock's first samples, before the
#: window has seen enough of it.
AGILE_SPIKE_SIGMA = 15.0

#: ... and at this many for a design tuned on the record, whose innovations match its own sigma
#: (the untuned design's stray up to 12.5 of it: strong noise injection at a 700 Hz dither): the
#: shock's innovations are caught a sample earlier, before the quiet gain has put them into the
#: dither (bench/field_sweep.py, seeds 20-27: max 5.02 -> 2.84 pulses on the default gyro). 6 was
#: better still for shocks under drive noise, but started false episodes on vibration under drive
#: noise (50-150 Hz band, noise 0.8: 1.65 / 12.6 -> 3.50 / 62.7 pulses, seed 20): instead ...
AGILE_SPIKE_SIGMA_TUNED = 8.0

#: ... a tuned design's sample beyond this many sigma that does not trigger gets the output a
#: trigger would have given (rlgd_iqkf_set_agility_onset's provisional output; its state stays the
#: fixed-gain one, and a trigger at the next sample rewinds to it): the sample before a shock's
#: trigger, the one output the rewind cannot correct, is then at most ~6 sigma (1 - K_0) off (5
#: pulses under noise injection's loose model) instead of 8 sigma's 6, with no episode started.
AGILE_PROVISIONAL_SIGMA_TUNED = 6.0

#: ... and a tuned design's dither model within an episode (rlgd_iqkf_set_agility_dither): for
#: this many trigger windows after each trigger the dither phasor's own random walk is moved to
#: its envelope rate, with the same variance after one window (``q_e' = 3 q_p / window^2``: a walk
#: of the rate grows the phasor's variance as ``q_e' m^3 / 3`` after m samples, the phasor's own
#: as ``q_p m``). The resonator changes its phasor only through the envelope rate (a drive change
#: steps the rate); the loose phasor walk that tuning picks under drive noise injection (the
#: fixed gain's way to follow those changes fast) took a shock's edges for a dither change and
#: rang at the dither frequency for tens of samples (docs/zero_latency_estimator.md, section 5.2).
#: Only for the loose dither models (:func:`episode_dither`).
AGILE_EPISODE_DITHER_WINDOWS = 3

#: ... and a tuned design's episode is abandoned at a trigger after its first when its squared
#: innovations since its last trigger sum to more than this many times the fixed-gain twin's over
#: the same samples (rlgd_iqkf_set_agility_refit): the episode explains the data worse than the
#: quiet filter beside it, so its trigger is its own doing. After a shock's fall edge under drive
#: noise the level of the drive can jump (an envelope-rate step the episode does not learn); the
#: episode's triggers, every half dither period, re-inflate the body and its split from the dither
#: runs away while the twin follows the drive (bench/field_sweep.py --variants, shock on 10 p band
#: vibration, noise_43, seed 66: 46.5 pulses max, abandoned by the twin_sigma test only at the
#: 17th trigger; refit at the 9th, 24.1). On seeds 20-23 (the grid, six gyros), 64-71 (the
#: variants' shock lines under drive noise) and the accuracy table (seed 1) nothing else changes
#: but noise_strong's band shock RMS (1.146 -> 1.071 on seeds 66-71, 1.033 -> 1.049 on 64-65).
#: 2 gave 30.7 on seed 66 (the twin beaten by less than twice at the 9th trigger). Not for the
#: untuned design: its 30-pulse vibration row (the accuracy table, seed 1) 23.06 -> 24.36 max.
AGILE_REFIT_RATIO = 1.0

#: ... tested at a trigger after at least this many of the episode's: a shock's edges take 4 to 7,
#: and while the episode adapts to them its prior innovations can exceed the twin's. After a
#: bridged gap on the turntable they did at the second trigger (bench/logger_gaps.py, 600 gaps of
#: 1-5 samples, seed 2: refit there, 8.62 pulses max; from the fifth trigger on, no refit, 1.28,
#: as without the refit); the runaway above is refit at the ninth, as from the second.
AGILE_REFIT_AFTER_TRIGGERS = 4

#: ... and in an episode's quiet part (past a trigger's manoeuvre window and its hold: a shock's
#: hold, before the fall edge) a tuned design's one-sample test triggers from this many sigma
#: instead of AGILE_SPIKE_SIGMA_TUNED (rlgd_iqkf_set_agility_quiet_spike). There the body's jerk is
#: frozen, and under a loose dither model the first samples of an edge too small for 8 sigma (a
#: 50 deg/s shock's fall, triggered at its sixth) went into the dither estimate, which rang at the
#: dither frequency: noise_43, two 50 deg/s shocks at rest, seeds 100-107, 19.56 pulses max; with
#: it the trigger a sample earlier, 11.92 (bench/field_sweep.py --all-magnitudes; section 5.2).
#: Only re-triggers an episode already running. Not for designs with vibration modes (their stiff
#: body sees the drive jumps of noise injection beyond such a level, as the provisional output's).
AGILE_QUIET_SPIKE_SIGMA_TUNED = 5.0

#: Agility arms once the fixed-gain filter's start-up transient (from a zero state, the dither not
#: yet learnt) has decayed to this fraction: a start is not a shock, and inflating the body alone
#: while the dither is still unknown would hand the dither to the body.
AGILE_ARM_DECAY = 1e-3
#: ... and to this fraction in a design with vibration modes (``iq_vibration_hz``): a mode's line
#: is learnt from zero beside the dither, and at 1e-3 the start-up still set off episodes, on
#: records without any shock or vibration too (0.43 drive noise, fast tracking, the loose dither
#: model tuning picks there, 2 s, seeds 64-66: 3 of 6 records with one or three modes, none without
#: modes), each to AGILE_MAX_SAMPLES (35 times the fixed gain's cost a sample). At 1e-4 none
#: (bench/field_sweep.py --variants, 3 lines under 0.43 drive noise, seed 64: the same figures).
AGILE_ARM_DECAY_MODES = 1e-4

#: The read-error guard's step detector looks this many samples from a candidate slip's onset
#: (rlgd_guard.h, STEP): 4 ms at 4 kHz, so that a slip found is followed within issue 10's 5 ms.
STEP_WINDOW_SAMPLES = 16

#: Closest a tone may come to 0 Hz, to the Nyquist frequency or to another modelled tone, Hz: closer
#: ones cannot be told apart from the body motion or from each other in a short window.
MIN_TONE_SEPARATION_HZ = 20.0


@dataclass
class IQDesign:
    """A designed resonator-IQ Kalman filter.

    Attributes
    ----------
    fs, dither_hz : float
        Sample rate and dither frequency, Hz.
    body_order : int
        Body states.
    tone_mult : list of float
        Per tone: the multiple of the dither frequency it follows (harmonics), or 0 (a fixed tone).
    tones_hz : list of float
        Each tone's frequency at the start, Hz.
    F, H, Q : ndarray
        Transition, measurement row and process noise of the model at the start frequency.
    r : float
        Measurement noise variance, pulses^2.
    gain : ndarray
        Steady-state Kalman gain K.
    P : ndarray
        Steady-state prior covariance.
    innovation_var : float
        Steady-state innovation variance H P H' + r, pulses^2.
    config : dict
        The C core's ``rlgd_iqkf_config`` fields.
    dropped : list of str
        Tones left out of the model, with the reason.
    agility : dict or None
        ``rlgd_iqkf_set_agility``'s arguments (``p_quiet``, ``q``, ``inflate``, ``manoeuvre``,
        ``r``, ``sigma``, ``tol``, ``max_len``, ``holdoff``, ``max_triggers``), those of the
        rewind and provisional output (``onset_sigma``, ``provisional_sigma``), the episode's
        dither model (``q_episode``, ``episode_len``), the held manoeuvre noise (``hold_sigma``)
        and the closed loop's spectral radius, or None when ``iq_agile`` is off.
    step_signature : ndarray or None
        The innovations after a unit step of the counts (:func:`step_signature`), for the
        read-error guard's step detector.
    step_nuisance : ndarray or None
        Rows of the same length: the innovations after a unit jump of the dither envelope rate's
        two states (a drive change), fitted beside the step (``rlgd_guard_set_step_nuisance``).
    body_tones_hz : list of float
        The vibration modes of the body (the last tones: their in-phase part is angle, in the
        zero-lag output, not in the dither estimate), Hz.
    """

    fs: float
    dither_hz: float
    body_order: int
    tone_mult: list
    tones_hz: list
    F: np.ndarray
    H: np.ndarray
    Q: np.ndarray
    r: float
    gain: np.ndarray
    P: np.ndarray
    innovation_var: float
    config: dict = field(default_factory=dict)
    dropped: list = field(default_factory=list)
    agility: dict | None = None
    step_signature: np.ndarray | None = None
    step_nuisance: np.ndarray | None = None
    body_tones_hz: list = field(default_factory=list)

    @property
    def num_states(self) -> int:
        return int(self.F.shape[0])

    @property
    def output_row(self) -> np.ndarray:
        """The zero-lag output's row C (the angle, plus each body tone's in-phase part)."""
        c = np.zeros(self.num_states)
        c[0] = 1.0
        nbt = len(self.body_tones_hz)
        for h in range(len(self.tone_mult) - nbt, len(self.tone_mult)):
            c[self.body_order + 4 + 2 * h] = 1.0
        return c


#: The vibration modes' settings, which :func:`design_iqkf` takes as ``vibration_hz`` and
#: ``q_vibration`` (by either name).
_MODE_SETTINGS = ("iq_vibration_hz", "iq_q_vibration")


def _rot(w: float) -> np.ndarray:
    c, s = math.cos(w), math.sin(w)
    return np.array([[c, -s], [s, c]])


def _alias_hz(f: float, fs: float) -> float:
    """Where a tone of f Hz shows up in a record sampled at fs: 0 .. fs/2."""
    f = math.fmod(abs(f), fs)
    return fs - f if f > fs / 2 else f


def _tones(fs: float, dither_hz: float, max_harmonic: int, coupled_hz,
           vibration_hz=()) -> tuple[list, list, list, int]:
    """The tones the model can hold apart: (multiples, start frequencies Hz, dropped notes, how
    many of the last are body vibration)."""
    sep = MIN_TONE_SEPARATION_HZ
    mult, freqs, dropped = [], [], []
    taken = [_alias_hz(dither_hz, fs)]

    def clear(f_alias: float) -> str | None:
        if f_alias < sep:
            return f"within {sep:g} Hz of 0 Hz (indistinguishable from body motion)"
        if f_alias > fs / 2 - sep / 2:
            return "at the Nyquist frequency"
        for t in taken:
            if abs(f_alias - t) < sep:
                return f"within {sep:g} Hz of another tone at {t:g} Hz"
        return None

    for h in range(3, int(max_harmonic) + 1, 2):
        fa = _alias_hz(h * dither_hz, fs)
        why = clear(fa)
        if why:
            dropped.append(f"harmonic {h} ({h * dither_hz:g} Hz, seen at {fa:g} Hz): {why}")
            continue
        mult.append(float(h))
        freqs.append(h * dither_hz)
        taken.append(fa)

    def fixed(tones, label: str) -> int:
        """Fixed tones (multiple 0) at ``tones`` Hz where clear; how many were taken."""
        kept = 0
        for f in tones or ():
            fa = _alias_hz(float(f), fs)
            why = clear(fa)
            if why:
                dropped.append(f"{label} {float(f):g} Hz: {why}")
                continue
            mult.append(0.0)
            freqs.append(float(f))
            taken.append(fa)
            kept += 1
        return kept

    fixed(coupled_hz, "coupled tone")
    n_body = fixed(vibration_hz, "vibration mode")  # last: the C core's body tones
    return mult, freqs, dropped, n_body


def design_iqkf(fs: float, dither_hz: float, *, coupled_hz=(), vibration_hz=None,
                q_vibration: float | None = None, **settings) -> IQDesign:
    """Design the estimator (cached: the same arguments give a copy of the same design).

    See :func:`_design_iqkf` for the parameters. The vibration modes may also be given by their
    settings' names, ``iq_vibration_hz`` and ``iq_q_vibration`` (as a demodulator's settings
    hold them), instead of ``vibration_hz`` and ``q_vibration``.

    Examples
    --------
    >>> d = design_iqkf(4000.0, 800.0)   # 5 samples a period: the 5th harmonic aliases to 0 Hz
    >>> d.tones_hz, d.dropped[0].split(":")[0]
    ([2400.0], 'harmonic 5 (4000 Hz, seen at 0 Hz)')
    """
    for name, value in (("iq_vibration_hz", vibration_hz), ("iq_q_vibration", q_vibration)):
        if name in settings and value is not None:
            raise InputError(f"{name} and {name[3:]} are one setting: give one of them")
    vibration_hz = settings.pop("iq_vibration_hz", vibration_hz)
    q_vibration = settings.pop("iq_q_vibration", q_vibration)
    vibration_hz = () if vibration_hz is None else vibration_hz
    q_vibration = DEFAULT_IQ["iq_q_vibration"] if q_vibration is None else q_vibration
    try:
        key = (float(fs), float(dither_hz), tuple(float(f) for f in coupled_hz),
               tuple(float(f) for f in vibration_hz), float(q_vibration),
               tuple(sorted(settings.items())))
        hash(key)
    except (TypeError, ValueError):
        return _design_iqkf(fs, dither_hz, coupled_hz=coupled_hz, vibration_hz=vibration_hz,
                            q_vibration=q_vibration, **settings)
    d = _design_cached(key)
    agility = None if d.agility is None else {k: (v.copy() if isinstance(v, np.ndarray) else v)
                                              for k, v in d.agility.items()}
    return replace(d, F=d.F.copy(), H=d.H.copy(), Q=d.Q.copy(), gain=d.gain.copy(), P=d.P.copy(),
                   config=dict(d.config), tone_mult=list(d.tone_mult), tones_hz=list(d.tones_hz),
                   dropped=list(d.dropped), agility=agility, body_tones_hz=list(d.body_tones_hz))


@lru_cache(maxsize=128)
def _design_cached(key) -> IQDesign:
    fs, fd, coupled, vibration, q_vib, items = key
    return _design_iqkf(fs, fd, coupled_hz=coupled, vibration_hz=vibration, q_vibration=q_vib,
                        **dict(items))


def _design_iqkf(fs: float, dither_hz: float, *, coupled_hz=(), vibration_hz=(),
                 q_vibration: float = DEFAULT_IQ["iq_q_vibration"], **settings) -> IQDesign:
    """Design the estimator: its model, steady-state gain and the C core's configuration.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    dither_hz : float
        The dither frequency at the start of the record, Hz, below fs/2.
    coupled_hz : sequence of float
        Other gyros' dither frequencies to model as fixed tones, Hz.
    vibration_hz : sequence of float
        Vibration lines of the body (tuning finds them in the record), Hz: each a mode of the body,
        a phasor rotating at its frequency with a random walk of ``q_vibration`` pulses per sample,
        whose in-phase part is angle (docs/zero_latency_estimator.md, section 5.3).
    q_vibration : float
        The modes' random walk, pulses (the setting ``iq_q_vibration``).
    **settings
        Any of :data:`DEFAULT_IQ` but the modes' (``tune`` is ignored here).

    Returns
    -------
    IQDesign
    """
    unknown = sorted(set(settings) - set(DEFAULT_IQ) | set(settings) & set(_MODE_SETTINGS))
    if unknown:
        raise InputError(f"unknown setting(s) {', '.join(unknown)}; valid: {', '.join(DEFAULT_IQ)}")
    s = {**DEFAULT_IQ, **settings}
    fs = positive("fs", fs)
    fd = positive("dither_hz", dither_hz)
    if not fd < fs / 2:
        raise InputError(f"dither_hz ({fd:g} Hz) must be below the Nyquist frequency fs/2 = "
                         f"{fs / 2:g} Hz")
    nb = s["iq_body_order"]
    if isinstance(nb, bool) or not float(nb).is_integer() or not 2 <= int(nb) <= 4:
        raise InputError(f"iq_body_order must be 2, 3 or 4, got {nb!r}")
    nb = int(nb)
    qb, qp, qe, qt, r = (positive(k, s[k]) for k in
                         ("iq_q_body", "iq_q_phasor", "iq_q_envelope", "iq_q_tone", "iq_r"))
    mh = s["iq_max_harmonic"]
    if isinstance(mh, bool) or not float(mh).is_integer() or int(mh) < 1:
        raise InputError(f"iq_max_harmonic must be a whole number >= 1, got {mh!r}")
    tg = float(s["iq_track_gain"])
    if not (math.isfinite(tg) and 0 <= tg <= 1):
        raise InputError(f"iq_track_gain must be 0 to 1, got {s['iq_track_gain']!r}")
    tb = s["iq_track_block"]
    if isinstance(tb, bool) or not float(tb).is_integer() or int(tb) < 1:
        raise InputError(f"iq_track_block must be a whole number of samples >= 1, got {tb!r}")
    tl = float(s["iq_track_limit_hz"])
    if not (math.isfinite(tl) and tl >= 0):
        raise InputError(f"iq_track_limit_hz must be >= 0 Hz, got {s['iq_track_limit_hz']!r}")
    agile = s["iq_agile"]
    if not isinstance(agile, (bool, np.bool_, int)) or agile not in (0, 1):
        raise InputError(f"iq_agile must be True or False, got {agile!r}")
    sigma = positive("iq_agile_sigma", s["iq_agile_sigma"])
    qv = positive("q_vibration", q_vibration)
    mult, tones_hz, dropped, n_body = _tones(fs, fd, int(mh), coupled_hz, vibration_hz)
    if len(mult) > _core.MAX_IQ_TONES:  # the compiled capacity
        raise InputError(f"{len(mult)} tones to model, more than the core's {_core.MAX_IQ_TONES}")

    w = 2 * math.pi * fd / fs
    Fb = np.zeros((nb, nb))
    for i in range(nb):
        for j in range(i, nb):
            Fb[i, j] = 1.0 / math.factorial(j - i)
    R = _rot(w)
    blocks = [Fb, np.block([[R, R], [np.zeros((2, 2)), R]])]
    qdiag = [0.0] * (nb - 1) + [qb * qb] + [qp * qp] * 2 + [qe * qe] * 2
    H = [1.0] + [0.0] * (nb - 1) + [1.0, 0.0, 0.0, 0.0]
    for h, (m, f) in enumerate(zip(mult, tones_hz)):
        blocks.append(_rot(2 * math.pi * f / fs))
        q_h = qv if h >= len(mult) - n_body else qt
        qdiag += [q_h * q_h] * 2
        H += [1.0, 0.0]
    F = la.block_diag(*blocks)
    Q = np.diag(qdiag)
    H = np.array(H)
    P = la.solve_discrete_are(F.T, H[:, None], Q, np.array([[r]]))
    S = float(H @ P @ H + r)
    K = P @ H / S
    if not np.all(np.isfinite(K)):
        raise InputError("the resonator-IQ Kalman gain could not be designed for these settings")
    config = {"omega": w, "body_order": nb, "num_tones": len(mult), "tone_mult": list(mult),
              "tone_omega": [2 * math.pi * f / fs for f in tones_hz],
              "track_gain": tg, "track_block": int(tb), "track_limit": 2 * math.pi * tl / fs,
              "num_body_tones": n_body}
    agility = None
    if agile:
        inflate = np.zeros(F.shape[0])
        inflate[:nb] = np.square(AGILE_INFLATE[:nb])
        manoeuvre = np.zeros(F.shape[0])
        manoeuvre[:nb] = np.square(AGILE_MANOEUVRE[:nb])
        rho = float(np.max(np.abs(np.linalg.eigvals(F - np.outer(K, H) @ F))))
        decay = AGILE_ARM_DECAY_MODES if n_body else AGILE_ARM_DECAY
        holdoff = int(min(math.ceil(math.log(decay) / math.log(rho)), 1 << 20))
        agility = {"p_quiet": 0.5 * (P + P.T), "q": np.array(qdiag), "inflate": inflate,
                   "manoeuvre": manoeuvre, "r": r,
                   "sigma": sigma, "tol": AGILE_GAIN_TOL, "max_len": AGILE_MAX_SAMPLES,
                   "holdoff": holdoff, "max_triggers": AGILE_MAX_TRIGGERS,
                   "twin_sigma": AGILE_TWIN_SIGMA,
                   "window": _whole_periods(fs / fd), "spike_sigma": AGILE_SPIKE_SIGMA,
                   "onset_sigma": 0.0, "provisional_sigma": 0.0, "hold_sigma": 0.0,
                   "refit_ratio": 0.0, "refit_after": 1, "quiet_spike_sigma": 0.0,
                   "q_episode": np.array(qdiag), "episode_len": 0,
                   "closed_loop_radius": rho}
    return IQDesign(fs=fs, dither_hz=fd, body_order=nb, tone_mult=list(mult), tones_hz=tones_hz,
                    F=F, H=H, Q=Q, r=r, gain=K, P=P, innovation_var=S, config=config,
                    dropped=dropped, agility=agility, step_signature=step_signature(F, H, K),
                    body_tones_hz=list(tones_hz[len(tones_hz) - n_body:]),
                    step_nuisance=np.array([step_signature(F, H, K, state_jump=np.eye(len(K))[i])
                                            for i in (nb + 2, nb + 3)]))


def tuned_agility(design: IQDesign) -> IQDesign:
    """The agility of a design tuned on the record, whose innovations keep to its own sigma: the
    trigger's spike at AGILE_SPIKE_SIGMA_TUNED, the rewind (AGILE_ONSET_SIGMA), the provisional
    output (AGILE_PROVISIONAL_SIGMA_TUNED) and the manoeuvre noise AGILE_MANOEUVRE_TUNED (with
    AGILE_MANOEUVRE_ENVELOPE_TUNED on the envelope rate of a dither model for drive changes; held
    past its window while the body is on an edge, AGILE_MANOEUVRE_HOLD_SIGMA_TUNED) and the
    refit (AGILE_REFIT_RATIO) and the spike of an episode's quiet part (AGILE_QUIET_SPIKE_SIGMA_TUNED)
    (docs/zero_latency_estimator.md, section 5.2); for a design with vibration modes
    (``body_tones_hz``) the untuned spike AGILE_SPIKE_SIGMA and neither the provisional output nor
    the quiet part's spike: under drive
    noise injection the stiff body beside the modes sees the drive's jumps beyond 8 sigma (false
    episodes on 2 of 8 noise_strong records of bench/field_sweep.py's 150 Hz line: 7.34 pulses
    instead of 2.15; the provisional output alone 3.28 instead of 1.74, seed 24; section 5.3).
    Changes ``design.agility`` in place (a design
    from :func:`design_iqkf` is a copy) and returns the design; without agility, the design as is.

    Examples
    --------
    >>> d = tuned_agility(design_iqkf(4000.0, 343.0))
    >>> ag = d.agility
    >>> ag["spike_sigma"], ag["onset_sigma"], ag["provisional_sigma"], ag["hold_sigma"]
    (8.0, 2.0, 6.0, 1.0)
    >>> ag["refit_ratio"], ag["refit_after"], design_iqkf(4000.0, 343.0).agility["refit_ratio"]
    (1.0, 4, 0.0)
    >>> ag["quiet_spike_sigma"], design_iqkf(4000.0, 343.0).agility["quiet_spike_sigma"]
    (5.0, 0.0)
    """
    ag = design.agility
    if ag is None:
        return design
    nb = design.body_order
    manoeuvre = np.zeros(design.num_states)
    manoeuvre[:nb] = np.square(AGILE_MANOEUVRE_TUNED[:nb])
    # a dither model for drive changes: its envelope rate as agile as the body, for the window
    if ag["q"][nb] >= AGILE_LOOSE_PHASOR ** 2 * (1.0 - 1e-9):
        manoeuvre[nb + 2:nb + 4] = AGILE_MANOEUVRE_ENVELOPE_TUNED ** 2
    # with vibration modes (a stiff body beside them) the drive jumps of noise injection reach 8
    # sigma of the innovations: the untuned spike and no provisional output there
    modal = bool(design.body_tones_hz)
    ag.update(manoeuvre=manoeuvre,
              spike_sigma=AGILE_SPIKE_SIGMA if modal else AGILE_SPIKE_SIGMA_TUNED,
              onset_sigma=AGILE_ONSET_SIGMA,
              hold_sigma=AGILE_MANOEUVRE_HOLD_SIGMA_TUNED,
              provisional_sigma=0.0 if modal else AGILE_PROVISIONAL_SIGMA_TUNED,
              refit_ratio=AGILE_REFIT_RATIO, refit_after=AGILE_REFIT_AFTER_TRIGGERS,
              quiet_spike_sigma=0.0 if modal else AGILE_QUIET_SPIKE_SIGMA_TUNED,
              **episode_dither(ag["q"], nb, ag["window"]))
    return design


def episode_dither(q, body_order: int, window: int) -> dict:
    """The episode's dither model of a tuned design (AGILE_EPISODE_DITHER_WINDOWS): ``q_episode``,
    the process noise variances ``q`` with the phasor's random walk (its two states, after the
    body's) moved to the envelope rate's (the next two) at equal variance after ``window``
    samples, and ``episode_len``, the samples after each trigger that it holds (0: not moved).

    Moved only in a dither model made for drive changes, whose envelope rate already walks at least
    as much as what is moved (tuning's two loosest, ``q_p`` 0.2 and 0.5): in the stiffer ones the
    phasor's walk is the candidates' floor, not a stand-in for drive changes, and moving it would
    make their envelope rate 3 to 11 times looser than designed (the accuracy table's shock row,
    seed 1: 0.69 -> 0.75 pulses max).

    Examples
    --------
    >>> ep = episode_dither(np.array([0, 0, 0, 0, 0.25, 0.25, 0.0009, 0.0009]), 4, 35)
    >>> [round(float(v), 6) for v in ep["q_episode"][4:]], ep["episode_len"]
    ([0.0, 0.0, 0.001512, 0.001512], 105)
    >>> episode_dither(np.array([0, 0, 0, 0, 4e-4, 4e-4, 9e-8, 9e-8]), 4, 35)["episode_len"]
    0
    """
    qe = np.array(q, dtype=float)
    i = body_order
    moved = 3.0 * qe[i:i + 2] / float(window) ** 2
    if np.any(qe[i + 2:i + 4] < moved):
        return {"q_episode": qe, "episode_len": 0}
    qe[i + 2:i + 4] += moved
    qe[i:i + 2] = 0.0
    return {"q_episode": qe, "episode_len": AGILE_EPISODE_DITHER_WINDOWS * int(window)}


def step_signature(F: np.ndarray, H: np.ndarray, K: np.ndarray,
                   window: int = STEP_WINDOW_SAMPLES, state_jump=None) -> np.ndarray:
    """The steady-state filter's innovations after a unit step of the counts, from a converged
    state: ``s[0] = 1``, ``s[j] = 1 - H d_j`` with ``d_{j+1} = F (d_j + K s[j])``, ``d_0 = 0``
    (the read-error guard's step detector correlates them with the innovations after a candidate
    slip's onset). With ``state_jump`` (a state vector ``delta``), the innovations after the true
    state jumps by ``delta`` instead, the counts not stepping: ``s[j] = H F^j delta - H d_j`` (the
    envelope rate's: a drive change under noise injection, which the detector fits beside the
    step as a nuisance).

    Examples
    --------
    >>> d = design_iqkf(4000.0, 343.0)
    >>> s = step_signature(d.F, d.H, d.gain, 4)
    >>> float(s[0]), len(s)
    (1.0, 4)
    >>> u = step_signature(d.F, d.H, d.gain, 4, state_jump=np.eye(d.num_states)[6])
    >>> float(u[0])  # the envelope rate moves the count from the next sample on
    0.0
    """
    step = 1.0 if state_jump is None else 0.0
    true = np.zeros(len(K)) if state_jump is None else np.asarray(state_jump, dtype=float)
    d = np.zeros(len(K))
    out = np.empty(window)
    for j in range(window):
        out[j] = step + float(H @ true) - float(H @ d)
        d = F @ (d + K * out[j])
        true = F @ true
    return out


def agility_check(design: IQDesign, triggers=(1, 4, 16)) -> list[dict]:
    """The stability numbers of an agile episode (docs/zero_latency_estimator.md, section 5.2).

    Along an episode the error's ``V = e' P^-1 e`` (``P`` the running prior covariance) never
    grows, and a trigger only lowers it (``P + dP >= P``); the one step that can raise it is the
    episode's end, the switch from the running gain back to the fixed one (metric ``P_quiet``).
    For an episode of ``m`` triggers in a row from the steady state (``P_0 = P_quiet + m dP``), with
    no further trigger until the gain is back within tolerance, this returns the episode's length
    and ``growth = || P_quiet^-1/2 Phi P_0^1/2 ||^2``: the largest factor by which ``V_quiet`` can
    differ after the episode from ``V`` at its start (``Phi`` the error's transition over the
    episode). Below 1, an episode contracts the error whatever it was.

    Returns ``[{"triggers": m, "samples": L, "growth": g, "end_factor": c}, ...]`` where ``c`` is
    the largest eigenvalue of ``P_quiet^-1 P_end`` (the end's own jump, compensated by the episode).
    """
    ag = design.agility
    if ag is None:
        raise InputError("the design has no agility (iq_agile=False)")
    F, H, r = design.F, design.H, ag["r"]
    n = design.num_states
    Q, Qm = np.diag(ag["q"]), np.diag(ag["manoeuvre"])
    Qe, e_len = np.diag(ag.get("q_episode", ag["q"])), int(ag.get("episode_len", 0))
    Pq = ag["p_quiet"]
    tol = ag["tol"] * float(np.max(np.abs(design.gain)))
    Lq = la.cholesky(Pq, lower=True)
    out = []
    for m in triggers:
        P0 = Pq + m * np.diag(ag["inflate"])
        P, Phi = P0.copy(), np.eye(n)
        for k in range(ag["max_len"]):
            ph = P @ H
            K = ph / float(H @ ph + r)
            Phi = F @ (np.eye(n) - np.outer(K, H)) @ Phi
            P = (F @ (P - np.outer(K, ph)) @ F.T + (Qe if k + 1 < e_len else Q)
                 + (Qm if k + 1 < ag["window"] else 0.0))
            P = 0.5 * (P + P.T)
            if np.all(np.abs(K - design.gain) <= tol):
                break
        L0 = la.cholesky(P0, lower=True)
        M = la.solve_triangular(Lq, Phi @ L0, lower=True)
        c = float(la.eigh(P, Pq, eigvals_only=True)[-1])
        out.append({"triggers": int(m), "samples": k + 1, "growth": float(np.linalg.norm(M, 2) ** 2),
                    "end_factor": c})
    return out


def _whole_periods(period: float) -> int:
    """The window, samples, closest to a whole number of dither periods of ``period`` samples, at
    most AGILE_MAX_WINDOW: over it the dither's residue averages out."""
    best, miss = max(1, min(int(round(period)), AGILE_MAX_WINDOW)), 1.0
    k = 1
    while k * period <= AGILE_MAX_WINDOW + 0.5:
        m = int(round(k * period))
        if 1 <= m <= AGILE_MAX_WINDOW and abs(k * period - m) / period < miss - 1e-3:
            best, miss = m, abs(k * period - m) / period
        k += 1
    return best


#: The C core's RLGD_IQ_DRIFT_SAMPLES and RLGD_IQ_SETTLED_FRACTION (csrc/rlgd_iqkf.h), which the
#: reference below mirrors: the tracker learns the drift no faster than over that many samples; an
#: agile episode also ends when no gain moved by more than AGILE_GAIN_TOL times the fraction since
#: the agile sample before.
DRIFT_SAMPLES = 2048
SETTLED_FRACTION = 1e-3


def iqkf_reference(counts, design: IQDesign) -> dict:
    """The estimator in plain NumPy, full matrices, one Python step per sample (for cross-checks).

    Returns ``zero_lag`` and ``stripped`` (pulses, absolute), ``phasor`` (n, 2), ``omega_hz``, and
    with agility ``agile`` (bool per sample: the running covariance's gain was used) and
    ``agile_events`` (episodes begun), ``triggers`` and ``rewinds`` (the samples whose trigger
    fired, and those whose trigger re-did the sample before). Angles are relative to the first
    count in float64, as the C core's are relative to the newest.
    """
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    cfg = design.config
    nb, K, H = design.body_order, design.gain, design.H
    n = design.num_states
    F = design.F.copy()
    x = np.zeros(n)
    w0 = w = cfg["omega"]
    out_zl, out_st = np.empty(len(z)), np.empty(len(z))
    ph, om = np.empty((len(z), 2)), np.empty(len(z))
    count, drift_step, abandoned_at = 0, 0.0, -1
    # the drift's learning per update (rlgd_iqkf.c, track())
    drift_gain = min(0.25 * cfg["track_gain"], cfg["track_block"] / DRIFT_SAMPLES)
    ag = design.agility
    P = None                      # the running covariance while agile
    agile = np.zeros(len(z), dtype=bool)
    events, agile_len, aborts, n_trig, xq = 0, 0, 0, 0, None
    no_shock = 0  # the episodes abandoned by the twin_sigma test (the holdoff's doubling)
    arm_in = ag["holdoff"] if ag is not None else 0
    triggers, rewinds = [], []
    if ag is not None:
        tol = ag["tol"] * float(np.max(np.abs(K)))
        s_quiet = float(H @ ag["p_quiet"] @ H + ag["r"])
        twin2 = ag["twin_sigma"] ** 2 * s_quiet
        ebuf = [0.0] * ag["window"]
    eq2, eq_n, esum, wpos = 0.0, 0, 0.0, 0
    # the refit (rlgd_iqkf_set_agility_refit): the episode's and the twin's squared innovations
    # since the episode's last trigger
    refit = ag.get("refit_ratio", 0.0) if ag is not None else 0.0
    refit_after = int(ag.get("refit_after", 1)) if ag is not None else 1
    ew2 = eqw2 = 0.0
    # the rewind: the sample before, as rlgd_iqkf keeps it; the provisional output's gain
    onset2 = ag.get("onset_sigma", 0.0) ** 2 if ag is not None else 0.0
    prov2 = ag.get("provisional_sigma", 0.0) ** 2 if ag is not None else 0.0
    if prov2 > 0:
        P0 = ag["p_quiet"] + np.diag(ag["inflate"])
        C = design.output_row
        prov_gain = float(C @ P0 @ H / (H @ P0 @ H + ag["r"])) - float(C @ K)
    prev_ok, prev_agile, e_prev, s_prev, ph_prev = False, False, 0.0, 0.0, None
    # the episode's dither model (rlgd_iqkf_set_agility_dither)
    e_len = int(ag.get("episode_len", 0)) if ag is not None else 0
    q_ep = ag.get("q_episode", ag["q"]) if ag is not None else None
    episode_q = False
    if ag is not None:  # the manoeuvre noise after an episode's later triggers: the body's only
        man_first = np.diag(ag["manoeuvre"])
        man_later = np.diag(np.where(np.arange(len(ag["manoeuvre"])) < nb, ag["manoeuvre"], 0.0))
    man_used = None
    # the manoeuvre noise held past its window (rlgd_iqkf_set_agility_hold)
    hold2 = ag.get("hold_sigma", 0.0) ** 2 if ag is not None else 0.0
    # the spike of an episode's quiet part (rlgd_iqkf_set_agility_quiet_spike)
    quiet_spike = ag.get("quiet_spike_sigma", 0.0) if ag is not None else 0.0
    onset_rate = peak_away = 0.0  # the body's rate at the episode's first trigger; its most since
    man_diag = np.asarray(ag["manoeuvre"], dtype=float) if ag is not None else None
    holding = False

    def set_f(wn):
        R = _rot(wn)
        F[nb:nb + 2, nb:nb + 2] = R
        F[nb:nb + 2, nb + 2:nb + 4] = R
        F[nb + 2:nb + 4, nb + 2:nb + 4] = R
        for h, m in enumerate(cfg["tone_mult"]):
            i = nb + 4 + 2 * h
            F[i:i + 2, i:i + 2] = _rot(m * wn if m > 0 else cfg["tone_omega"][h])

    set_f(w)
    C_out = design.output_row  # the angle and the body tones
    n_dither_tones = len(cfg["tone_mult"]) - cfg.get("num_body_tones", 0)
    for k in range(len(z)):
        x = F @ x
        e = zr[k] - H @ x
        provisional = 0.0  # a provisional output's correction (rlgd_iqkf_set_agility_onset)
        if ag is not None:
            s_k = s_quiet
            manoeuvred = False
            quiet_part = False  # an episode past its window and hold (rlgd_iqkf's quiet_spike2)
            if P is not None:
                P = F @ P @ F.T
                episode_q = agile_len < e_len     # the episode's dither model (q_episode)
                P = 0.5 * (P + P.T) + np.diag(q_ep if episode_q else ag["q"])  # symmetric, as in C
                in_window = agile_len < ag["window"]
                held = False
                if not in_window and holding:  # past it: held while the body is on an edge
                    holding = held = bool(np.any((man_diag[2:nb] > 0) &
                                                 (x[2:nb] ** 2 > hold2 * man_diag[2:nb])))
                # the quiet part: past the window and hold, the body still away from its rate
                # at the onset by half the most it went (a shock's hold, not its aftermath)
                away = abs(x[1] - onset_rate)
                peak_away = max(peak_away, away)
                quiet_part = not (in_window or held) and 2.0 * away > peak_away
                if (in_window or held) and eq2 > twin2 * eq_n:  # the body moving
                    man_used = man_first if n_trig <= 1 and in_window else man_later
                    P = P + man_used
                    manoeuvred = True
                s_k = float(H @ P @ H + ag["r"])
                xq = F @ xq
                eq = zr[k] - H @ xq
                xq = xq + K * eq
                eq2 += eq * eq
                eq_n += 1
                eqw2 += eq * eq
                ew2 += e * e
            esum += e - ebuf[wpos]
            ebuf[wpos] = e
            wpos += 1
            if wpos >= len(ebuf):
                wpos = 0
                esum = 0.0
                for v in ebuf:
                    esum += v
            armed = arm_in == 0
            if arm_in > 0:
                arm_in -= 1
            elif (esum * esum > ag["sigma"] ** 2 * len(ebuf) * s_k
                  or e * e > (quiet_spike if quiet_part and quiet_spike > 0
                              else ag["spike_sigma"]) ** 2 * s_k):
                rewind = prev_ok and onset2 > 0 and e_prev * e_prev > onset2 * s_prev
                first = P is None
                if P is None:
                    onset_rate, peak_away = float(x[1]), 0.0
                    P = ag["p_quiet"].copy()
                    xq = x + K * e
                    events += 1
                    n_trig, eq2, eq_n = 0, 0.0, 0
                ebuf = [0.0] * len(ebuf)
                esum = 0.0
                triggers.append(k)
                # the refit: the episode explained the samples since its last trigger worse
                # than the twin (its trigger is its own doing): the twin's state back
                refit_now = (not first and refit > 0 and n_trig >= refit_after
                             and ew2 > refit * eqw2)
                ew2 = eqw2 = 0.0
                agile_len = 0
                holding = hold2 > 0
                n_trig += 1
                if refit_now or (n_trig > ag["max_triggers"] and eq2 <= twin2 * eq_n):
                    # abandoned (rlgd_iqkf's abandon_episode): the twin's state back, armed again
                    # a window later after a refit, after the doubled holdoff where the twin says
                    # there was no shock
                    x, P = xq, None
                    aborts += 1
                    if refit_now:
                        arm_in = len(ebuf)
                    else:
                        no_shock += 1
                        arm_in = ag["holdoff"] << min(no_shock, 6)
                    agile[k] = True
                    abandoned_at = k  # C returns at once: no tracker this sample
                    prev_ok = False
                else:
                    if n_trig > ag["max_triggers"]:
                        n_trig, eq2, eq_n = 1, 0.0, 0
                    if rewind:  # the sample before re-done, inflated (rlgd_iqkf's rewind_one)
                        rewinds.append(k)
                        Finv = np.linalg.inv(F)
                        x = Finv @ x - (ph_prev / s_prev if prev_agile else K) * e_prev
                        if not first and prev_agile:
                            P = P - np.diag(q_ep if episode_q else ag["q"]) - (
                                man_used if manoeuvred else 0.0)
                            P = Finv @ P @ Finv.T
                            U = 0.5 * (P + P.T) + np.outer(ph_prev / s_prev, ph_prev)
                            P = np.triu(U) + np.triu(U, 1).T
                        else:
                            P = ag["p_quiet"].copy()
                        P = P + np.diag(ag["inflate"])
                        ph_ = P @ H
                        gain = ph_ / float(H @ ph_ + ag["r"])
                        x = x + gain * e_prev
                        P = P - np.outer(gain, ph_)
                        P = np.triu(P) + np.triu(P, 1).T
                        agile_len += 1
                        x = F @ x
                        P = F @ P @ F.T
                        P = 0.5 * (P + P.T) + np.diag(q_ep if agile_len < e_len else ag["q"])
                        if agile_len < ag["window"] and eq2 > twin2 * eq_n:
                            P = P + (man_first if n_trig <= 1 else man_later)
                        e = zr[k] - H @ x
                    else:
                        P = P + np.diag(ag["inflate"])
                    s_k = float(H @ P @ H + ag["r"])
        if ag is not None and P is not None:
            ph_ = P @ H
            gain = ph_ / s_k
            # settled: no gain moved by more than tol * SETTLED_FRACTION since the agile sample
            # before (rlgd_iqkf.c, gains_settled)
            settled = prev_agile and bool(
                np.all(np.abs(gain - ph_prev / s_prev) <= tol * SETTLED_FRACTION))
            prev_agile, e_prev, s_prev, ph_prev = True, e, s_k, ph_
            x = x + gain * e
            P = P - np.outer(gain, ph_)
            P = np.triu(P) + np.triu(P, 1).T            # the upper triangle, mirrored (as in C)
            agile[k] = True
            agile_len += 1
            prev_ok = True
            if (np.all(np.abs(gain - K) <= tol) or agile_len >= ag["max_len"]
                    or (settled and agile_len > ag["window"])):
                P = None
                prev_ok = False
        elif not agile[k]:
            if ag is not None:
                prev_ok, prev_agile, e_prev, s_prev = True, False, e, s_quiet
                if prov2 > 0 and armed and e * e > prov2 * s_k:
                    provisional = prov_gain * e
            x = x + K * e
        # the tracker runs while agile too, but not at an abandoning sample (C returns at once)
        if cfg["track_gain"] > 0 and k != abandoned_at:
            count += 1
            if count >= cfg["track_block"]:
                count = 0
                pI, pQ, dI, dQ = x[nb:nb + 4]
                mag2 = pI * pI + pQ * pQ
                if mag2 > 1e-6:
                    wn = w + cfg["track_gain"] * (pI * dQ - pQ * dI) / mag2
                    wn = min(max(wn, w0 - cfg["track_limit"]), w0 + cfg["track_limit"])
                    if 0 < wn < math.pi:
                        step = wn - w
                        x[nb + 2] += step * pQ
                        x[nb + 3] -= step * pI
                        w = wn
                        # the drift per update, learned and moved on by (rlgd_iqkf.c, track())
                        drift_step += drift_gain * step
                        ahead = w + drift_step
                        if abs(ahead - w0) > cfg["track_limit"] or not 0 < ahead < math.pi:
                            drift_step = 0.0
                        else:
                            w = ahead
                        set_f(w)
        out_zl[k] = C_out @ x + provisional
        out_st[k] = zr[k] - (x[nb] + sum(x[nb + 4 + 2 * h] for h in range(n_dither_tones)))
        ph[k] = x[nb:nb + 2]
        om[k] = w
    base = float(z[0])
    return {"zero_lag": out_zl + base, "stripped": out_st + base, "phasor": ph,
            "omega_hz": om * design.fs / (2 * math.pi), "agile": agile, "agile_events": events, "agile_aborts": aborts, "triggers": triggers,
            "rewinds": rewinds}

