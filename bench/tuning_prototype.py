"""Tuning criteria for kalman-iq with agility (issue 10): per candidate, the aligned-FIR score, the
innovation likelihood and the share of samples spent agile, beside the truth error. Prototype."""

from __future__ import annotations

import ctypes
import math
import sys

import numpy as np

import rlgdemod
from rlgdemod import _core
from rlgdemod.design import design_filters
from rlgdemod.iqkf import MANOEUVRE_ACCEL, MAX_WEIGHT, design_iqkf, fir_acceleration
from rlgdemod.simulate import simulate

TUNE_AGILE = float(__import__('os').environ.get('TUNE_SIGMA', '20'))
SHOCK_ACCEL = 1.0
AGILE = dict(sigma=5.0, inflate=(30.0, 30.0, 20.0, 2.0), tol=1e-4, max_len=16384)
DITHER = ((3e-4, 0.02), (3e-3, 0.1), (0.01, 0.2), (0.03, 0.5))
QB = (3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1)


def run(z, taps, des, agile=True, split=None):
    pipe = _core.IQPipeline(taps, des)
    lib = pipe._lib
    dp = ctypes.POINTER(ctypes.c_double)
    fn = lib.rlgd_iqpipe_set_agility
    fn.restype = ctypes.c_int
    fn.argtypes = [ctypes.c_void_p, ctypes.c_int, dp, ctypes.c_int, dp, dp, ctypes.c_int,
                   ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    lib.rlgd_iqpipe_agile_samples.restype = ctypes.c_int64
    lib.rlgd_iqpipe_agile_samples.argtypes = [ctypes.c_void_p]
    n = des.num_states
    P = np.ascontiguousarray(0.5 * (des.P + des.P.T))
    q = np.ascontiguousarray(np.diag(des.Q))
    inf = np.zeros(n)
    inf[:des.body_order] = np.asarray(AGILE["inflate"][:des.body_order]) ** 2
    assert fn(pipe._state.ctypes.data, int(bool(agile)), P.ctypes.data_as(dp), n * n, q.ctypes.data_as(dp),
              inf.ctypes.data_as(dp), n, des.r, AGILE["sigma"] if agile is True else float(agile), AGILE["tol"], AGILE["max_len"]) == 0
    m = len(z)
    zl, fir, st = np.empty(m), np.empty(m), np.empty(m)
    z = np.ascontiguousarray(z, dtype=np.int64)
    k = split or 0
    pipe.process(z[:k], zl[:k], fir[:k], st[:k], None, None)
    before = int(lib.rlgd_iqpipe_agile_samples(pipe._state.ctypes.data))
    pipe.process(z[k:], zl[k:], fir[k:], st[k:], None, None)
    return zl, fir, st, int(lib.rlgd_iqpipe_agile_samples(pipe._state.ctypes.data)) - before


def accel_series(z, taps):
    """|FIR acceleration| per sample of z (pulses/sample^2), at the counts' index; 0 at the edges."""
    m, d = 40, (len(taps) - 1) // 2
    f = np.convolve((z - z[0]).astype(np.float64), taps, mode="valid")
    r = np.diff(f)
    a = np.abs(r[m:] - r[:-m]) / m
    out = np.zeros(len(z))
    off = d + m // 2
    out[off:off + len(a)] = a
    return out


def shock_mask(z, taps, pad=None):
    a = accel_series(z, taps)
    bad = a >= SHOCK_ACCEL
    pad = pad or (len(taps) + 40)
    if bad.any():
        k = np.convolve(bad.astype(float), np.ones(2 * pad + 1), mode="same") > 0
        return ~k
    return np.ones(len(z), bool)


def evaluate(rec, skip_s=2.0, agile=True, axis=0):
    fs = rec.fs
    counts = rec.counts if rec.counts.ndim == 1 else rec.counts[:, axis]
    truth = rec.truth if rec.truth.ndim == 1 else rec.truth[:, axis]
    out = rlgdemod.demodulate(rec.counts, fs=fs, counter_bits=rec.counter_bits, tune=False)
    sett = out.settings[axis]
    fd = sett["dither_hz"]
    coupled = [s["dither_hz"] for i, s in enumerate(out.settings) if i != axis]
    taps = design_filters(fs, dither_hz=fd).fir_taps if False else None
    from rlgdemod._autoconfig import filter_settings
    taps = design_filters(fs, **filter_settings(fs, fd)).fir_taps
    z = rlgdemod.simulate.unwrap_counts(counts, rec.counter_bits) if rec.counter_bits else counts
    z = np.asarray(z, dtype=np.int64)
    win = int(4 * fs)
    a0, _ = fir_acceleration(z[:win], taps)
    starts = [0]
    acc = accel_series(z, taps) * shock_mask(z, taps)
    a0 = float(acc[:win].max())
    where = int(np.argmax(acc))
    a_all = float(acc[where])
    if a_all >= MANOEUVRE_ACCEL and a_all > 1.5 * a0 and len(z) > win:
        starts.append(int(min(max(where - win // 2, 0), len(z) - win)))
    d = (len(taps) - 1) // 2
    s0 = int(0.5 * fs)
    k0 = int(skip_s * fs)
    rows = []
    for qb in QB:
        for qe, qp in DITHER:
            des = design_iqkf(fs, fd, coupled_hz=coupled, iq_q_body=qb, iq_q_envelope=qe,
                              iq_q_phasor=qp)
            fir_score, nll, frac = 0.0, -np.inf, 0.0
            for a in starts:
                w = z[a:a + win]
                zl, fir, st, ag = run(w, taps, des, TUNE_AGILE, split=s0)
                keep = shock_mask(w, taps)
                err = (zl[s0:len(w) - d] - fir[s0 + d:])[keep[s0:len(w) - d]]
                fir_score = max(fir_score, float(np.sqrt(np.mean(err * err)) + MAX_WEIGHT * np.max(np.abs(err))))
                e = ((st - zl) * des.innovation_var / des.r)[s0:][keep[s0:]]
                S = des.innovation_var
                nll = max(nll, float(np.mean(np.log(S) + e * e / S)))
                frac = max(frac, ag / (len(w) - s0))
            zl, _, _, _ = run(z, taps, des, agile)
            e = zl[k0:] - truth[k0:]
            rows.append(dict(qb=qb, qe=qe, qp=qp, fir=fir_score, nll=nll, frac=frac,
                             rms=float(np.sqrt(np.mean(e * e))), mx=float(np.max(np.abs(e)))))
    return rows


def pick(rows, rule):
    if rule == "fir":
        return min(rows, key=lambda r: r["fir"])
    if rule[0] == "up":
        f = min(rows, key=lambda r: r["fir"])
        same = [r for r in rows if (r["qe"], r["qp"]) == (f["qe"], f["qp"]) and r["qb"] >= f["qb"]]
        m = min(same, key=lambda r: r["nll"])
        return m if f["nll"] - m["nll"] > rule[1] else f
    kind, delta, fmax = rule
    ok = [r for r in rows if r["frac"] <= fmax] or rows
    nmin = min(r["nll"] for r in ok)
    ok = [r for r in ok if r["nll"] <= nmin + delta]
    return min(ok, key=lambda r: r["fir"])


CASES = [("static", {}), ("slow_tracking", {}), ("fast_tracking", {}), ("high_rate", {}),
         ("turntable", {}), ("radar_scan", {}), ("noise_mild", {}), ("noise_strong", {}),
         ("harmonics", {}), ("dither_drift", {}), ("far_dither", {}), ("three_axes", {}),
         ("static", {"dither_hz": 200.0}), ("static", {"dither_hz": 800.0}),
         ("fast_tracking", {"dither_hz": 250.0}), ("noise_strong", {"dither_hz": 700.0}),
         ("lock_in", {}), ("counter_wrap", {}),
         ("turntable", {"static_s": 4.5}),
         ("turntable", {"static_s": 4.5, "accel_deg_s2": 400.0,
                        "turntable_rates_deg_s": [90.0, -90.0, 90.0, -90.0, 90.0],
                        "turntable_step_s": 0.5}),
         ("radar_scan", {"noise_injection": 0.2}), ("radar_scan", {"noise_injection": 0.8}),
         ("shock", {"seconds": 10.0}), ("vibration", {}), ("vibration_band", {}),
         ("vibration", {"vibration_pulses": 30.0, "vibration_hz": [150.0]}),
         ("vibration", {"vibration_pulses": 30.0, "vibration_hz": [50.0]})]

RULES = ["fir", ("up", 0.02), ("up", 0.05), ("up", 0.1), ("up", 0.3)]

if __name__ == "__main__":
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    only = sys.argv[2].split(",") if len(sys.argv) > 2 else None
    for name, kw in CASES:
        if only and name not in only:
            continue
        kw = dict(kw)
        secs = kw.pop("seconds", 6.0)
        rec = simulate(name, seconds=secs, seed=seed, **kw)
        rows = evaluate(rec, skip_s=1.0 if name in ("shock", "vibration", "vibration_band") else 2.0)
        best = min(rows, key=lambda r: r["rms"])
        label = name + "".join(f" {k}={v}" for k, v in kw.items())
        cells = []
        for rule in RULES:
            r = pick(rows, rule)
            cells.append(f"{r['qb']:g},{r['qe']:g}: {r['rms']:.3f}/{r['mx']:.2f} f{r['frac']:.2f}")
        print(f"{label[:40]:40s} oracle {best['qb']:g},{best['qe']:g} {best['rms']:.3f}/{best['mx']:.2f} | " + " | ".join(cells), flush=True)
