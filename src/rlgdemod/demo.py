"""``rlgdemod demo``: the main job on a built-in example, with the paper's figures of merit.

A simulated turntable record (the seed paper's experiment: a 90-type gyro at rest, then turning) is
demodulated with zero latency and judged against the time-aligned FIR (the paper's yardstick) and
against the simulator's truth.

Examples
--------
>>> from rlgdemod.demo import demo_metrics
>>> m = demo_metrics(seconds=3.0, seed=0)
>>> m["fir_delay_samples"], m["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 1.0
(40, True)
"""

from __future__ import annotations

from ._api import demodulate
from .evaluate import evaluate
from .simulate import list_scenarios, simulate, unwrap_counts

SCENARIO = "turntable"


def _demo_run(seconds: float, seed: int):
    rec = simulate(SCENARIO, seconds=seconds, seed=seed)
    counts = unwrap_counts(rec.counts, rec.counter_bits)
    out = demodulate(counts, fs=rec.fs)
    metrics = evaluate(out, rec.truth, fs=rec.fs, counts=counts,
                       pulse_arcsec=rec.params["pulse_arcsec"])
    return rec, counts, out, metrics


def demo_metrics(seconds: float = 6.0, seed: int = 0) -> dict:
    """The demo's metrics (see :func:`rlgdemod.evaluate.evaluate`)."""
    return _demo_run(seconds, seed)[3]


def format_paper_table(metrics: dict, pulse_arcsec: float) -> str:
    """The seed paper's figures of merit, measured, beside the values the paper reports."""
    a = metrics["axes"][0]
    f, t = a["vs_fir"], a.get("vs_truth", {})
    rows = [
        ("stripping error vs time-aligned FIR, std", f["strip_err_std_pulses"], "< 1"),
        ("stripping error vs time-aligned FIR, max |e|", f["strip_err_max_abs_pulses"], "~ 1"),
        ("10 ms increment error, std", f["increment_err_std_pulses"], ""),
        ("10 ms increment error, max |e|", f["increment_err_max_abs_pulses"], "< 2"),
        ("zero-latency output vs time-aligned FIR, std", f["zero_lag_err_std_pulses"], "< 1"),
    ]
    if t:
        rows += [
            ("zero-latency error vs truth, RMS", t["zero_lag_err_rms_pulses"], ""),
            ("zero-latency error vs truth, max |e|", t["zero_lag_err_max_abs_pulses"], ""),
            ("FIR alone vs truth (it is late), max |e|", t["fir_err_max_abs_pulses"], ""),
        ]
    lines = [f"{'figure of merit':<46} {'pulses':>10} {'arcsec':>10}  {'paper (pulses)':>14}",
             "-" * 84]
    for name, v, paper in rows:
        lines.append(f"{name:<46} {v:>10.3f} {v * pulse_arcsec:>10.3f}  {paper:>14}")
    lines.append("-" * 84)
    lines.append(f"FIR delay: {metrics['fir_delay_samples']} samples = {metrics['fir_delay_ms']:g} ms")
    if t and t.get("zero_lag_lag_samples") is not None:
        lines.append(f"lag found by alignment with truth: zero-latency output "
                     f"{t['zero_lag_lag_samples']:+.2f} samples, FIR {t['fir_lag_samples']:+.2f} samples")
    return "\n".join(lines)


def run_demo(seconds: float = 6.0, seed: int = 0, report_dir=None) -> int:
    """Print the demo; write the HTML report to ``report_dir`` when given. Returns an exit code."""
    rec, counts, out, metrics = _demo_run(seconds, seed)
    pa = rec.params["pulse_arcsec"]
    print(f"rlgdemod demo: simulated '{SCENARIO}' record ({list_scenarios()[SCENARIO]}),")
    print(f"  {seconds:g} s at {rec.fs:g} Hz, seed {seed}, {pa} arcsec/pulse, dither "
          f"{rec.params['dither_hz']:g} Hz, +-{rec.params['dither_pulses']:g} pulses")
    print(f"  method {out.method}: the {out.settings[0]['fir_taps']}-tap FIR ({out.delay} samples late) "
          f"+ a Kalman dither stripper bridging its last {out.delay} samples: zero latency")
    print()
    print(format_paper_table(metrics, pa))
    if report_dir is not None:
        from .report import write_report  # needs matplotlib

        path = write_report(report_dir, counts, out, rec.truth, metrics=metrics,
                            title=f"rlgdemod demo: simulated {SCENARIO} record, seed {seed}")
        print(f"\nreport: {path}")
    return 0
