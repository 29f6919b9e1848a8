"""Prototype of kalman-iq's agility (issue 10): shock and vibration records, a ladder of gains.

    python bench/agility_prototype.py [--seed 1]
"""

from __future__ import annotations

import argparse
import ctypes
import math

import numpy as np
import scipy.linalg as la

import rlgdemod
from rlgdemod import _core
from rlgdemod.design import design_filters
from rlgdemod.iqkf import design_iqkf
from rlgdemod.simulate import simulate

PULSE_DEG = 0.466 / 3600.0


def shock_rate(n, fs, times_s=(3.0, 7.0), peaks=(200.0, -150.0), rise_s=0.005, hold_s=0.05):
    """Rate profile, deg/s: at each time a ramp to the peak in rise_s, held hold_s, back in rise_s."""
    t = np.arange(n) / fs
    r = np.zeros(n)
    for t0, pk in zip(times_s, peaks):
        k = np.interp(t, [t0, t0 + rise_s, t0 + rise_s + hold_s, t0 + 2 * rise_s + hold_s],
                      [0, 1, 1, 0], left=0, right=0)
        r += pk * k
    return r


def shock_record(seconds=10.0, seed=1, fs=4000.0, base_rate=0.0, **kw):
    n = int(seconds * fs)
    rate = shock_rate(n, fs) + base_rate
    return simulate("static", seconds=seconds, seed=seed, motion="user", rate_deg_s=rate, **kw)


def vibration_record(seconds=6.0, seed=1, fs=4000.0, tones=((150.0, 30.0),), turn_deg_s=30.0, **kw):
    """A turn (constant rate after a 0.5 s ramp) with angular vibration tones (Hz, pulses)."""
    n = int(seconds * fs)
    t = np.arange(n) / fs
    rng = np.random.default_rng(seed + 100)
    ang = turn_deg_s * np.where(t < 0.5, t * t, t - 0.25)
    for f, a in tones:
        ang = ang + a * PULSE_DEG * np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi))
    return simulate("static", seconds=seconds, seed=seed, motion="user", angle_deg=ang, **kw)


def metrics(zl, truth, fs, skip_s=1.0):
    k0 = int(skip_s * fs)
    e = zl[k0:] - truth[k0:]
    return float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e)))


def lyap_factor(Pa, Pb):
    """max over e of (e' Pb^-1 e) / (e' Pa^-1 e): the growth of V at a switch from metric a to b."""
    return float(la.eigh(Pa, Pb, eigvals_only=True)[-1])


def contraction(A, P, tau):
    """|| L^-1 A^tau L ||_2^2 with P = L L': V's largest factor over tau steps of A."""
    L = la.cholesky(P, lower=True)
    M = la.solve_triangular(L, np.linalg.matrix_power(A, tau) @ L, lower=True)
    return float(np.linalg.norm(M, 2) ** 2)


def design_ladder(base, fs, fd, qbs, qacc=(), sigma=5.0, holds=None):
    """Agile designs: the base settings with iq_q_body -> each of qbs (quiet to agile)."""
    levels = []
    for j, qb in enumerate(qbs):
        d = design_iqkf(fs, fd, **{**base, "iq_q_body": qb})
        if qacc:
            Q = d.Q.copy()
            nb = d.body_order
            Q[nb - 2, nb - 2] += qacc[j] ** 2
            P = la.solve_discrete_are(d.F.T, d.H[:, None], Q, np.array([[d.r]]))
            S = float(d.H @ P @ d.H + d.r)
            d.Q, d.P, d.innovation_var, d.gain = Q, P, S, P @ d.H / S
        levels.append(d)
    return levels


def check_holds(quiet, levels, holds):
    """Per agile level i: c_i (V's growth stepping down to i-1) and the contraction over hold_i."""
    chain = [quiet] + levels
    out = []
    for i in range(1, len(chain)):
        d = chain[i]
        A = d.F @ (np.eye(d.num_states) - np.outer(d.gain, d.H))
        c = lyap_factor(chain[i].P, chain[i - 1].P)
        g = contraction(A, d.P, holds[i - 1])
        out.append((c, g, c * g))
    return out


def run(counts, fir_taps, quiet, levels, limits, holds, precision="double"):
    pipe = _core.IQPipeline(fir_taps, quiet, precision=precision)
    lib = pipe._lib
    fn = lib.rlgd_iqpipe_set_agility
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.POINTER(ctypes.c_double), ctypes.c_int,
                   ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)]
    lib.rlgd_iqpipe_agile_events.restype = ctypes.c_int64
    lib.rlgd_iqpipe_agile_events.argtypes = [ctypes.c_void_p]
    if levels:
        g = np.ascontiguousarray(np.concatenate([d.gain for d in levels]))
        lim = np.ascontiguousarray(limits, dtype=np.float64)
        hd = (ctypes.c_int * len(holds))(*holds)
        st = fn(pipe._state.ctypes.data, len(levels), g.ctypes.data_as(ctypes.POINTER(ctypes.c_double)),
                len(g), lim.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), hd)
        assert st == 0, st
    z = np.ascontiguousarray(counts, dtype=np.int64)
    n = len(z)
    zl, fir, stp = np.empty(n), np.empty(n), np.empty(n)
    pipe.process(z, zl, fir, stp, None, None)
    return zl, fir, stp, int(lib.rlgd_iqpipe_agile_events(pipe._state.ctypes.data))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    fs, fd = 4000.0, 343.0
    taps = design_filters(fs).fir_taps
    recs = {"shock": shock_record(seed=args.seed), "vib150": vibration_record(seed=args.seed),
            "static": simulate("static", seconds=6, seed=args.seed),
            "radar": simulate("radar_scan", seconds=6, seed=args.seed),
            "noise_strong": simulate("noise_strong", seconds=6, seed=args.seed)}
    for name, rec in recs.items():
        out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
        tun = out.settings[0].get("tuning", {})
        print(name, "default", "%.3f / %.2f" % metrics(out.zero_lag, rec.truth, fs),
              {k: tun.get("chosen", {}).get(k) if isinstance(tun.get("chosen"), dict) else None
               for k in ("iq_q_body",)})


if __name__ == "__main__":
    main()


def step_down_growth(lo, hi, tau):
    """|| L_lo^-1 A_hi^tau L_hi ||_2^2: V's largest factor over tau samples at level hi and the step
    down to lo (V_i(e) = e' P_i^-1 e on the prior error, P_i = L_i L_i')."""
    A = hi.F @ (np.eye(hi.num_states) - np.outer(hi.gain, hi.H))
    Lhi = la.cholesky(hi.P, lower=True)
    Llo = la.cholesky(lo.P, lower=True)
    M = la.solve_triangular(Llo, np.linalg.matrix_power(A, tau) @ Lhi, lower=True)
    return float(np.linalg.norm(M, 2) ** 2)


def design_agility(quiet, fs, fd, base, top=1.0, factor=10.0, sigma=5.0, margin=0.5,
                   min_hold=16, max_hold=4096):
    """Ladder above the quiet design: q_body geometric from quiet's up to `top`."""
    q0 = float(base.get("iq_q_body_quiet"))
    qbs = []
    q = q0
    while q * factor < top * 1.0001:
        q *= factor
        qbs.append(q)
    if not qbs or qbs[-1] < top / 1.0001:
        qbs.append(top)
    b = {k: v for k, v in base.items() if k != "iq_q_body_quiet"}
    levels = [design_iqkf(fs, fd, **{**b, "iq_q_body": qb}) for qb in qbs]
    chain = [quiet] + levels
    holds, mus = [], []
    for i in range(1, len(chain)):
        tau = min_hold
        while step_down_growth(chain[i - 1], chain[i], tau) > margin and tau < max_hold:
            tau *= 2
        holds.append(tau)
        mus.append(step_down_growth(chain[i - 1], chain[i], tau))
    limits = [sigma * math.sqrt(d.innovation_var) for d in chain]
    return levels, holds, limits, mus, qbs


def _with_noise(d, extra_diag):
    Q = d.Q + np.diag(extra_diag)
    P = la.solve_discrete_are(d.F.T, d.H[:, None], Q, np.array([[d.r]]))
    S = float(d.H @ P @ d.H + d.r)
    from dataclasses import replace
    return replace(d, Q=Q, P=P, innovation_var=S, gain=P @ d.H / S)


def design_agility_rate(quiet, tops=(10.0, 1.0, 0.1, 0.01), state=1, sigma=5.0, margin=0.5,
                        min_hold=16, max_hold=4096, extra_state=None):
    """Ladder: quiet Q plus a random walk of s (pulses/sample per sample) on body state `state`."""
    n = quiet.num_states
    levels = []
    for s in sorted(tops):
        ex = np.zeros(n)
        ex[state] = s * s
        if extra_state is not None:
            ex[extra_state[0]] = (s * extra_state[1]) ** 2
        levels.append(_with_noise(quiet, ex))
    chain = [quiet] + levels
    holds, mus = [], []
    for i in range(1, len(chain)):
        tau = min_hold
        while step_down_growth(chain[i - 1], chain[i], tau) > margin and tau < max_hold:
            tau *= 2
        holds.append(tau)
        mus.append(step_down_growth(chain[i - 1], chain[i], tau))
    limits = [sigma * math.sqrt(d.innovation_var) for d in chain]
    return levels, holds, limits, mus, sorted(tops)


def riccati_prior_step(d, P, K):
    """Prior error covariance after one sample with gain K: A P A' + Q + F K r K' F'."""
    A = d.F @ (np.eye(d.num_states) - np.outer(K, d.H))
    FK = d.F @ K
    return A @ P @ A.T + d.Q + d.r * np.outer(FK, FK), A


def design_schedule(quiet, inflate=(30.0, 30.0, 20.0, 5.0), holds=(4, 4, 8, 16, 32, 64),
                    sigma=5.0, pick="mid"):
    """Gains of the ladder: snapshots of the Kalman gain after a reset P0 = P_quiet + diag(inflate^2)
    on the body states, held `holds` samples each (most agile first)."""
    n, nb = quiet.num_states, quiet.body_order
    P0 = quiet.P.copy()
    for i, s in enumerate(inflate[:nb]):
        P0[i, i] += s * s
    # the optimal time-varying gains from P0
    M = int(sum(holds))
    Ps, Ks = [], []
    P = P0
    for k in range(M):
        S = float(quiet.H @ P @ quiet.H + quiet.r)
        K = P @ quiet.H / S
        Ps.append(P)
        Ks.append(K)
        P, _ = riccati_prior_step(quiet, P, K)
    gains, limits, start = [], [], 0
    for h in holds:
        j = start + (h - 1) // 2 if pick == "mid" else start
        gains.append(Ks[j])
        start += h
    # the implemented filter's error covariance W_k from W_0 = P0, and the checks
    W, Phi = P0, np.eye(n)
    worst_reset = 0.0     # max over k of lambda_max(W_k, W_0): > 1 means a reset could raise V
    Ws = []
    for K, h in zip(gains, holds):
        S = float(quiet.H @ W @ quiet.H + quiet.r)
        limits.append(sigma * math.sqrt(S))
        for _ in range(h):
            Ws.append(W)
            worst_reset = max(worst_reset, float(la.eigh(W, P0, eigvals_only=True)[-1]))
            W, A = riccati_prior_step(quiet, W, K)
            Phi = A @ Phi
    Ws.append(W)
    worst_reset = max(worst_reset, float(la.eigh(W, P0, eigvals_only=True)[-1]),
                      float(la.eigh(quiet.P, P0, eigvals_only=True)[-1]))
    c_trunc = float(la.eigh(W, quiet.P, eigvals_only=True)[-1])
    LW = la.cholesky(W, lower=True)
    L0 = la.cholesky(P0, lower=True)
    contr = float(np.linalg.norm(la.solve_triangular(LW, Phi @ L0, lower=True), 2) ** 2)
    # C order: level 1 the quietest piece (last), level L the first
    levels = [replace_gain(quiet, g) for g in gains[::-1]]
    lim = [sigma * math.sqrt(quiet.innovation_var)] + limits[::-1]
    return levels, list(holds)[::-1], lim, {"reset": worst_reset, "trunc": c_trunc,
                                            "contraction": contr, "cycle": c_trunc * contr}


def replace_gain(d, g):
    from dataclasses import replace
    return replace(d, gain=np.asarray(g))


def trigger_products(quiet, levels, holds, W, tail=4096):
    """||T_m||_W for m = 1 .. sum(holds) + tail, T_m the error transition over the m samples from a
    trigger (top level first, then down the ladder, then quiet). Returns (norms array, M)."""
    def amat(g):
        return quiet.F @ (np.eye(quiet.num_states) - np.outer(g, quiet.H))
    seq = []
    for d, h in zip(levels[::-1], holds[::-1]):      # top level first
        seq += [amat(d.gain)] * h
    M = len(seq)
    A0 = amat(quiet.gain)
    L = la.cholesky(W, lower=True)
    Li = la.solve_triangular(L, np.eye(len(W)), lower=True)
    T = np.eye(len(W))
    out = []
    for m in range(M + tail):
        T = (seq[m] if m < M else A0) @ T
        out.append(np.linalg.norm(Li @ T @ L, 2))
    return np.array(out), M


def inflation_filter(counts, quiet, inflate=(1.0, 1.0, 1.0, 0.1), scale="e2", sigma=5.0,
                     tol=1e-6, max_len=20000, fixed=(30.0, 30.0, 20.0, 2.0)):
    """NumPy prototype: the quiet fixed gain; on |e| > sigma sqrt(S) the body covariance is
    inflated (P <- P + dP) and the Kalman covariance runs until its gain is within tol of the
    quiet gain. No frequency tracking. Returns (zero_lag absolute, agile mask, events)."""
    z = np.asarray(counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    F, H, Q, r = quiet.F, quiet.H, quiet.Q, quiet.r
    n, nb = quiet.num_states, quiet.body_order
    Kq, Sq = quiet.gain, quiet.innovation_var
    kq_scale = np.max(np.abs(Kq))
    x = np.zeros(n)
    P = None
    out = np.empty(len(z))
    agile = np.zeros(len(z), bool)
    events = 0
    for k in range(len(z)):
        x = F @ x
        e = zr[k] - H @ x
        if P is None:
            S = Sq
        else:
            P = F @ P @ F.T + Q
            S = float(H @ P @ H + r)
        if e * e > sigma * sigma * S:
            if P is None:
                P = quiet.P.copy()
                events += 1
            dp = np.zeros(n)
            if scale == "e2":
                dp[:nb] = (np.asarray(inflate[:nb]) ** 2) * e * e
            else:
                dp[:nb] = np.asarray(fixed[:nb]) ** 2
            P = P + np.diag(dp)
            S = float(H @ P @ H + r)
        if P is None:
            x = x + Kq * e
        else:
            ph = P @ H
            K = ph / S
            x = x + K * e
            P = P - np.outer(K, ph)
            P = 0.5 * (P + P.T)
            agile[k] = True
            if np.max(np.abs(K - Kq)) < tol * kq_scale:
                P = None
        out[k] = x[0]
    return out + z[0], agile, events


def run_c(counts, fir_taps, quiet, sigma=5.0, inflate=(30.0, 30.0, 20.0, 2.0), tol=1e-4,
          max_len=16384, precision="double", enable=True):
    """The C core's agile kalman-iq (rlgd_iqpipe_set_agility) on counts."""
    pipe = _core.IQPipeline(fir_taps, quiet, precision=precision)
    lib = pipe._lib
    dp = ctypes.POINTER(ctypes.c_double)
    fn = lib.rlgd_iqpipe_set_agility
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, dp, ctypes.c_int, dp, dp, ctypes.c_int,
                   ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    lib.rlgd_iqpipe_agile_events.restype = ctypes.c_int64
    lib.rlgd_iqpipe_agile_events.argtypes = [ctypes.c_void_p]
    n = quiet.num_states
    P = np.ascontiguousarray(0.5 * (quiet.P + quiet.P.T))
    q = np.ascontiguousarray(np.diag(quiet.Q))
    inf = np.zeros(n)
    inf[:quiet.body_order] = np.asarray(inflate[:quiet.body_order]) ** 2
    st = fn(pipe._state.ctypes.data, int(enable), P.ctypes.data_as(dp), n * n, q.ctypes.data_as(dp),
            inf.ctypes.data_as(dp), n, quiet.r, sigma, tol, max_len)
    assert st == 0, st
    z = np.ascontiguousarray(counts, dtype=np.int64)
    m = len(z)
    zl, fir, stp = np.empty(m), np.empty(m), np.empty(m)
    pipe.process(z, zl, fir, stp, None, None)
    return zl, fir, stp, int(lib.rlgd_iqpipe_agile_events(pipe._state.ctypes.data))
