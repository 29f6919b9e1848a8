"""Time of the HTML report on a long record, beside the demodulation of the same record, in one run.

    python bench/bench_report.py [--seconds 3600] [--repeat 1] [--scenario static]

Simulates a record (4 kHz), demodulates it once (the baseline: what ``rlgdemod report`` must do
anyway), then times ``rlgdemod.metrics.evaluation.evaluate`` (the metrics alone) and
``rlgdemod.report.html.write_report`` (metrics, every figure, the page) on it. The ratio column compares
each row with the demodulation; the rows below it split write_report into its parts. Timing is the
best of --repeat runs, wall clock, on whatever else the machine is running; nothing is asserted.
"""

from __future__ import annotations

import argparse
import platform
import resource
import tempfile
import time

import numpy as np


def best_time(fn, repeat: int) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3600.0, help="record length, s at 4 kHz")
    ap.add_argument("--scenario", default="static", help="rlgdemod simulate scenario")
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    from rlgdemod import demodulate
    from rlgdemod.viz import figure_data, figures
    from rlgdemod.core.counter import CounterUnwrapper
    from rlgdemod.metrics.evaluation import evaluate_with_curves, evaluate
    from rlgdemod.report.html import write_report
    from rlgdemod.sim.simulator import simulate

    rec = simulate(args.scenario, seconds=args.seconds, seed=1)
    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    pa = rec.params["pulse_arcsec"]
    t_demod, result = best_time(lambda: demodulate(counts, fs=rec.fs), args.repeat)
    rows = [("demodulate (baseline)", t_demod)]
    t_eval, _ = best_time(lambda: evaluate(result, rec.truth, counts=counts, pulse_arcsec=pa),
                          args.repeat)
    rows.append(("evaluate (the metrics alone)", t_eval))
    with tempfile.TemporaryDirectory() as out:
        t_report, _ = best_time(lambda: write_report(out, counts, result, rec.truth,
                                                     pulse_arcsec=pa), args.repeat)
    rows.append(("write_report (metrics + figures + page)", t_report))

    # write_report's figures on their own: each figure's data, drawing and PNG
    metrics, curves = evaluate_with_curves(result, rec.truth, counts=counts, pulse_arcsec=pa)
    a = figure_data.gyro_data(counts.astype(np.float64), result, rec.truth, metrics=metrics,
                              curves=curves[0])
    parts = {"figure data": 0.0, "drawing": 0.0, "PNG": 0.0}
    for name, (_, data_fn, plot_fn, _) in figures.FIGURES.items():
        kwargs = ({"dither_peak_hz": metrics["axes"][0]["dither"]["dither_peak_hz"]}
                  if name == "spectrum" else {})
        t0 = time.perf_counter()
        data = data_fn(a, **kwargs)
        t1 = time.perf_counter()
        fig = plot_fn(data)
        t2 = time.perf_counter()
        figures.figure_png(fig)
        t3 = time.perf_counter()
        parts["figure data"] += t1 - t0
        parts["drawing"] += t2 - t1
        parts["PNG"] += t3 - t2
    rows += [(f"  of which {name} (all {len(figures.FIGURES)} figures)", t)
             for name, t in parts.items()]

    n = counts.size
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"rlgdemod report benchmark: {args.scenario}, {args.seconds:g} s = {n} samples at "
          f"{rec.fs:g} Hz; {platform.processor() or platform.machine()}, "
          f"python {platform.python_version()}; best of {args.repeat}")
    width = max(len(r[0]) for r in rows)
    print(f"{'':{width}}  {'time, s':>8}  {'x demodulate':>12}")
    for label, t in rows:
        print(f"{label:{width}}  {t:8.2f}  {t / t_demod:12.2f}")
    print(f"peak resident memory of this process: {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
