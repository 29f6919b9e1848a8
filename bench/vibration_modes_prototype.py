"""Vibration modes in the body model under drive noise injection: a NumPy prototype (issue 10).

    python bench/vibration_modes_prototype.py [--seeds 20 21] [--seconds 6] [--what oracle modes]

The records are bench/field_sweep.py's vibration line on the drive-noise gyros: 30 pulses at 150 Hz
on fast tracking, and 50-150 Hz band noise of 30 pulses on a 20 deg/s turn, drive noise 0.2
(noise_mild) and 0.8 (noise_strong). Error ``zero_lag - truth`` after 1 s, pulses (RMS / max).

Every filter here is the fixed-gain (steady-state) Kalman filter of a linear model, run in a plain
Python loop, zero lag (the filtered estimate at the newest sample):

* ``oracle``: the dither known (``counts - rec.dither``, which holds the harmonics too), a body only:
  the floor of a causal, zero-lag estimate that follows the vibration. ``taylor``: the estimator's
  own body (order 4, jerk random walk ``q_b``); ``modes``: a stiff Taylor body plus a mode at each
  of the vibration's true frequencies (the simulator's), the best case of detection.
* ``modes``: the estimator's model (body, the dither phasor and its envelope rate, the 3rd and 5th
  harmonics) with vibration modes added to the body: each a phasor ``v`` rotating at the mode's
  frequency, ``v(k+1) = a R(w_v) v(k) + w_v`` (random walk ``q_v``, damping ``a <= 1``), whose real
  part is angle (in the measurement *and* in the output). The modes are found in the record, as
  the dither is: the peaks of the count increments' spectrum between 20 Hz and 0.7 f_d (first
  4 s, Hann, 4x zero padding), or for a band, modes spread over it. The candidates' noise
  parameters are picked by the innovations' likelihood (mean ``log S + e^2 / S`` over the first
  4 s), as tuning does for vibration bodies. ``true_modes``: a grid of modes at the simulator's
  frequency (the best case); ``detected``: the lines and band found; ``select``: today's vibration
  candidates against the mode candidates, both by the likelihood (what tuning now does).
* ``band``: band-limited bodies for band noise: white noise through a Butterworth band-pass over
  the detected band (orders 3-10, as extra body states), and 3, 5, 8 damped modes splitting it.

Each line prints best RMS, best max and the likelihood's pick (RMS / max and its parameters).
(docs/zero_latency_estimator.md, section 5.3, has the figures and what they mean.)
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy import linalg

from rlgdemod.design.autoconfig import _spectrum_peak, detect_dither
from rlgdemod.sim import simulate

FAST_TRACKING = {"motion": "sine", "amplitude_deg": 5.0, "freq_hz": 1.0}
TURN_20 = {"motion": "rate", "rate_deg_s": 20.0}
RECORDS = {
    "150 Hz": {"vibration_pulses": 30.0, "vibration_hz": [150.0], **FAST_TRACKING},
    "band": {"vibration_pulses": 30.0, "vibration_band_hz": [50.0, 150.0], **TURN_20},
}
GYROS = {"clean": 0.0, "mild": 0.2, "strong": 0.8}
R_QUANT = 1.0 / 12.0


def _rot(w):
    c, s = math.cos(w), math.sin(w)
    return np.array([[c, -s], [s, c]])


def model(fs, *, body_order=4, q_b=1e-3, dither_hz=None, q_e=0.006, q_p=0.02, q_t=0.005,
          harmonics=(3, 5), modes=(), shapers=()):
    """(F, H, C, Q): transition, measurement row, output row (the angle) and process noise.

    ``modes``: (frequency Hz, random walk q_v, damping a) per vibration mode; ``shapers``:
    (A, b, c, sigma) per band-limited body part, ``s(k+1) = A s(k) + b w``, angle ``c s``,
    ``w`` white of standard deviation sigma.
    """
    nb = body_order
    Fb = np.array([[1.0 / math.factorial(j - i) if j >= i else 0.0 for j in range(nb)]
                   for i in range(nb)])
    blocks, q, h, c = [Fb], [0.0] * (nb - 1) + [q_b * q_b], [1.0] + [0.0] * (nb - 1), None
    c = list(h)
    for f, qv, a in modes:
        blocks.append(a * _rot(2 * math.pi * f / fs))
        q += [qv * qv] * 2
        h += [1.0, 0.0]
        c += [1.0, 0.0]
    qblocks = []
    for A, b, cc, sig in shapers:
        blocks.append(A)
        qblocks.append((len(q), sig * sig * np.outer(b, b)))
        q += [0.0] * len(b)
        h += list(cc)
        c += list(cc)
    if dither_hz is not None:
        R = _rot(2 * math.pi * dither_hz / fs)
        blocks.append(np.block([[R, R], [np.zeros((2, 2)), R]]))
        q += [q_p * q_p] * 2 + [q_e * q_e] * 2
        h += [1.0, 0.0, 0.0, 0.0]
        c += [0.0] * 4
        for m in harmonics:
            blocks.append(_rot(2 * math.pi * m * dither_hz / fs))
            q += [q_t * q_t] * 2
            h += [1.0, 0.0]
            c += [0.0, 0.0]
    Q = np.diag(q)
    for i, qb_ in qblocks:
        Q[i:i + len(qb_), i:i + len(qb_)] += qb_
    return linalg.block_diag(*blocks), np.array(h), np.array(c), Q


def steady_gain(F, H, Q, r=R_QUANT):
    P = linalg.solve_discrete_are(F.T, H[:, None], Q, np.array([[r]]))
    S = float(H @ P @ H + r)
    return P @ H / S, S


def run(z, F, H, C, K):
    """Fixed-gain filter: (zero-lag output, innovations). z relative to its first sample."""
    n = len(z)
    A = F - np.outer(K, H @ F)           # x_post(k) = A x_post(k-1) + K z(k)
    hF = H @ F
    x = np.zeros(F.shape[0])
    out, inn = np.empty(n), np.empty(n)
    for k in range(n):
        inn[k] = z[k] - hF @ x
        x = A @ x + K * z[k]
        out[k] = C @ x
    return out, inn


def nll(inn, S, fs, seconds=4.0, settle_s=0.5):
    e = inn[int(settle_s * fs):int(seconds * fs)]
    return float(np.log(S) + np.mean(e * e) / S)


def figures(zl, rec):
    e = (zl - rec.truth)[int(rec.fs):]
    return float(np.sqrt(np.mean(e * e))), float(np.abs(e).max())


def vibration_peaks(counts, fs, dither_hz, *, seconds=4.0, lo_hz=20.0, hi_frac=0.7, n_max=4,
                    rel_db=-20.0):
    """Spectral peaks of the count increments between lo_hz and hi_frac f_d (first seconds).

    Returns [(frequency Hz, amplitude of the angle line, pulses)], strongest first, each at least
    rel_db below the strongest and 20 dB above the band's median; a band shows as many peaks.
    """
    d = np.diff(np.asarray(counts[: int(seconds * fs)], dtype=np.float64))
    d -= d.mean()
    n = len(d)
    w = np.hanning(n)
    spec = np.abs(np.fft.rfft(d * w, 4 * n)) * 2 / w.sum()
    f = np.fft.rfftfreq(4 * n, 1 / fs)
    band = (f > lo_hz) & (f < hi_frac * dither_hz)
    s, fb = spec[band], f[band]
    floor = np.median(s)
    peaks = []
    for i in np.argsort(s)[::-1]:
        if s[i] < max(10 * floor, s.max() * 10 ** (rel_db / 20)) or len(peaks) >= n_max:
            break
        if all(abs(fb[i] - p) > 5.0 for p, _ in peaks):
            # increment amplitude -> angle amplitude: |1 - exp(-i w)| = 2 sin(w / 2)
            peaks.append((float(fb[i]), float(s[i] / (2 * math.sin(math.pi * fb[i] / fs)))))
    # each peak refined as the dither is (golden-section search of the windowed DTFT)
    return [(_spectrum_peak(d, fs, f0 - 0.5, f0 + 0.5)[0], a) for f0, a in peaks]


def band_of(counts, fs, dither_hz, *, seconds=4.0, lo_hz=20.0, hi_frac=0.7, frac=0.9):
    """The frequency band holding frac of the vibration's angle power (lo, hi Hz), from the
    increments' spectrum between lo_hz and hi_frac f_d, or None if the power is in a few lines."""
    d = np.diff(np.asarray(counts[: int(seconds * fs)], dtype=np.float64))
    d -= d.mean()
    f, p = _welch(d, fs)
    band = (f > lo_hz) & (f < hi_frac * dither_hz)
    pa = p[band] / (2 * np.sin(np.pi * f[band] / fs)) ** 2   # angle PSD
    cum = np.cumsum(pa) / pa.sum()
    fb = f[band]
    return float(fb[np.searchsorted(cum, (1 - frac) / 2)]), float(fb[np.searchsorted(cum, (1 + frac) / 2)])


def bandpass_shaper(lo_hz, hi_hz, order, fs, sigma):
    """A Butterworth band-pass of the given order as a body part driven by white noise: its
    spectrum is flat in the band and falls as a 2*order-pole filter's outside (one sample of delay
    added so that the angle is a state, with no direct term)."""
    from scipy.signal import butter, tf2ss
    # second-order sections in cascade (one polynomial of order 8 is ill-conditioned)
    A = np.zeros((0, 0))
    B = np.zeros(0)
    C = np.zeros(0)
    D = 1.0
    for sec in butter(order, [lo_hz, hi_hz], btype="band", fs=fs, output="sos"):
        a_, b_, c_, d_ = tf2ss(sec[:3], sec[3:])
        n0, n1 = len(B), a_.shape[0]
        # the section's input is the cascade so far: u = C s + D w
        A = np.block([[A, np.zeros((n0, n1))], [np.outer(b_[:, 0], C), a_]])
        B = np.r_[B, b_[:, 0] * D]
        C = np.r_[d_[0, 0] * C, c_[0]]
        D = d_[0, 0] * D
    # one sample of delay: the angle is a state d(k+1) = C s(k) + D w(k)
    n = len(B)
    A = np.block([[A, np.zeros((n, 1))], [C[None, :], np.zeros((1, 1))]])
    return A, np.r_[B, D], np.r_[np.zeros(n), 1.0], sigma


def _welch(x, fs, n=512):
    from scipy.signal import welch
    return welch(x, fs, nperseg=n)


def oracle(rec, modes_true):
    """The dither known: a Taylor body (best q_b) and a stiff body + the true modes."""
    origin = float(rec.counts[0]) - float(rec.dither[0])
    z = (rec.counts - rec.counts[0]).astype(float) - (rec.dither - rec.dither[0])
    res = {}
    best = None
    for qb in (0.01, 0.03, 0.1, 0.3, 1.0):
        F, H, C, Q = model(rec.fs, q_b=qb)
        K, S = steady_gain(F, H, Q)
        zl, _ = run(z, F, H, C, K)
        fig = figures(zl + origin, rec)
        res[f"taylor q_b={qb:g}"] = fig
        best = fig if best is None or fig[0] < best[0] else best
    for qv in (0.003, 0.01, 0.03, 0.1):
        F, H, C, Q = model(rec.fs, q_b=1e-3, modes=[(f, qv, 1.0) for f in modes_true])
        K, S = steady_gain(F, H, Q)
        zl, _ = run(z, F, H, C, K)
        res[f"stiff+true modes q_v={qv:g}"] = figures(zl + origin, rec)
    return res


DITHER_MODELS = ((3e-4, 0.02), (3e-3, 0.1), (0.006, 0.02), (0.02, 0.05), (0.01, 0.2), (0.03, 0.5))


def grid(rec, modes_of, *, bodies=(1e-3, 1e-2), q_vs=(0.003, 0.01, 0.03, 0.1),
         dither_models=DITHER_MODELS, dampings=(1.0,)):
    """Every candidate (q_b, (q_e, q_p), q_v, a) of the full model with the given modes:
    [(candidate, rms, max, nll)]. ``modes_of(q_v, a)`` gives the mode list."""
    fd = detect_dither(rec.counts, rec.fs)[0]["dither_hz"]
    z = (rec.counts - rec.counts[0]).astype(float)
    out = []
    for qb in bodies:
        for qe, qp in dither_models:
            for qv in q_vs:
                for a in dampings:
                    F, H, C, Q = model(rec.fs, q_b=qb, dither_hz=fd, q_e=qe, q_p=qp,
                                       modes=modes_of(qv, a))
                    K, S = steady_gain(F, H, Q)
                    zl, inn = run(z, F, H, C, K)
                    rms, mx = figures(zl + rec.counts[0], rec)
                    out.append(((qb, qe, qp, qv, a), rms, mx, nll(inn, S, rec.fs)))
    return out


#: today's vibration candidates (kalman_iq_tuning: q_b >= VIBRATION_BODY with four dither models)
TODAY = [(qb, qe, qp) for qb in (0.03, 0.1, 0.3)
         for qe, qp in ((3e-4, 0.02), (3e-3, 0.1), (0.006, 0.02), (0.02, 0.05))]
#: the mode candidates: a stiff body, every dither model, the modes' random walk
MODE_BODIES, MODE_QV = (3e-5, 1e-4, 1e-3), (3e-3, 1e-2)


def select(rec, n_modes=2):
    """Today's vibration candidates and the mode candidates (the lines found in the record), all
    scored by the likelihood: (today's pick, the pick among all, the lines found)."""
    fd = detect_dither(rec.counts, rec.fs)[0]["dither_hz"]
    lines = [f for f, _ in vibration_peaks(rec.counts, rec.fs, fd, n_max=n_modes)]
    rows = []
    z = (rec.counts - rec.counts[0]).astype(float)
    for qb, qe, qp in TODAY:
        rows.append(_one(rec, z, fd, ("today", qb, qe, qp), qb, qe, qp, []))
    pick_today = min(rows, key=lambda r: r[3])
    if lines:
        for qb in MODE_BODIES:
            for qe, qp in DITHER_MODELS:
                for qv in MODE_QV:
                    rows.append(_one(rec, z, fd, ("modes", qb, qe, qp, qv), qb, qe, qp,
                                     [(f, qv, 1.0) for f in lines]))
    return pick_today, min(rows, key=lambda r: r[3]), lines


def _one(rec, z, fd, label, qb, qe, qp, modes):
    F, H, C, Q = model(rec.fs, q_b=qb, dither_hz=fd, q_e=qe, q_p=qp, modes=modes)
    K, S = steady_gain(F, H, Q)
    zl, inn = run(z, F, H, C, K)
    rms, mx = figures(zl + rec.counts[0], rec)
    return label, rms, mx, nll(inn, S, rec.fs)


def summary(rows):
    """Best RMS, best max (each with its candidate) and the likelihood's pick."""
    br = min(rows, key=lambda r: r[1])
    bm = min(rows, key=lambda r: r[2])
    pick = min(rows, key=lambda r: r[3])
    fmt = lambda r: f"{r[1]:.3f} / {r[2]:.2f} {r[0]}"   # noqa: E731
    return f"best rms {fmt(br)} | best max {fmt(bm)} | nll pick {fmt(pick)}"


def damped_band_modes(lo_hz, hi_hz, n_modes, fs, rms, scale):
    """n_modes damped modes splitting [lo, hi] Hz, each of the band's share of the angle power
    (``rms`` pulses over the band) times ``scale``: (frequency, q_v, damping a)."""
    width = (hi_hz - lo_hz) / n_modes
    a = math.exp(-math.pi * width / fs)
    qv = math.sqrt(rms * rms / n_modes * (1 - a * a)) * scale
    return [(lo_hz + width * (j + 0.5), qv, a) for j in range(n_modes)]


def band_bodies(rec, *, orders=(3, 4, 6, 8, 10), mode_counts=(3, 5, 8), rms=21.2):
    """Band-limited bodies on a band record: for each Butterworth order and each count of damped
    modes over the detected band, the likelihood's pick and the best figures (rows as grid())."""
    fd = detect_dither(rec.counts, rec.fs)[0]["dither_hz"]
    lo, hi = band_of(rec.counts, rec.fs, fd)
    z = (rec.counts - rec.counts[0]).astype(float)
    out = {}
    dms = DITHER_MODELS[2:]
    for order in orders:
        rows = []
        for scale in (0.3, 1.0, 3.0):
            sig = math.sqrt(rms * rms * rec.fs / (2 * (hi - lo))) * scale
            for qb in (3e-5, 1e-3):
                for qe, qp in dms:
                    F, H, C, Q = model(rec.fs, q_b=qb, dither_hz=fd, q_e=qe, q_p=qp,
                                       shapers=[bandpass_shaper(lo, hi, order, rec.fs, sig)])
                    K, S = steady_gain(F, H, Q)
                    zl, inn = run(z, F, H, C, K)
                    rms_, mx = figures(zl + rec.counts[0], rec)
                    rows.append(((order, scale, qb, qe, qp), rms_, mx, nll(inn, S, rec.fs)))
        out[f"band-pass body, order {order} over {lo:.0f}-{hi:.0f} Hz"] = rows
    for m in mode_counts:
        rows = grid(rec, lambda qv, a: damped_band_modes(lo, hi, m, rec.fs, rms, qv),
                    bodies=(3e-5, 1e-3), q_vs=(0.3, 1.0, 3.0), dither_models=dms)
        out[f"{m} damped modes over {lo:.0f}-{hi:.0f} Hz"] = rows
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[20, 21])
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--gyros", nargs="+", default=["mild", "strong"], choices=list(GYROS))
    ap.add_argument("--records", nargs="+", default=list(RECORDS), choices=list(RECORDS))
    ap.add_argument("--what", nargs="+", default=["oracle"], choices=["oracle", "true_modes", "detected", "select", "band"])
    args = ap.parse_args()
    for gyro in args.gyros:
        for name in args.records:
            for seed in args.seeds:
                rec = simulate("static", seconds=args.seconds, seed=seed,
                               noise_injection=GYROS[gyro], **RECORDS[name])
                t0 = time.process_time()
                modes_true = [float(f) for f in rec.params["vibration_hz"]] if name == "150 Hz" \
                    else []
                if "oracle" in args.what:
                    for k, (rms, mx) in oracle(rec, modes_true).items():
                        print(f"{gyro:6} {name:7} {seed}  oracle {k:28} {rms:.3f} / {mx:.2f}",
                              flush=True)
                if "true_modes" in args.what and modes_true:
                    rows = grid(rec, lambda qv, a: [(f, qv, a) for f in modes_true])
                    print(f"{gyro:6} {name:7} {seed}  true modes: {summary(rows)}", flush=True)
                if "detected" in args.what:
                    fd = detect_dither(rec.counts, rec.fs)[0]["dither_hz"]
                    peaks = vibration_peaks(rec.counts, rec.fs, fd)
                    print(f"{gyro:6} {name:7} {seed}  peaks {[(round(f, 1), round(a, 1)) for f, a in peaks]}"
                          f" band {band_of(rec.counts, rec.fs, fd)}")
                if "select" in args.what:
                    today, pick, lines = select(rec)
                    print(f"{gyro:6} {name:7} {seed}  select: today {today[1]:.3f} / {today[2]:.2f}"
                          f" {today[0]}  with modes {pick[1]:.3f} / {pick[2]:.2f} {pick[0]}"
                          f"  lines {[round(f, 2) for f in lines]}", flush=True)
                if "band" in args.what and name == "band":
                    for k, rows in band_bodies(rec).items():
                        print(f"{gyro:6} {name:7} {seed}  {k}: {summary(rows)}", flush=True)
                print(f"  ({time.process_time() - t0:.1f} CPU s)")


if __name__ == "__main__":
    main()
