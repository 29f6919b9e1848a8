"""``rlgdemod demo``: the main job on a built-in example, with the paper's figures of merit.

A simulated turntable record (the seed paper's experiment: a 90-type gyro at rest, then turning) is
demodulated with zero latency by the default method (``kalman-iq``) and by the seed paper's method as
published (``kalman-paper``), and both are judged against the time-aligned FIR (the paper's
yardstick) and against the simulator's truth.

Examples
--------
>>> from rlgdemod.cli.demo import demo_metrics
>>> m = demo_metrics(seconds=3.0, seed=0)
>>> m["kalman-paper"]["fir_delay_samples"], m["kalman-iq"]["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 0.5
(40, True)
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from rlgdemod.api import DEFAULT_METHOD, demodulate
from rlgdemod.design.autoconfig import filter_settings
from rlgdemod.design.filters import design_filters
from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import MIN_EVAL_SAMPLES, default_settle_s, evaluate
from rlgdemod.report.html import write_compare_report, write_report
from rlgdemod.sim.simulator import list_scenarios, simulate, unwrap_counts

SCENARIO = "turntable"
METHODS = (DEFAULT_METHOD, "kalman-paper")

#: The seed paper's published figures (section 3), pulses, by row of the table.
PAPER = {"strip_std": "< 1", "strip_max": "~ 1", "inc_max": "< 2", "zl_std": "< 1"}


def _check_length(rec, seconds: float) -> None:
    """The figures of merit need the settling span, twice the FIR's delay and a few samples more
    (:func:`rlgdemod.metrics.evaluation.evaluate`); a shorter demo record is refused before any work, with
    the shortest ``--seconds`` that works (the demo has no settling option to shorten)."""
    fs = rec.fs
    # the FIR the demodulator designs for the record's dither (it finds the same frequency)
    delay = design_filters(fs, **filter_settings(fs, float(rec.params["dither_hz"]))).delay_samples
    settle = math.ceil(default_settle_s(fs, delay) * fs - 1e-9)
    need = settle + 2 * delay + MIN_EVAL_SAMPLES
    if len(rec) < need:
        shortest = math.ceil(need / fs * 100) / 100
        raise InputError(f"a {seconds:g} s demo record ({len(rec)} samples at {fs:g} Hz) is too "
                         f"short for the figures of merit, which need {need} samples (settling "
                         f"{settle} + 2 x FIR delay {delay} + {MIN_EVAL_SAMPLES}): give --seconds "
                         f"{shortest:g} or more")


def _demo_run(seconds: float, seed: int):
    rec = simulate(SCENARIO, seconds=seconds, seed=seed)
    _check_length(rec, seconds)
    counts = unwrap_counts(rec.counts, rec.counter_bits)
    outs, metrics = {}, {}
    for method in METHODS:
        outs[method] = demodulate(counts, fs=rec.fs, method=method)
        metrics[method] = evaluate(outs[method], rec.truth, fs=rec.fs, counts=counts,
                                   pulse_arcsec=rec.params["pulse_arcsec"])
    return rec, counts, outs, metrics


def demo_metrics(seconds: float = 6.0, seed: int = 0) -> dict:
    """The demo's metrics per method (see :func:`rlgdemod.metrics.evaluation.evaluate`)."""
    return _demo_run(seconds, seed)[3]


def format_paper_table(metrics: dict, pulse_arcsec: float) -> str:
    """The seed paper's figures of merit, measured for each method, beside the paper's values."""
    rows = [
        ("stripping error vs time-aligned FIR, std", "vs_fir", "strip_err_std_pulses", "strip_std"),
        ("stripping error vs time-aligned FIR, max |e|", "vs_fir", "strip_err_max_abs_pulses",
         "strip_max"),
        ("10 ms increment error, std", "vs_fir", "increment_err_std_pulses", None),
        ("10 ms increment error, max |e|", "vs_fir", "increment_err_max_abs_pulses", "inc_max"),
        ("zero-latency output vs time-aligned FIR, std", "vs_fir", "zero_lag_err_std_pulses",
         "zl_std"),
        ("zero-latency error vs truth, RMS", "vs_truth", "zero_lag_err_rms_pulses", None),
        ("zero-latency error vs truth, max |e|", "vs_truth", "zero_lag_err_max_abs_pulses", None),
        ("FIR alone vs truth (it is late), max |e|", "vs_truth", "fir_err_max_abs_pulses", None),
    ]
    names = list(metrics)
    head = f"{'figure of merit':<46}" + "".join(f" {n + ' (pulses, arcsec)':>26}" for n in names)
    lines = [head + f"  {'paper':>6}", "-" * (len(head) + 8)]
    for label, group, key, paper in rows:
        cells = ""
        for n in names:
            v = metrics[n]["axes"][0][group][key]
            cells += f" {v:>15.3f} {v * pulse_arcsec:>10.3f}"
        lines.append(f"{label:<46}{cells}  {PAPER.get(paper, ''):>6}")
    lines.append("-" * (len(head) + 8))
    first = metrics[names[0]]
    lines.append(f"FIR delay: {first['fir_delay_samples']} samples = {first['fir_delay_ms']:g} ms "
                 f"(the FIR alone lags by that; both methods have zero lag)")
    for n in names:
        t = metrics[n]["axes"][0]["vs_truth"]
        if t.get("zero_lag_lag_samples") is not None:
            lines.append(f"lag found by alignment with truth, {n}: {t['zero_lag_lag_samples']:+.2f} "
                         f"samples (FIR {t['fir_lag_samples']:+.2f})")
    return "\n".join(lines)


def run_demo(seconds: float = 6.0, seed: int = 0, report_dir=None) -> int:
    """Print the demo and write its HTML report to ``report_dir`` (None: no report).

    Without matplotlib the report is skipped with a note (the table needs nothing more).
    Returns an exit code.
    """
    rec, counts, outs, metrics = _demo_run(seconds, seed)
    pa = rec.params["pulse_arcsec"]
    main = outs[DEFAULT_METHOD]
    auto = main.settings[0].get("autoconfig", {})
    print(f"rlgdemod demo: simulated '{SCENARIO}' record ({list_scenarios()[SCENARIO]}),")
    print(f"  {seconds:g} s at {rec.fs:g} Hz, seed {seed}, {pa} arcsec/pulse, dither "
          f"{rec.params['dither_hz']:g} Hz, +-{rec.params['dither_pulses']:g} pulses")
    print(f"  configured from the record: dither found at {auto.get('dither_hz_found', float('nan')):.2f} Hz; "
          f"{DEFAULT_METHOD} tuned on its first {main.settings[0].get('tuning', {}).get('samples', 0)} "
          f"samples")
    print(f"  {DEFAULT_METHOD}: resonator-IQ Kalman estimator (the default); kalman-paper: the seed "
          f"paper's FIR + Kalman stripper over the FIR's last {main.delay} samples")
    print()
    print(format_paper_table(metrics, pa))
    if report_dir is not None:
        try:
            import matplotlib
        except ImportError:
            print('\n(the HTML report needs matplotlib: pip install "rlgdemod[plot]")')
            return 0
        matplotlib.use("Agg")  # the command chooses the backend
        print()
        for method in METHODS:  # the paper's figures for each method, then the two overlaid
            path = write_report(Path(report_dir) / method, counts, outs[method], rec.truth,
                                metrics=metrics[method], pulse_arcsec=pa,
                                title=f"rlgdemod demo: simulated {SCENARIO} record, seed {seed}, "
                                      f"method {method}")
            print(f"report, {method} (open in a browser): {path}")
        path = write_compare_report(
            Path(report_dir) / "compare", counts, outs, rec.truth, metrics=metrics,
            pulse_arcsec=pa, title=f"rlgdemod demo: simulated {SCENARIO} record, seed {seed}: "
                                   f"{' and '.join(METHODS)} overlaid")
        print(f"report, both overlaid: {path}")
    return 0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``demo`` arguments to ``parser``."""
    parser.add_argument("--seconds", type=float, default=6.0, help="record length, s (default 6)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--report", metavar="DIR", default="rlgdemod-demo",
                        help="where to write the HTML report (default ./rlgdemod-demo; needs the "
                        "[plot] extra, else it is skipped with a note)")
    parser.add_argument("--no-report", action="store_true", help="print the table only")


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod demo`` with parsed arguments; returns the exit status."""
    return run_demo(seconds=args.seconds, seed=args.seed,
                    report_dir=None if args.no_report else args.report)
