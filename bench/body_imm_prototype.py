"""Turntable steps at zero latency: a two-model IMM of the body on the stripped counts, a NumPy
prototype (issue 10).

    python bench/body_imm_prototype.py [--seeds 72 73 74] [--records turntable radar rest fast]
                                       [--gyros default noise_43]

On a turntable (``bench/field_sweep.py``'s: 200 deg/s^2 steps of the acceleration, every one
instant) tuning picks a loose body (``q_b = 1e-3``), and the error is 0.20 pulse RMS everywhere,
at rest between the steps as much as on them, where a record at rest gives 0.10-0.11: one body
for the whole record pays for the steps on every sample. The read-error, slip and gap records of
the accuracy table are turntables, so this is the RMS that misses issue 10's 0.12 there. A quiet
body with today's agility (``iq_q_body = 3e-6``, the stiff dither model, ``iq_agile_sigma`` 5 to
3) gives 0.123-0.136 RMS but 2.0-2.4 pulses max: a step of 0.1 pulse/sample^2 stands out of the
quantisation only after some 6-9 samples, by when the quiet body is 1.2-2 pulses behind.

This prototype asks what switching between the two bodies would give, before anyone builds it.
It keeps today's estimator for the dither (``rlgdemod.demodulate``, nothing configured) and runs
an interacting-multiple-model filter (two Kalman filters of the body alone, order 4, mixed each
sample by their innovations' likelihoods and a Markov switching matrix) on its ``stripped`` output
(counts minus the dither estimate, quantisation ``r = 1/12``):

* ``today``: ``zero_lag`` of ``rlgdemod.demodulate`` with nothing configured;
* ``imm jerk``: a quiet body (white jerk rate ``3e-6``) and a loose one (``1e-3``, tuning's);
* ``imm accel``: the quiet body and one whose acceleration itself random-walks
  (``--accel-sigma`` pulse/sample^2 a sample): the turntable's steps are jumps of acceleration;

each with switching probabilities ``--switch`` (quiet to loose, loose to quiet, per sample).
Prints RMS / max of ``output - sensed angle`` after 1 s, pulses, per record, gyro and seed.
A plain Python loop: about 3 s per 6 s record and model pair.

``--table`` asks instead what the IMM would do to issue 10's rule for the accuracy table (no figure
more than 5 % worse than the baseline's, ``1e753dd`` by default, built in a temporary worktree as
``bench/bench_default_cost.py`` does): on the table's rows that tuning gives a manoeuvre body (the
turntable and radar-scan rows, 6 s, ``--seeds``, default 1-3, error after 2 s against ``truth``,
as ``bench/accuracy_table.py`` measures), the baseline's default, today's default and ``imm
accel`` in its place (where tuning picked ``q_b >= MANOEUVRE_TIE_BODY``, as a built one would
be used), then every IMM figure more than 5 % worse than the baseline's. Every tree gets the same
counts (this tree's simulator).

    python bench/body_imm_prototype.py --table --switch 1e-2 3e-3 --accel-sigma 0.1
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bench_default_cost as cost  # noqa: E402  (the baseline options)
import field_sweep as fsw  # noqa: E402  (the sweep's gyros and motions)

import rlgdemod  # noqa: E402
from rlgdemod.sim import simulate  # noqa: E402

RECORDS = {"turntable": fsw.TURNTABLE, "rest": {}, "fast": fsw.FAST_TRACKING,
           "radar": "radar_scan"}


def body_f(order: int = 4) -> np.ndarray:
    """The body's transition: angle, rate, acceleration, jerk (a Taylor step of one sample)."""
    f = np.zeros((order, order))
    for i in range(order):
        for j in range(i, order):
            f[i, j] = 1.0 / math.factorial(j - i)
    return f


def imm(y: np.ndarray, q_diag: list[np.ndarray], switch: np.ndarray, r: float = 1.0 / 12.0):
    """The IMM's angle estimate (zero lag) of ``y`` for bodies with process noise ``q_diag``
    (per model, the diagonal) and Markov matrix ``switch`` (row: from); and the loose model's
    probability per sample."""
    f = body_f()
    m = len(q_diag)
    x = [np.array([y[0], 0.0, 0.0, 0.0]) for _ in range(m)]
    p = [np.diag([1.0, 1e-2, 1e-4, 1e-6]) for _ in range(m)]
    mu = np.full(m, 1.0 / m)
    out, loose = np.empty(len(y)), np.empty(len(y))
    for k in range(len(y)):
        c = switch.T @ mu                              # predicted model probabilities
        w = switch * mu[:, None] / c[None, :]          # w[i, j]: P(was i | is j)
        log_l = np.empty(m)
        x_mix = [sum(w[i, j] * x[i] for i in range(m)) for j in range(m)]  # mixing first
        p_mix = [sum(w[i, j] * (p[i] + np.outer(x[i] - x_mix[j], x[i] - x_mix[j]))
                     for i in range(m)) for j in range(m)]
        for j in range(m):                             # then each model's filter
            xp = f @ x_mix[j]
            pp = f @ p_mix[j] @ f.T + np.diag(q_diag[j])
            s = pp[0, 0] + r
            e = y[k] - xp[0]
            gain = pp[:, 0] / s
            x[j] = xp + gain * e
            p[j] = pp - np.outer(gain, pp[0, :])
            log_l[j] = -0.5 * e * e / s - 0.5 * math.log(s)
        mu = c * np.exp(log_l - log_l.max())
        mu /= mu.sum()
        out[k] = sum(mu[j] * x[j][0] for j in range(m))
        loose[k] = mu[-1]
    return out, loose


def record(name: str, gyro: str, seed: int):
    what = RECORDS[name]
    if isinstance(what, str):
        return simulate(what, seconds=6.0, seed=seed, **fsw.GYROS[gyro])
    return simulate("static", seconds=6.0, seed=seed, **what, **fsw.GYROS[gyro])


#: the baseline tree's default on the counts of ``sys.argv[1]`` (npz); its zero_lag to ``argv[2]``
BASELINE_RUN = """
import sys
import numpy as np
import rlgdemod
d = np.load(sys.argv[1])
out = rlgdemod.demodulate(d["counts"], fs=float(d["fs"]), counter_bits=int(d["bits"]))
np.save(sys.argv[2], out.zero_lag)
"""


def table(args, ap, models: list[np.ndarray], switch: np.ndarray) -> int:
    """The ``--table`` comparison (module docstring)."""
    import subprocess
    import tempfile

    import accuracy_table

    from rlgdemod.methods.kalman_iq_tuning import MANOEUVRE_TIE_BODY

    def error(z, rec) -> tuple[float, float]:
        e = (z - rec.truth)[int(2.0 * rec.fs):]
        return math.sqrt(float(np.mean(e * e))), float(np.max(np.abs(e)))

    rows = [(n, kw) for n, kw in accuracy_table.CASES if n in (args.only or
                                                             ("turntable", "radar_scan"))]
    worse, imm_rms, base_rms = [], [], []
    with cost.baseline(args, ap) as (tree, core, label), tempfile.TemporaryDirectory() as tmp:
        env = cost.tree_env(Path(tree) / "src", Path(core))
        print(f"error after 2 s against truth, pulses (RMS / max); baseline {label}; imm accel: "
              f"switching {switch[0, 1]:g} / {switch[1, 0]:g}, walk {args.accel_sigma:g}")
        for name, kw in rows:
            for seed in args.seeds:
                rec = simulate(name, seconds=6.0, seed=seed, **kw)
                np.savez(f"{tmp}/rec.npz", counts=rec.counts, fs=rec.fs, bits=rec.counter_bits)
                subprocess.run([sys.executable, "-c", BASELINE_RUN, f"{tmp}/rec.npz",
                                f"{tmp}/base.npy"], env=env, check=True)
                base = error(np.load(f"{tmp}/base.npy"), rec)
                out = rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
                q_b = out.settings[0]["iq_q_body"]
                today = error(out.zero_lag, rec)
                mixed = (error(imm(out.stripped, models, switch)[0], rec)
                         if q_b >= MANOEUVRE_TIE_BODY else today)
                row = f"{name} {kw}" if kw else name
                print(f"{row[:60]:60} {seed}  q_b {q_b:<7g} baseline {base[0]:.3f} / "
                      f"{base[1]:.2f}  today {today[0]:.3f} / {today[1]:.2f}  imm {mixed[0]:.3f} / "
                      f"{mixed[1]:.2f}", flush=True)
                imm_rms.append(mixed[0])
                base_rms.append(base[0])
                for what, i in (("RMS", 0), ("max", 1)):
                    if mixed[i] > 1.05 * base[i]:
                        worse.append(f"{row} seed {seed}: {what} {base[i]:.3f} -> {mixed[i]:.3f} "
                                     f"({100.0 * (mixed[i] / base[i] - 1.0):+.0f} %)")
    print(f"imm accel: mean RMS {np.mean(imm_rms):.3f} against the baseline's "
          f"{np.mean(base_rms):.3f}; {len(worse)} of {2 * len(imm_rms)} figures more than 5 % "
          f"worse than the baseline's" + "".join(f"\n  {w}" for w in worse))
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+",
                    help="default 72 73 74; with --table 1 2 3")
    ap.add_argument("--records", nargs="+", default=["turntable", "radar", "rest", "fast"],
                    choices=sorted(RECORDS))
    ap.add_argument("--gyros", nargs="+", default=["default"], choices=sorted(fsw.GYROS))
    ap.add_argument("--accel-sigma", type=float, default=0.05,
                    help="the loose model's acceleration walk, pulse/sample^2 a sample")
    ap.add_argument("--switch", type=float, nargs=2, default=[3e-3, 1e-3],
                    metavar=("QUIET_TO_LOOSE", "LOOSE_TO_QUIET"))
    ap.add_argument("--table", action="store_true",
                    help="the accuracy table's manoeuvre rows against a baseline commit")
    ap.add_argument("--only", nargs="+", choices=["turntable", "radar_scan"],
                    help="with --table: these scenarios' rows only")
    cost.add_baseline_arguments(ap)
    args = ap.parse_args(argv)
    if args.seeds is None:
        args.seeds = [1, 2, 3] if args.table else [72, 73, 74]
    a, b = args.switch
    switch = np.array([[1.0 - a, a], [b, 1.0 - b]])
    quiet = np.array([0.0, 0.0, 0.0, 3e-6 ** 2])
    models = {"imm jerk": [quiet, np.array([0.0, 0.0, 0.0, 1e-3 ** 2])],
              "imm accel": [quiet, np.array([0.0, 0.0, args.accel_sigma ** 2, 0.0])]}
    if args.table:
        return table(args, ap, models["imm accel"], switch)
    print(f"zero_lag - sensed angle after 1 s, pulses (RMS / max); switching {a:g} / {b:g} a "
          f"sample, the accel model's walk {args.accel_sigma:g} pulse/sample^2")
    for name in args.records:
        for gyro in args.gyros:
            for seed in args.seeds:
                rec = record(name, gyro, seed)
                out = rlgdemod.demodulate(rec.counts, fs=rec.fs)
                truth = rec.sensed()
                k0 = int(rec.fs)
                figs = {"today": out.zero_lag}
                for label, q in models.items():
                    figs[label], _ = imm(out.stripped, q, switch)
                cells = []
                for label, z in figs.items():
                    e = (z - truth)[k0:]
                    cells.append(f"{label} {math.sqrt(float(np.mean(e * e))):.3f} / "
                                 f"{float(np.max(np.abs(e))):.2f}")
                print(f"{name:9} {gyro:8} {seed:3}  q_b {out.settings[0]['iq_q_body']:<7g} "
                      + "   ".join(cells), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
