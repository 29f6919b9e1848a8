"""The resonator-IQ Kalman demodulator ("kalman-iq"): design, NumPy reference, tuning from data.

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
from rlgdemod.settings import KalmanIQSettings, defaults

la = lazy_module("scipy.linalg")  # imported at the first design (rlgdemod.lazy)

#: The estimator's settings and their defaults: :class:`rlgdemod.settings.KalmanIQSettings` says
#: each one's type, unit and meaning (``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor``: the
#: untuned values; ``tune`` picks them from the record).
DEFAULT_IQ = defaults(KalmanIQSettings)

#: Candidates :func:`tune_iqkf` tries: (iq_q_body, iq_q_envelope, iq_q_phasor). Four dither models,
#: from stiff (a steady drive: the phasor hardly moves, so a step of body acceleration cannot hide in
#: it) to loose (strong noise injection), times seven body-noise levels from a gyro at rest to
#: 400 deg/s^2 acceleration steps. The stiff model is what reaches the radar scan's target: with the
#: loose ones an acceleration step is partly taken for a dither change (docs/zero_latency_estimator.md).
TUNE_CANDIDATES = tuple((qb, qe, qp) for qb in (3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3)
                        for qe, qp in ((3e-4, 0.02), (3e-3, 0.1), (0.01, 0.2), (0.03, 0.5)))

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

    @property
    def num_states(self) -> int:
        return int(self.F.shape[0])


def _rot(w: float) -> np.ndarray:
    c, s = math.cos(w), math.sin(w)
    return np.array([[c, -s], [s, c]])


def _alias_hz(f: float, fs: float) -> float:
    """Where a tone of f Hz shows up in a record sampled at fs: 0 .. fs/2."""
    f = math.fmod(abs(f), fs)
    return fs - f if f > fs / 2 else f


def _tones(fs: float, dither_hz: float, max_harmonic: int, coupled_hz) -> tuple[list, list, list]:
    """The tones the model can hold apart: (multiples, start frequencies Hz, dropped notes)."""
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
    for f in coupled_hz or ():
        fa = _alias_hz(float(f), fs)
        why = clear(fa)
        if why:
            dropped.append(f"coupled tone {float(f):g} Hz: {why}")
            continue
        mult.append(0.0)
        freqs.append(float(f))
        taken.append(fa)
    return mult, freqs, dropped


def _positive(name: str, v) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        raise InputError(f"setting {name} must be a number, got {v!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise InputError(f"setting {name} must be positive and finite, got {v!r}")
    return x


def design_iqkf(fs: float, dither_hz: float, *, coupled_hz=(), **settings) -> IQDesign:
    """Design the estimator (cached: the same arguments give a copy of the same design).

    See :func:`_design_iqkf` for the parameters.

    Examples
    --------
    >>> d = design_iqkf(4000.0, 800.0)   # 5 samples a period: the 5th harmonic aliases to 0 Hz
    >>> d.tones_hz, d.dropped[0].split(":")[0]
    ([2400.0], 'harmonic 5 (4000 Hz, seen at 0 Hz)')
    """
    try:
        key = (float(fs), float(dither_hz), tuple(float(f) for f in coupled_hz),
               tuple(sorted(settings.items())))
        hash(key)
    except (TypeError, ValueError):
        return _design_iqkf(fs, dither_hz, coupled_hz=coupled_hz, **settings)
    d = _design_cached(key)
    return replace(d, F=d.F.copy(), H=d.H.copy(), Q=d.Q.copy(), gain=d.gain.copy(), P=d.P.copy(),
                   config=dict(d.config), tone_mult=list(d.tone_mult), tones_hz=list(d.tones_hz),
                   dropped=list(d.dropped))


@lru_cache(maxsize=128)
def _design_cached(key) -> IQDesign:
    fs, fd, coupled, items = key
    return _design_iqkf(fs, fd, coupled_hz=coupled, **dict(items))


def _design_iqkf(fs: float, dither_hz: float, *, coupled_hz=(), **settings) -> IQDesign:
    """Design the estimator: its model, steady-state gain and the C core's configuration.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    dither_hz : float
        The dither frequency at the start of the record, Hz, below fs/2.
    coupled_hz : sequence of float
        Other gyros' dither frequencies to model as fixed tones, Hz.
    **settings
        Any of :data:`DEFAULT_IQ` (``tune`` is ignored here).

    Returns
    -------
    IQDesign
    """
    unknown = sorted(set(settings) - set(DEFAULT_IQ))
    if unknown:
        raise InputError(f"unknown setting(s) {', '.join(unknown)}; valid: {', '.join(DEFAULT_IQ)}")
    s = {**DEFAULT_IQ, **settings}
    fs = _positive("fs", fs)
    fd = _positive("dither_hz", dither_hz)
    if not fd < fs / 2:
        raise InputError(f"dither_hz ({fd:g} Hz) must be below the Nyquist frequency fs/2 = "
                         f"{fs / 2:g} Hz")
    nb = s["iq_body_order"]
    if isinstance(nb, bool) or not float(nb).is_integer() or not 2 <= int(nb) <= 4:
        raise InputError(f"iq_body_order must be 2, 3 or 4, got {nb!r}")
    nb = int(nb)
    qb, qp, qe, qt, r = (_positive(k, s[k]) for k in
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
    mult, tones_hz, dropped = _tones(fs, fd, int(mh), coupled_hz)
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
    for m, f in zip(mult, tones_hz):
        blocks.append(_rot(2 * math.pi * f / fs))
        qdiag += [qt * qt] * 2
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
              "track_gain": tg, "track_block": int(tb), "track_limit": 2 * math.pi * tl / fs}
    return IQDesign(fs=fs, dither_hz=fd, body_order=nb, tone_mult=list(mult), tones_hz=tones_hz,
                    F=F, H=H, Q=Q, r=r, gain=K, P=P, innovation_var=S, config=config,
                    dropped=dropped)


def iqkf_reference(counts, design: IQDesign) -> dict:
    """The estimator in plain NumPy, full matrices, one Python step per sample (for cross-checks).

    Returns ``zero_lag`` and ``stripped`` (pulses, absolute), ``phasor`` (n, 2) and ``omega_hz``.
    Angles are relative to the first count in float64, as the C core's are relative to the newest.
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
    count = 0

    def set_f(wn):
        R = _rot(wn)
        F[nb:nb + 2, nb:nb + 2] = R
        F[nb:nb + 2, nb + 2:nb + 4] = R
        F[nb + 2:nb + 4, nb + 2:nb + 4] = R
        for h, m in enumerate(cfg["tone_mult"]):
            i = nb + 4 + 2 * h
            F[i:i + 2, i:i + 2] = _rot(m * wn if m > 0 else cfg["tone_omega"][h])

    set_f(w)
    for k in range(len(z)):
        x = F @ x
        e = zr[k] - H @ x
        x = x + K * e
        if cfg["track_gain"] > 0:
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
                        set_f(w)
        out_zl[k] = x[0]
        out_st[k] = zr[k] - (x[nb] + sum(x[nb + 4 + 2 * h] for h in range(len(cfg["tone_mult"]))))
        ph[k] = x[nb:nb + 2]
        om[k] = w
    base = float(z[0])
    return {"zero_lag": out_zl + base, "stripped": out_st + base, "phasor": ph,
            "omega_hz": om * design.fs / (2 * math.pi)}


def fir_acceleration(counts, fir_taps, *, block: int = 1 << 18) -> tuple[float, int]:
    """The largest smoothed angular acceleration of the low-passed angle, and where it is.

    The FIR output's rate (first difference) changes over ``ACCEL_SMOOTH`` samples, divided by
    ``ACCEL_SMOOTH``: pulses/sample^2 (times fs^2 for pulses/s^2). Computed block by block, so a
    record of any length is scanned in bounded memory. Returns ``(peak abs, sample index)``; the
    index is that of the counts, the FIR's delay taken out.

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
    n, m, d = z.shape[0], ACCEL_SMOOTH, (len(taps) - 1) // 2
    over = len(taps) + m
    if n < over + 1:
        return 0.0, 0
    peak, where = 0.0, 0
    for start in range(0, n - over, block):
        seg = (z[start:start + block + over] - z[start]).astype(np.float64)
        f = np.convolve(seg, taps, mode="valid")       # f[j]: low-passed angle at sample start + j + d
        r = np.diff(f)
        a = np.abs(r[m:] - r[:-m]) / m
        if a.size:
            j = int(np.argmax(a))
            if a[j] > peak:
                peak, where = float(a[j]), start + j + d + m // 2
    return peak, where


def tune_iqkf(counts: np.ndarray, fs: float, dither_hz: float, fir_taps: np.ndarray, *,
              coupled_hz=(), seconds: float = 4.0, settle_s: float = 0.5, precision: str = "double",
              candidates=TUNE_CANDIDATES, starts=(0,), guard: bool = True, gaps=None,
              **settings) -> tuple[dict, list]:
    """Pick the noise parameters from the record itself, against the time-aligned FIR.

    The FIR's output at sample ``k + D`` is the exact low-passed angle of sample ``k``; each candidate
    (``iq_q_body``, ``iq_q_envelope``, ``iq_q_phasor``) is run on the first ``seconds`` of the record
    and scored by the RMS of ``zero_lag[k] - fir[k + D]`` after ``settle_s``. No truth is needed: this
    is the seed paper's own yardstick, turned into a criterion. With several ``starts`` (sample
    indices of windows of ``seconds``), a candidate's score is its worst window's: the choice must
    hold where the record is hardest. Each run is behind the read-error guard (``guard``), as the
    demodulation will be, so a bad count in the window scores no candidate. ``gaps`` (samples
    missing before each count, or None) are bridged as in the demodulation, and the FIR is aligned
    by sample number.

    Returns ``(best settings, [(candidate dict, score pulses), ...])``.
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
    scores = []
    for qb, qe, qp in candidates:
        cand = {"iq_q_body": qb, "iq_q_envelope": qe, "iq_q_phasor": qp}
        des = design_iqkf(fs, dither_hz, coupled_hz=coupled_hz, **{**settings, **cand})
        pipe = _core.IQPipeline(fir_taps, des, precision=precision, guard={"enabled": guard},
                                fs=fs)
        worst = 0.0
        for z, h in zip(windows, holes):
            pipe.reset()
            n = z.shape[0]
            zl, fir = np.empty(n), np.empty(n)
            held = np.zeros(n, dtype=np.uint8)
            pipe.process(z, zl, fir, None, None, None, gaps=h, rejected=held)
            # a count the guard held has the prediction as its output, by design: the first
            # sample of a slip is then off by the slip, in every candidate that caught it;
            # scoring it would favour the candidates too loose to catch it
            zl[held.astype(bool)] = np.nan
            if h is None:
                err = zl[s0:n - d] - fir[s0 + d:]
            else:  # fir[j] is the angle of sample number num[j] - D: pair it with that sample
                num = np.cumsum(h + 1)
                j = np.flatnonzero(np.isin(num - d, num[s0:]))
                i = np.searchsorted(num, num[j] - d)
                # leave out what a gap's bridging touched (its first D samples after it, and the
                # FIR's window over it): the score is the steady tracking, as without gaps
                after = np.cumsum(np.bincount(num[h > 0], minlength=num[-1] + 1))
                touched = after[num[j]] - after[np.maximum(num[i] - 2 * d, 0)] > 0
                err = (zl[i] - fir[j])[~touched]
            err = err[np.isfinite(err)]
            worst = max(worst, float(np.sqrt(np.mean(err * err)) + MAX_WEIGHT * np.max(np.abs(err))))
        scores.append((cand, worst))
    best = min(scores, key=lambda t: t[1])[0]
    return best, scores


def tune_for_stream(z: np.ndarray | None, fs: float, dither_hz: float, fir_taps: np.ndarray, *,
                    coupled_hz=(), precision: str = "double", whole_record: bool = False,
                    seconds: float = 4.0, guard: bool = True, gaps=None, **iq) -> dict:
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
    """
    delay = (len(fir_taps) - 1) // 2
    need = int(round(1.0 * fs)) + delay
    if z is None or z.shape[0] < need:
        have = 0 if z is None else z.shape[0]
        return {"skipped": f"first chunk of {have} samples, tuning needs {need}: defaults used "
                           f"(iq_q_body {iq['iq_q_body']:g}, manoeuvre-safe)"}
    win = int(round(seconds * fs))
    to_si = fs * fs  # pulses/sample^2 -> pulses/s^2
    scan = fir_acceleration
    if gaps is not None and np.any(gaps):
        cuts = np.concatenate([[0], np.flatnonzero(gaps), [z.shape[0]]])

        def scan(x, h):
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
                             gaps=gaps, **iq)
    best = dict(best)
    if not whole_record and a0 < MANOEUVRE_ACCEL and best["iq_q_body"] < Q_BODY_SAFE:
        note = (f"no motion in the tuning window (peak acceleration {a0 * to_si:.3g} pulses/s^2, "
                f"below {MANOEUVRE_ACCEL * to_si:.3g}) and the rest of the stream unseen: "
                f"iq_q_body kept >= {Q_BODY_SAFE:g} (tuning chose {best['iq_q_body']:g}) so later "
                f"manoeuvres are followed (acceleration steps of 400 deg/s^2 at 0.466 arcsec/pulse "
                f"= 8e5 pulses/s^2 tested)")
        best["iq_q_body"] = Q_BODY_SAFE
    rep = {"criterion": "rms + 0.1 max of zero_lag - aligned FIR, pulses (worst window)",
           "samples": int(min(z.shape[0], win)), "window_starts": [int(a) for a in starts],
           "accel_first_window_pulses_s2": a0 * to_si,
           "candidates": [{**c, "score_pulses": sc} for c, sc in scores], "chosen": best}
    if note:
        rep["guard"] = note
    return rep
