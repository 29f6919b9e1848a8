"""What limits kalman-iq on the field sweep's turntable under drive noise injection (issue 10).

    python bench/turntable_drive_noise.py [--seeds 20 ... 27] [--noise 0.43]

The record is ``bench/field_sweep.py``'s ``drops`` line without its gaps: ``TURNTABLE`` (1 s at
rest, then 1 s steps through 20, 50, -50, 100 deg/s, ramped at 200 deg/s^2: 0.097 pulse/sample^2
at 4 kHz), 6 s, on the ``noise_43`` gyro (drive ``1 + 0.43 U(-1, 1)``, each level held 50-90 ms).
Errors are ``zero_lag - truth`` after 1 s, pulses, per seed. Printed:

1. ``demodulate()`` as a user calls it (the tuned pick, agility episodes) and where its max is:
   samples after the nearest acceleration step (a turntable knot) and after the nearest drive jump;
2. the same pick with a steady drive (``noise_injection=0``) and at rest under the drive noise:
   the two parts of the error apart;
3. a filter told the instants (not the sizes) of the acceleration steps and of the drive jumps: the
   full Kalman filter of a stiff design (``q_b = 3e-6``, ``q_e = 3e-4``, ``q_p = 0.02``) whose
   covariance gets (0.15 pulse/sample^2)^2 on the acceleration at each step and (0.3
   pulse/sample)^2 on both envelope-rate states at each jump, ``delay`` samples after the
   event: what a detector that fires that late could give at best in this model.

The drive level is the simulator's (``rlgdemod.sim.gyro._DriveNoise`` replayed with the record's
seed: axis 0, the default hold times).
"""

from __future__ import annotations

import argparse

import numpy as np

import rlgdemod
from rlgdemod.methods import kalman_iq
from rlgdemod.sim import simulate
from rlgdemod.sim.gyro import _DriveNoise
from rlgdemod.sim.motion import turntable_knots

from field_sweep import TURNTABLE

SECONDS = 6.0
STIFF = {"iq_q_body": 3e-6, "iq_q_envelope": 3e-4, "iq_q_phasor": 0.02}
ACCEL_STEP_SD = 0.15     # pulse/sample^2: the 200 deg/s^2 step is 0.097
DRIVE_JUMP_SD = 0.3      # pulse/sample: a 0.43 jump of a 500-pulse, Q 200 resonator is ~0.29


def record(seed: int, noise: float, motion: dict):
    return simulate("static", seconds=SECONDS, seed=seed, noise_injection=noise, **motion)


def errors(rec, out_zero_lag) -> np.ndarray:
    return (out_zero_lag - rec.truth)[int(rec.fs):]


def accel_steps(fs: float) -> np.ndarray:
    """The samples where the turntable's acceleration steps (its knots after the first)."""
    t, _ = turntable_knots(TURNTABLE["static_s"], TURNTABLE["turntable_rates_deg_s"],
                           TURNTABLE["turntable_step_s"], TURNTABLE["accel_deg_s2"])
    return np.round(np.array(t[1:]) * fs).astype(int)


def drive_jumps(seed: int, noise: float, n: int, fs: float) -> np.ndarray:
    """The samples whose drive level differs from the one before (the simulator's own draw)."""
    if noise <= 0:
        return np.empty(0, dtype=int)
    level = _DriveNoise(seed, 0, noise, [0.05, 0.09])(np.arange(n) / fs)
    return np.flatnonzero(np.diff(level)) + 1


def nearest_before(events: np.ndarray, k: int):
    before = events[events <= k]
    return int(k - before.max()) if before.size else None


def told_filter(rec, design, steps, jumps, delay: int) -> np.ndarray:
    """The full Kalman filter of ``design``, its covariance opened ``delay`` samples after each
    acceleration step (the acceleration state) and each drive jump (the envelope rate)."""
    nb = design.body_order
    F, H, Q, r, C = design.F, design.H, design.Q, design.r, design.output_row
    z = np.asarray(rec.counts, dtype=np.int64)
    zr = (z - z[0]).astype(np.float64)
    open_accel = np.zeros(len(F))
    open_accel[2] = ACCEL_STEP_SD ** 2
    open_drive = np.zeros(len(F))
    open_drive[nb + 2:nb + 4] = DRIVE_JUMP_SD ** 2
    at_step, at_jump = set((steps + delay).tolist()), set((jumps + delay).tolist())
    x, P = np.zeros(len(F)), design.P.copy()
    zero_lag = np.empty(len(z))
    for k in range(len(z)):
        x = F @ x
        P = F @ P @ F.T + Q
        if k in at_step:
            P = P + np.diag(open_accel)
        if k in at_jump:
            P = P + np.diag(open_drive)
        ph = P @ H
        s = float(H @ ph + r)
        gain = ph / s
        x = x + gain * (zr[k] - H @ x)
        P = P - np.outer(gain, ph)
        P = 0.5 * (P + P.T)
        zero_lag[k] = C @ x
    return zero_lag + z[0]   # the counter's origin back (the truth is absolute)


def _fig(e: np.ndarray) -> str:
    return f"{np.sqrt(np.mean(e * e)):.3f} / {np.abs(e).max():.2f}"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(20, 28)))
    ap.add_argument("--noise", type=float, default=0.43)
    args = ap.parse_args(argv)
    stiff = kalman_iq.design_iqkf(4000.0, 343.0, iq_agile=False, **STIFF)
    print("seed | demodulate(): pick (q_b, q_e, q_p), episodes, RMS / max, max at step+, jump+ | "
          "that pick, steady drive | at rest | told steps and jumps, RMS / max, late by 0, 2, 4")
    for seed in args.seeds:
        rec = record(seed, args.noise, TURNTABLE)
        out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
        st = out.settings[0]
        pick = {k: st["tuning"]["chosen"][k] for k in ("iq_q_body", "iq_q_envelope",
                                                        "iq_q_phasor")}
        e = errors(rec, out.zero_lag)
        k_max = int(np.abs(e).argmax()) + int(rec.fs)
        steps = accel_steps(rec.fs)
        jumps = drive_jumps(seed, args.noise, len(rec), rec.fs)
        parts = []
        for noise, motion in ((0.0, TURNTABLE), (args.noise, {})):
            other = record(seed, noise, motion)
            o = rlgdemod.demodulate(other.counts, fs=other.fs, counter_bits=other.counter_bits,
                                    **pick)
            parts.append(_fig(errors(other, o.zero_lag)))
        told = [_fig(errors(rec, told_filter(rec, stiff, steps, jumps, d))) for d in (0, 2, 4)]
        print(f"{seed} | {tuple(pick.values())}, {st.get('agile_episodes', 0)}, {_fig(e)}, "
              f"{nearest_before(steps, k_max)}, {nearest_before(jumps, k_max)} | {parts[0]} | "
              f"{parts[1]} | {', '.join(told)}", flush=True)


if __name__ == "__main__":
    main()
