"""Issue 10's targets swept over fault magnitudes, gyros and seeds the figures so far did not use.

    python bench/field_sweep.py [--seeds 20 21 ... 27] [--only read_errors shock vibration drops]
                                [--gyros default noise_strong ...] [--jobs 2] [--quick]
                                [--variants | --scenarios]

Each record is ``rlgdemod.sim.simulate("static", seconds, seed, **gyro, **motion_and_fault)`` (the
motion and the fault given as overrides, listed per line below) and is demodulated
as a user would: ``rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
t=rec.sample_numbers)``, nothing else configured (the default method, tuned on the record). The
error is ``zero_lag - rec.sensed()`` in pulses, zero lag, after the first second (the issue's
figure). ``sensed()`` is ``truth`` on every gyro but ``lock_in``, where it adds the lock-in error's
part below the dither: that part is in the counts, the gyro's error and not the demodulator's (on
``lock_in`` against ``truth`` itself, seed 30, 6 s: 0.26-0.84 RMS where it is 0.10-0.69 against
the sensed angle, the same as the ``noise_43`` gyro's 0.10-0.69 without lock-in).

One row a cell (a target line, a gyro, a fault magnitude); its figures are the worst over the seeds,
and ``FAIL`` names the seeds that miss. The lines and what each cell checks (issue 10, "What it must
reach"; slips are not here: ``bench/slip_table.py``):

* ``read_errors``: 4 single-sample read errors of the given size (sign drawn) on slow sine tracking,
  6 s: RMS <= 0.12 and max <= 1 on every sample after 1 s, the bad ones included; ``counted``: the
  guard rejected exactly the read errors' samples and called each a read error; ``clean rej``: the
  same record without the read errors has nothing rejected and no read error or jump (false finds);
* ``shock``: two shocks of the given peak rate with 5 ms edges (10 ms at the peak), 10 s, at rest
  or on a turn: RMS <= 0.3, max <= 6, and ``after``: the largest error from 20 ms after each
  shock's rate settled (its end) to the next shock or the record's end, <= 1; no read error or
  jump counted;
* ``vibration``: angular vibration (a tone of the given frequency and angle amplitude, or 50-150 Hz
  band noise) on fast sine tracking (5 deg at 1 Hz) or a 20 deg/s turn, 6 s: RMS <= 0.3, max <= 1,
  nothing rejected;
* ``drops``: 4 gaps of the given number of consecutive missing samples on the turntable, 6 s, the
  record's sample numbers passed as ``t``: max <= 1 from 10 ms after each gap (the 10 ms after
  each gap left out); ``after``: the largest error from 10 to 100 ms after each gap (the gap's
  own, shown, not judged); no read error or jump counted.

Gyros (``--gyros``): ``default`` (343 Hz, 500 pulses, no drive noise), ``noise_mild`` and
``noise_strong`` (drive noise injection 0.2 and 0.8), ``noise_43`` (0.43: the open firmware's
+-43 % drive of DOMAIN.md), ``dither_250hz`` and ``dither_560hz``,
``dither_1000p`` (dither amplitude in pulses); on request also ``dither_250p``, ``q_100``
(resonator Q), ``lock_in`` (lock-in 0.05 deg/s with 0.43 drive noise, the firmware-like
gyro) and ``dither_drift`` (the dither frequency drifting 3 Hz over the record). The default gyro
gets every magnitude; the others the line's hardest ones (``--all-magnitudes``: every one).
``clean`` is the same cell's record without its fault, worst over the seeds: where it misses the
target too, the miss is the estimator's on that gyro and motion, not the fault's (``FAIL max
(clean too)``; for ``after``, ``(clean max above it too)``: the clean record's largest error
anywhere after 1 s is above the 1 pulse ``after`` asks).
``--quick`` runs one seed, each line's hardest magnitudes, and (unless ``--gyros`` says) the
default and noise_strong gyros. ``--variants`` runs, in place of that grid, :data:`VARIANTS`:
the same lines and targets on records it leaves out (a
shock's hold, edges, rise and count, and other motions beneath it; other tones, tone sets and bands;
read errors and gaps beneath other motions and vibration), every one on each gyro asked for (the
default gyro unless ``--gyros`` says).

``--scenarios`` runs the simulator's named field scenarios themselves instead (``simulate(name,
seconds, seed, **gyro)``, their own motions and their own fault draws, so new seeds draw new
magnitudes and instants): ``read_errors`` (slow tracking), ``shock`` (at rest, 10 s),
``vibration`` and ``vibration_band`` (the vibration line), ``dropped_samples`` (the drops line,
on the turntable) and ``slips`` (on the turntable): the line ``slips``, max <= 1 from 5 ms after
each slip began (those 5 ms left out), no read error counted. Their clean records are the same
scenario with its fault turned off (``read_errors=0``, ``shocks=0``, ``vibration_pulses=0``,
``drops=0``, ``slips=0``). ``field`` (every fault at once) has no single target and is not here.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import rlgdemod
from rlgdemod.sim import simulate

GYROS = {
    "default": {},
    "noise_mild": {"noise_injection": 0.2},
    "noise_strong": {"noise_injection": 0.8},
    # the open firmware of ../shared/DOMAIN.md: drive pulse width +-43 % of nominal
    "noise_43": {"noise_injection": 0.43},
    "dither_250hz": {"dither_hz": 250.0},
    "dither_560hz": {"dither_hz": 560.0},
    "dither_250p": {"dither_pulses": 250.0},
    "dither_1000p": {"dither_pulses": 1000.0},
    "q_100": {"q_factor": 100.0},
    "lock_in": {"lockin_deg_s": 0.05, "noise_injection": 0.43},  # as the lock_in scenario
    # the dither frequency drifting 3 Hz over the record, as the dither_drift scenario
    "dither_drift": {"dither_drift_hz": 3.0},
}

#: the gyros swept unless --gyros says otherwise (the others on request)
DEFAULT_GYROS = ["default", "noise_mild", "noise_strong", "dither_250hz", "dither_560hz",
                 "dither_1000p"]

SLOW_TRACKING = {"motion": "sine", "amplitude_deg": 1.0, "freq_hz": 0.1}
FAST_TRACKING = {"motion": "sine", "amplitude_deg": 5.0, "freq_hz": 1.0}
TURN_20 = {"motion": "rate", "rate_deg_s": 20.0}
TURNTABLE = {"motion": "turntable", "static_s": 1.0, "turntable_step_s": 1.0,
             "turntable_rates_deg_s": [20.0, 50.0, -50.0, 100.0], "accel_deg_s2": 200.0}


def _shock(rate, background):
    return {"shocks": 2, "shock_rate_deg_s": rate, "shock_rise_ms": 5.0, "shock_hold_ms": 10.0,
            **background}


def _tone(hz, pulses):
    return {"vibration_pulses": pulses, "vibration_hz": [hz], **FAST_TRACKING}


#: line -> (seconds, [(magnitude label, hardest?, motion + fault overrides, the fault's keys)])
LINES = {
    "read_errors": (6.0, [
        (f"{m:g} pulses", m in (100.0, 10000.0),
         {"read_errors": 4, "read_error_pulses": [m, m], **SLOW_TRACKING})
        for m in (100.0, 300.0, 1000.0, 3000.0, 10000.0)]),
    "shock": (10.0, [
        (f"{r:+g} deg/s at rest", r == 200.0, _shock(r, {}))
        for r in (50.0, 100.0, 150.0, 200.0, -200.0)] + [
        ("+200 deg/s on 30 deg/s", True, _shock(200.0, {"motion": "rate", "rate_deg_s": 30.0})),
        ("-150 deg/s on tracking", False, _shock(-150.0, FAST_TRACKING))]),
    "vibration": (6.0, [
        (f"{p:g} p at {f:g} Hz", (f, p) == (150.0, 30.0), _tone(f, p))
        for f in (20.0, 50.0, 100.0, 150.0) for p in (10.0, 30.0)] + [
        ("30 p 60+140 Hz", False, {"vibration_pulses": 30.0, "vibration_hz": [60.0, 140.0],
                                   **FAST_TRACKING}),
        ("30 p 50-150 Hz band", True, {"vibration_pulses": 30.0,
                                       "vibration_band_hz": [50.0, 150.0], **TURN_20})]),
    "drops": (6.0, [
        (f"4 gaps of {n}", n == 20, {"drops": 4, "drop_length_samples": [n, n], **TURNTABLE})
        for n in (1, 5, 10, 20)]),
}

#: ``--variants``: the same lines and targets on records the grid above leaves out: a shock's hold,
#: edges, rise and count, and other motions beneath it; other tones, tone sets and bands; read
#: errors and gaps beneath other motions and vibration. Every cell on every gyro asked for (the
#: default gyro unless ``--gyros`` says).
VARIANTS = {
    "read_errors": (6.0, [
        ("10000 pulses on turntable", True,
         {"read_errors": 4, "read_error_pulses": [1e4, 1e4], **TURNTABLE}),
        ("100 pulses on fast tracking", True,
         {"read_errors": 4, "read_error_pulses": [100.0, 100.0], **FAST_TRACKING}),
        ("300 p in 30 p at 150 Hz", True,
         {"read_errors": 4, "read_error_pulses": [300.0, 300.0], **_tone(150.0, 30.0)})]),
    "shock": (10.0, [
        ("hold 0 ms", True, {**_shock(200.0, {}), "shock_hold_ms": 0.0}),
        ("hold 50 ms", True, {**_shock(200.0, {}), "shock_hold_ms": 50.0}),
        ("hold 200 ms", True, {**_shock(200.0, {}), "shock_hold_ms": 200.0}),
        ("ramp edges", True, {**_shock(200.0, {}), "shock_shape": "ramp"}),
        ("rise 10 ms", True, {**_shock(200.0, {}), "shock_rise_ms": 10.0}),
        ("3 shocks", True, {**_shock(200.0, {}), "shocks": 3}),
        ("on turntable", True, _shock(200.0, TURNTABLE)),
        ("on 10 p band vibration", True,
         _shock(200.0, {"vibration_pulses": 10.0, "vibration_band_hz": [50.0, 150.0], **TURN_20}))]),
    "vibration": (6.0, [
        *((f"30 p at {f:g} Hz", True, _tone(f, 30.0)) for f in (30.0, 70.0, 120.0, 200.0)),
        ("30 p 50+150 Hz", True, {**_tone(50.0, 30.0), "vibration_hz": [50.0, 150.0]}),
        ("20 p 40+90+140 Hz", True, {**_tone(40.0, 20.0), "vibration_hz": [40.0, 90.0, 140.0]}),
        ("60 p at 150 Hz", True, _tone(150.0, 60.0)),
        *((f"{p:g} p {lo:g}-{hi:g} Hz band", True,
           {"vibration_pulses": p, "vibration_band_hz": [lo, hi], **TURN_20})
          for p, lo, hi in ((10.0, 50.0, 150.0), (60.0, 50.0, 150.0), (30.0, 20.0, 150.0),
                            (30.0, 100.0, 150.0), (30.0, 50.0, 200.0))),
        ("30 p band on fast tracking", True,
         {"vibration_pulses": 30.0, "vibration_band_hz": [50.0, 150.0], **FAST_TRACKING}),
        ("30 p at 150 Hz on turntable", True, {**_tone(150.0, 30.0), **TURNTABLE}),
        ("10 p at 100 Hz on turntable", True, {**_tone(100.0, 10.0), **TURNTABLE})]),
    "drops": (6.0, [
        (f"4 gaps of 20 on {name}", True, {"drops": 4, "drop_length_samples": [20, 20], **motion})
        for name, motion in (("fast tracking", FAST_TRACKING), ("slow tracking", SLOW_TRACKING),
                             ("30 p at 150 Hz", _tone(150.0, 30.0)))]),
}

FAULT_KEYS = {"read_errors", "read_error_pulses", "shocks", "shock_rate_deg_s", "shock_rise_ms",
              "shock_hold_ms", "vibration_pulses", "vibration_hz", "vibration_band_hz", "drops",
              "drop_length_samples"}


def _guard(out) -> dict:
    return out.settings[0]["read_error_guard"]


def _demodulate(rec):
    return rlgdemod.demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits,
                               t=rec.sample_numbers)


def _numbers(rec) -> np.ndarray:
    return np.arange(len(rec)) if rec.sample_numbers is None else rec.sample_numbers


#: ``--scenarios``: each named field scenario's line, seconds and the overrides that turn its
#: fault off (its clean record)
SCENARIOS = {"read_errors": ("read_errors", 6.0, {"read_errors": 0}),
             "shock": ("shock", 10.0, {"shocks": 0}),
             "vibration": ("vibration", 6.0, {"vibration_pulses": 0.0}),
             "vibration_band": ("vibration", 6.0, {"vibration_pulses": 0.0}),
             "dropped_samples": ("drops", 6.0, {"drops": 0}),
             "slips": ("slips", 6.0, {"slips": 0})}


def _record(seconds: float, kw: dict, seed: int, clean: bool = False):
    """The record of a cell's overrides ``kw``: ``simulate("static", ...)``, or with
    ``kw["scenario"]`` that named scenario; ``clean``: without its fault."""
    kw = dict(kw)
    scenario = kw.pop("scenario", "static")
    if clean:
        kw = {k: v for k, v in kw.items() if k not in FAULT_KEYS}
        if scenario != "static":
            kw.update(SCENARIOS[scenario][2])
    return simulate(scenario, seconds=seconds, seed=seed, **kw)


def measure(line: str, seconds: float, kw: dict, seed: int) -> dict:
    """One record's figures for its line (see the module docstring)."""
    rec = _record(seconds, kw, seed)
    out = _demodulate(rec)
    e = out.zero_lag - rec.sensed()  # truth, plus the lock-in error below the dither
    numbers = _numbers(rec)
    keep = numbers >= int(rec.fs)
    g = _guard(out)
    p = rec.params
    fig = {"false": g["read_errors"] + g["jumps"]}
    if line == "read_errors":
        fig["counted"] = (np.array_equal(np.flatnonzero(out.rejected), p["read_error_samples"])
                          and g["read_errors"] == len(p["read_error_samples"]))
        fig["false"] = 0
    elif line == "vibration":
        fig["false"] = int(sum(out.n_rejected))
    elif line == "shock":
        settle = [int(round((t + (2 * p["shock_rise_ms"] + p["shock_hold_ms"]) / 1e3 + 0.020)
                            * rec.fs)) for t in p["shock_at_s"]]
        ends = [int(round(t * rec.fs)) for t in p["shock_at_s"][1:]] + [len(rec)]
        fig["after"] = max(float(np.abs(e[a:b]).max()) for a, b in zip(settle, ends))
    elif line == "drops":
        near = np.zeros(len(rec), dtype=bool)
        for k, length in zip(p["drop_samples"], p["drop_lengths"]):
            end = k + length + int(0.010 * rec.fs)
            keep &= ~((numbers >= k) & (numbers < end))
            near |= (numbers >= end) & (numbers < end + int(0.090 * rec.fs))
        fig["after"] = float(np.abs(e[near]).max())
    elif line == "slips":
        for k in p["slip_samples"]:
            keep &= ~((numbers >= k) & (numbers < k + int(0.005 * rec.fs)))
        fig["false"] = g["read_errors"]  # a slip stays: following it is a jump, not a read error
    fig["rms"] = float(np.sqrt(np.mean(e[keep] ** 2)))
    fig["max"] = float(np.abs(e[keep]).max())
    return fig


def measure_clean(line: str, seconds: float, kw: dict, seed: int) -> dict:
    """The same record without its fault: its figures, and what the guard found on it."""
    rec = _record(seconds, kw, seed, clean=True)
    out = _demodulate(rec)
    e = (out.zero_lag - rec.sensed())[int(rec.fs):]
    g = _guard(out)
    return {"rms": float(np.sqrt(np.mean(e * e))), "max": float(np.abs(e).max()),
            "false": int(sum(out.n_rejected)) + g["read_errors"] + g["jumps"]}


TARGETS = {"read_errors": {"rms": 0.12, "max": 1.0},
           "shock": {"rms": 0.3, "max": 6.0, "after": 1.0},
           "vibration": {"rms": 0.3, "max": 1.0}, "drops": {"max": 1.0}, "slips": {"max": 1.0}}


def misses(line: str, fig: dict) -> list[str]:
    """What of its line's target a record's figures miss."""
    bad = [k for k, limit in TARGETS[line].items() if fig[k] > limit]
    if line == "read_errors" and not fig["counted"]:
        bad.append("counted")
    if fig["false"]:
        bad.append("false finds")
    return bad


class _Done:
    """A figure computed at once (no worker processes), with a future's ``result()``."""

    def __init__(self, value):
        self.value = value

    def result(self):
        return self.value


def _clean_key(seconds: float, kw: dict, seed: int) -> tuple:
    return seconds, seed, repr(sorted((k, v) for k, v in kw.items() if k not in FAULT_KEYS))


def _job(args):
    kind, line, seconds, kw, seed = args
    return (measure if kind == "fault" else measure_clean)(line, seconds, kw, seed)


def cells(args):
    """(line, gyro, magnitude label, seconds, overrides) of every cell asked for."""
    if args.scenarios:
        for name, (line, seconds, _) in SCENARIOS.items():
            if line in args.only:
                for gyro in args.gyros:
                    yield line, gyro, name, seconds, {"scenario": name, **GYROS[gyro]}
        return
    for line in args.only:
        seconds, mags = (VARIANTS if args.variants else LINES)[line]
        for gyro in args.gyros:
            for label, hardest, kw in mags:
                if gyro == "default" or hardest or args.all_magnitudes:
                    if args.quick and not hardest:
                        continue
                    yield line, gyro, label, seconds, {**GYROS[gyro], **kw}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=list(range(20, 28)))
    ap.add_argument("--only", nargs="+", choices=[*LINES, "slips"],
                    help="these lines (default: all; slips only with --scenarios)")
    ap.add_argument("--gyros", nargs="+", choices=list(GYROS))
    ap.add_argument("--all-magnitudes", action="store_true",
                    help="every magnitude on every gyro, not only the hardest")
    ap.add_argument("--quick", action="store_true",
                    help="seed 20, the default and noise_strong gyros, the hardest magnitudes")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes")
    ap.add_argument("--variants", action="store_true",
                    help="the lines' variant records (VARIANTS) instead of the grid, every one on "
                         "each gyro (default: the default gyro)")
    ap.add_argument("--scenarios", action="store_true",
                    help="the simulator's named field scenarios, their own motions and fault "
                         "draws, on each gyro (default: the default gyro)")
    args = ap.parse_args()
    if args.variants and args.scenarios:
        ap.error("--variants and --scenarios are two different sets of records: give one")
    if args.only is None:
        args.only = [*LINES, "slips"] if args.scenarios else list(LINES)
    elif "slips" in args.only and not args.scenarios:
        ap.error("the slips line is --scenarios' only (the grid's slips: bench/slip_table.py)")
    if args.gyros is None:
        args.gyros = (["default"] if args.variants or args.scenarios else
                      ["default", "noise_strong"] if args.quick else DEFAULT_GYROS)
    if args.quick:
        args.seeds = args.seeds[:1]
    grid = list(cells(args))
    pool = ProcessPoolExecutor(args.jobs) if args.jobs > 1 else None

    def submit(job):
        if pool is None:
            return _Done(_job(job))
        return pool.submit(_job, job)

    # every record submitted in the table's order, so that each row prints as soon as it is done;
    # the clean records: one for each motion, gyro and seed, however many cells share it
    futures, clean_of = [], {}
    for line, _, _, s, kw in grid:
        futures.append([submit(("fault", line, s, kw, seed)) for seed in args.seeds])
        for seed in args.seeds:
            key = _clean_key(s, kw, seed)
            if key not in clean_of:
                clean_of[key] = submit(("clean", line, s, kw, seed))

    print(f"seeds {' '.join(map(str, args.seeds))}; demodulate(counts, fs, counter_bits, t) with "
          f"nothing configured; zero_lag - sensed angle (truth; with lock-in, plus its part "
          f"below the dither) after 1 s, pulses; worst over the seeds")
    print(f"{'line':<12} {'gyro':<13} {'magnitude':<24} {'RMS':>6} {'max':>6} {'after':>6} "
          f"{'counted':>8} {'false':>5}  {'clean RMS/max/false':>20}  result", flush=True)
    n_fail = 0
    for (line, gyro, label, s, kw), cell in zip(grid, futures):
        rows = [f.result() for f in cell]
        base = [clean_of[_clean_key(s, kw, seed)].result() for seed in args.seeds]
        worst = {k: max(r[k] for r in rows) for k in ("rms", "max", "false")}
        after = (f"{max(r['after'] for r in rows):6.2f}" if line in ("shock", "drops")
                 else f"{'':>6}")
        counted = (f"{sum(r['counted'] for r in rows)}/{len(rows)}" if line == "read_errors"
                   else "")
        failing = {}
        for seed, r, c in zip(args.seeds, rows, base):
            for what in misses(line, r):
                # the same record without the fault misses it too: the estimator's, not the fault's
                # (for "after": the clean record's max, anywhere after 1 s, is above the limit)
                tag = ""
                if what in ("rms", "max") and c[what] > TARGETS[line][what]:
                    tag = " (clean too)"
                elif what == "after" and c["max"] > TARGETS[line]["after"]:
                    tag = " (clean max above it too)"
                failing.setdefault(what + tag, []).append(seed)
        for seed, r in zip(args.seeds, base):
            if r["false"] and line in ("read_errors", "vibration"):
                failing.setdefault("clean false finds", []).append(seed)
        n_fail += bool(failing)
        verdict = ("pass" if not failing else "FAIL " + "; ".join(
            f"{what} (seeds {' '.join(map(str, seeds))})" for what, seeds in failing.items()))
        cb = (f"{max(r['rms'] for r in base):.3f}/{max(r['max'] for r in base):.2f}/"
              f"{max(r['false'] for r in base)}")
        print(f"{line:<12} {gyro:<13} {label:<24} {worst['rms']:6.3f} {worst['max']:6.2f} {after} "
              f"{counted:>8} {worst['false']:>5}  {cb:>20}  {verdict}", flush=True)
    if pool is not None:
        pool.shutdown()
    print(f"{len(grid)} cells x {len(args.seeds)} seeds: {len(grid) - n_fail} pass, {n_fail} fail")


if __name__ == "__main__":
    main()
