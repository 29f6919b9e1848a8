"""The report's words: each figure's caption quoting the numbers it shows (the same the metrics
table shows), the summary's rows, the page's subtitle.
"""

from __future__ import annotations

import math

from rlgdemod.report.page import cell_text, escape

__all__ = ["figure_caption", "compare_caption", "summary_rows", "subtitle", "lag_text", "fmt"]


def subtitle(m: dict, has_truth: bool, methods: str | None = None) -> str:
    n_gyros = m["n_axes"]  # the metrics' key (rlgdemod.metrics.evaluation)
    parts = [f"method {methods or m['method']}", f"{n_gyros} {'gyro' if n_gyros == 1 else 'gyros'}",
             f"{m['n_samples']} samples = {cell_text(m['duration_s'])} s at {cell_text(m['fs_hz'])} Hz",
             f"FIR delay {m['fir_delay_samples']} samples = {cell_text(m['fir_delay_ms'])} ms",
             f"settling {cell_text(m['settle_s'])} s skipped by the metrics",
             f"{cell_text(m['pulse_arcsec'])} arcsec per pulse",
             "with truth" if has_truth else "no truth: judged against the time-aligned FIR"]
    return escape(" · ".join(parts))


def fmt(v, unit="", digits=4) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}" + (f" {unit}" if unit else "")


def figure_caption(name: str, d: dict, ax_m: dict, pa: float) -> str:
    """The caption of figure ``name``, quoting its data (the numbers the table also shows)."""
    if name == "raw":
        return (f"The counter angle as read (top) and the dither amount counts − stripped, the "
                f"stripper's zero-latency estimate of the dither (bottom; settled peak "
                f"{fmt(d['dither_peak_pulses'], 'pulses')} = "
                f"{fmt(d['dither_peak_pulses'] * pa, 'arcsec')}). For comparison, the seed paper reports "
                f"±500 pulses of dither on its gyro (its Fig. 2).")
    if name == "gains" and d.get("kind") == "phasor":
        off = d["frequency_offset_hz"]
        slope = ("" if off is None else f"; its settled slope is a frequency offset of "
                 f"{off:+.3g} Hz from the nominal {d['carrier_hz']:.2f} Hz (the tracker follows it)")
        return (f"{d['method']} models the dither as a phasor turning at the dither frequency "
                f"(its gains phasor_i, phasor_q, pulses, which the .npz and the CSV keep): drawn "
                f"here as the dither's envelope |phasor| (top; final "
                f"{fmt(d['envelope_final_pulses'], 'pulses')}) and its phase against a carrier at "
                f"the nominal dither frequency (bottom, degrees, the settled median removed)"
                f"{slope}. The dotted line is where the metrics start.")
    if name == "gains":
        n1, n2 = d["names"]
        if (n1, n2) != ("w1", "w2"):
            return (f"The method {d['method']}'s two coefficients {n1}, {n2}: final "
                    f"{n1} = {d['w1_final']:.5g}, {n2} = {d['w2_final']:.5g}; the dotted line is "
                    f"where the metrics start.")
        return (f"The stripper's gains on the band-passed reference y(k), y(k−1): final "
                f"w1 = {d['w1_final']:.5g}, w2 = {d['w2_final']:.5g}. They track the dither's "
                f"amplitude and phase; the dotted line is where the metrics start.")
    if name == "strip_error":
        return (f"stripped[k] − fir[k + {d['delay']}]: the stripping error against the FIR "
                f"shifted {d['delay']} samples forward (its exact low-passed angle). Std "
                f"{fmt(d['std_pulses'], 'pulses')} = {fmt(d['std_pulses'] * pa, 'arcsec')}, max |e| "
                f"{fmt(d['max_abs_pulses'], 'pulses')}; {100 * d['within_band']:.1f} % of samples "
                f"within ±1 pulse (table: strip_err). The seed paper reports its stripping error "
                f"within ±1 pulse on its own record (its Fig. 4): a reference, not a bound for "
                f"this one.")
    if name == "increment_error":
        return (f"The {d['window_ms']:g} ms ({d['window_samples']}-sample) cumulative angle "
                f"increment of the stripped output minus that of the aligned FIR: std "
                f"{fmt(d['std_pulses'], 'pulses')}, max |e| {fmt(d['max_abs_pulses'], 'pulses')} = "
                f"{fmt(d['max_abs_pulses'] * pa, 'arcsec')} (table: increment_err). The seed paper "
                f"reports its increment error within ±2 pulses on its own record (its Fig. 5).")
    if name == "tracking":
        i0, i1 = d["detail_start"], d["detail_stop"]
        return (f"(a) The zero-latency output and the time-aligned FIR over the whole record; "
                f"(b) the {i1 - i0}-sample detail (samples {i0}..{i1 - 1}) with the fastest "
                f"rotation ({d['detail_rate_deg_s']:.3g} deg/s), with the FIR as it comes out, "
                f"{d['delay']} samples late; (c) the zero-latency error in that detail (std "
                f"{fmt(d['detail_err_std_pulses'], 'pulses')}). Whole settled record: std "
                f"{fmt(d['err_std_pulses'], 'pulses')}, max |e| "
                f"{fmt(d['err_max_abs_pulses'], 'pulses')} (table: zero_lag_err).")
    if name == "spectrum":
        sup = d["suppression_db"]
        parts = ", ".join(f"{k.replace('_', '-')} {fmt(v, 'dB')}" for k, v in sup.items())
        return (f"Amplitude spectra (1 s Hann segments, averaged; {d['resolution_hz']:g} Hz "
                f"resolution) of the counts and of each output minus the {d['reference']}. At the "
                f"dither, {d['peak_hz']:.2f} Hz, the raw dither is "
                f"{fmt(d['peak_amplitude_pulses']['raw'], 'pulses')}; suppressed by {parts} "
                f"(table: residual dither). A residual at the noise floor reads as the floor.")
    if name == "allan":
        arw = {k: v for k, v in d["arw_deg_per_sqrt_h"].items()
               if v is not None and k not in d.get("arw_withheld", ())}
        parts = ", ".join(f"{k.replace('_', '-')} {fmt(v, 'deg/sqrt(h)')}" for k, v in arw.items())
        if d.get("turning"):
            read = (f" The error's angle random walk at τ = 1 s: {parts}." if parts else "")
            return (f"Overlapping Allan deviation of the rate of the settled outputs (deg/h = "
                    f"arcsec/s). The record turns (its 1 s rates vary by "
                    f"{fmt(d['rate_std_1s_deg_per_h'], 'deg/h')}, std; at rest they vary by under "
                    f"10): the outputs' curves show the motion, and no angle random walk is read "
                    f"from them (the table's *_arw values are not ARWs here).{read}")
        return (f"Overlapping Allan deviation of the rate of the settled outputs (deg/h = arcsec/s)"
                f". Angle random walk read at τ = 1 s: {parts or 'n/a'}. The record is at rest "
                f"(its 1 s rates vary by {fmt(d.get('rate_std_1s_deg_per_h'), 'deg/h')}, std).")
    if name == "lag":
        lags = d["lag_samples"]
        fs = d["fs"]
        parts = "; ".join(
            f"{k.replace('_', '-')} {lags[k]:+.3f} samples = {1000 * lags[k] / fs:+.4f} ms"
            if lags[k] is not None else f"{k.replace('_', '-')} undefined" for k in lags)
        return (f"RMS misfit (mean removed, so an offset is not a lag) of each output against the "
                f"{d['reference']} shifted by s samples; the minimum, refined by a parabola, is "
                f"the lag found: {parts}. The FIR's nominal delay is {d['delay']} samples.")
    if name == "truth_error":
        r, mx = d["rms_pulses"], d["max_abs_pulses"]
        return (f"Each output minus the truth over the settled record. Zero-latency: RMS "
                f"{fmt(r['zero_lag'], 'pulses')} = {fmt(r['zero_lag'] * pa, 'arcsec')}, max |e| "
                f"{fmt(mx['zero_lag'], 'pulses')}; stripped: RMS {fmt(r['stripped'], 'pulses')}; the "
                f"FIR as output ({d['delay']} samples late): RMS {fmt(r['fir'], 'pulses')}, max |e| "
                f"{fmt(mx['fir'], 'pulses')} (table: against the truth).")
    return ""


def lag_text(v) -> str:
    return "undefined" if v is None else f"{v:+.3f} samples"


def summary_rows(label: str, ax_m: dict, lag: dict) -> list[tuple[str, str]]:
    vf, vt, di = ax_m.get("vs_fir", {}), ax_m.get("vs_truth", {}), ax_m.get("dither", {})
    rows = [
        ("stripping error vs aligned FIR, std", fmt(vf.get("strip_err_std_pulses"), "pulses") +
         f" = {fmt(vf.get('strip_err_std_arcsec'), 'arcsec')}"),
        ("stripping error vs aligned FIR, max |e|",
         fmt(vf.get("strip_err_max_abs_pulses"), "pulses")),
        (f"{fmt(vf.get('increment_window_ms'))} ms increment error, max |e|",
         fmt(vf.get("increment_err_max_abs_pulses"), "pulses")),
        ("zero-latency output vs aligned FIR, std",
         fmt(vf.get("zero_lag_err_std_pulses"), "pulses")),
    ]
    if vt:
        rows += [("zero-latency error vs truth, RMS",
                  fmt(vt.get("zero_lag_err_rms_pulses"), "pulses") +
                  f" = {fmt(vt.get('zero_lag_err_rms_arcsec'), 'arcsec')}"),
                 ("zero-latency error vs truth, max |e|",
                  fmt(vt.get("zero_lag_err_max_abs_pulses"), "pulses"))]
    zl = lag["lag_samples"].get("zero_lag")
    fl = lag["lag_samples"].get("fir")
    text = f"{lag_text(zl)}" if "fir" not in lag["lag_samples"] else (
        f"zero-latency {lag_text(zl)}, FIR {lag_text(fl)}")
    rows.append((f"lag found by alignment with the {lag['reference']}", text))
    if di.get("zero_lag_residual_dither_db") is not None:
        rows.append(("dither suppression at the dither peak (zero-latency)",
                     fmt(di.get("zero_lag_residual_dither_db"), "dB") +
                     f" at {fmt(di.get('dither_peak_hz'), 'Hz')}"))
    return rows


def compare_caption(name: str, d: dict) -> str:
    if name == "cmp_detail":
        ms = 1000.0 * (d["detail_stop"] - d["detail_start"]) / d["fs"]
        return (f"Each method's zero-latency output in the {ms:.0f} ms window of fastest rotation "
                f"(samples {d['detail_start']}..{d['detail_stop'] - 1}), with the time-aligned FIR"
                f"{' and the truth' if d['truth_detail'] is not None else ''}.")
    if name == "cmp_error":
        parts = "; ".join(
            f"{k}: {'RMS' if 'rms_pulses' in s else 'std'} "
            f"{fmt(s.get('rms_pulses', s.get('std_pulses')), 'pulses')}, max |e| "
            f"{fmt(s['max_abs_pulses'], 'pulses')}" for k, s in d["stats"].items())
        return (f"Each method's zero-latency output minus the {d['reference']} over the settled "
                f"record (top) and in the detail window (bottom): {parts}.")
    if name == "cmp_spectrum":
        parts = ", ".join(f"{k} {fmt(v, 'dB')}" for k, v in d["suppression_db"].items())
        return (f"Amplitude spectra of the counts and of each zero-latency output minus the "
                f"{d['reference']}; at the dither ({d['peak_hz']:.2f} Hz): {parts}.")
    if name == "cmp_allan":
        if d.get("arw_withheld"):
            return (f"Overlapping Allan deviation of the rate, deg/h. The record turns (its 1 s "
                    f"rates vary by {fmt(d['rate_std_1s_deg_per_h'], 'deg/h')}, std): the curves "
                    f"show the motion, and no angle random walk is read from them.")
        parts = ", ".join(f"{k} {fmt(v, 'deg/sqrt(h)')}" for k, v in d["arw_deg_per_sqrt_h"].items())
        return f"Overlapping Allan deviation of the rate, deg/h. ARW at τ = 1 s: {parts}."
    if name == "cmp_lag":
        parts = ", ".join(f"{k} {lag_text(v)}" for k, v in d["lag_samples"].items())
        return (f"RMS misfit of each zero-latency output against the {d['reference']} shifted by s "
                f"samples; lag found: {parts}.")
    if name == "cmp_gains":
        return "The stripping gains w1 (solid), w2 (dashed) of the methods that report them."
    return ""
