"""Tests of rlgdemod.viz (figure_data and figures): each figure's data against evaluate's metrics, what is drawn, labels."""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="the figures need matplotlib (the [plot] extra)")

from rlgdemod import demodulate  # noqa: E402
from rlgdemod.viz import figure_data, figures  # noqa: E402
from rlgdemod.core.counter import CounterUnwrapper  # noqa: E402
from rlgdemod.errors import InputError  # noqa: E402
from rlgdemod.metrics.evaluation import evaluate  # noqa: E402
from rlgdemod.sim.simulator import simulate  # noqa: E402

REL = 1e-12


def _record(scenario, seconds, truth=True, **kw):
    rec = simulate(scenario, seconds=seconds, seed=3, **kw)
    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    out = demodulate(counts, fs=rec.fs)
    tr = rec.truth if truth else None
    m = evaluate(out, tr, counts=counts, pulse_arcsec=rec.params["pulse_arcsec"])
    return counts, out, tr, m


@pytest.fixture(scope="module")
def turntable():
    """6 s = 24000 samples: longer than DECIMATE_ABOVE, so the envelope is exercised."""
    counts, out, truth, m = _record("turntable", 6.0)
    return figure_data.gyro_data(counts, out, truth, metrics=m), m["axes"][0], m


@pytest.fixture(scope="module")
def no_truth():
    counts, out, _, m = _record("slow_tracking", 2.0, truth=False)
    return figure_data.gyro_data(counts, out, None, metrics=m), m["axes"][0]


def close(a, b):
    return a == pytest.approx(b, rel=REL, abs=1e-12)


# --------------------------------------------------------------------------------------------------
# the envelope


def test_envelope_keeps_every_extreme_and_bounds_the_points():
    rng = np.random.default_rng(0)
    x = np.arange(123_457) / 4000.0
    y = np.cumsum(rng.standard_normal(x.size))
    xd, yd = figure_data.envelope(x, y)
    assert yd.size <= 2 * figure_data.ENVELOPE_BUCKETS
    assert yd.max() == y.max() and yd.min() == y.min()
    assert np.all(np.diff(xd) >= 0)  # time order kept
    # every drawn point is a real sample
    idx = np.round(xd * 4000.0).astype(int)
    assert np.array_equal(y[idx], yd)
    # each bucket's extremes are kept: the envelope of any span covers the series there
    size = -(-y.size // figure_data.ENVELOPE_BUCKETS)
    for b in (0, 17, -(-y.size // size) - 1):  # the first, one inside, the last (partial)
        seg = y[b * size:(b + 1) * size]
        keep = (idx >= b * size) & (idx < (b + 1) * size)
        assert yd[keep].max() == seg.max() and yd[keep].min() == seg.min()


def test_envelope_leaves_short_series_alone():
    x = np.arange(figure_data.DECIMATE_ABOVE)
    xd, yd = figure_data.envelope(x, np.sin(x))
    assert xd is x or np.array_equal(xd, x)
    assert yd.size == figure_data.DECIMATE_ABOVE


def test_envelope_keeps_a_single_sample_spike_wherever_it_is():
    """One sample far off the rest, at either end, at a bucket's edges or in the last (shorter)
    bucket: the drawing holds exactly that sample, at its time."""
    n = 1_234_567
    x = np.arange(n) / 4000.0
    base = np.random.default_rng(1).normal(0.0, 0.3, n)
    size = -(-n // figure_data.ENVELOPE_BUCKETS)
    for k in (0, 1, size - 1, size, 777_777, (n // size) * size, n - 2, n - 1):
        for spike in (50.0, -50.0):
            y = base.copy()
            y[k] = spike
            xd, yd = figure_data.envelope(x, y)
            assert yd.size <= 2 * figure_data.ENVELOPE_BUCKETS
            (hit,) = np.flatnonzero(yd == spike)
            assert xd[hit] == x[k]


def _drawn(fig):
    """Every line drawn in the figure's own axes: (x, y) arrays."""
    return [(np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float))
            for ax in _main_axes(fig) for ln in ax.lines]


def test_every_decimated_figure_keeps_a_single_sample_spike(turntable):
    """One sample of the stripped output 5000 pulses off (ten times the dither), one of the
    zero-latency output -1e6 (beyond the motion within a pixel column): every figure that draws
    those series through the min/max envelope still shows that very sample, and its statistics
    (over every sample) see it."""
    a0, _, _ = turntable
    k_st, k_zl = a0.settle + 5003, a0.settle + 11_111
    st, zl = a0.stripped.copy(), a0.zero_lag.copy()
    st[k_st] += 5000.0
    zl[k_zl] -= 1e6
    a = dataclasses.replace(a0, stripped=st, zero_lag=zl, curves=None)
    s0, d = a.settle, a.delay
    t_st, t_zl = k_st / a.fs, k_zl / a.fs
    expected = {  # figure -> the (time, value) of the spikes it must draw
        "raw": [(t_st, a.counts[k_st] - st[k_st])],
        "strip_error": [(t_st, st[k_st] - a.fir[k_st + d])],
        "increment_error": [(t_st, (st[k_st] - st[k_st - d]) - (a.fir[k_st + d] - a.fir[k_st])),
                            (t_st + d / a.fs,
                             (st[k_st + d] - st[k_st]) - (a.fir[k_st + 2 * d] - a.fir[k_st + d]))],
        "tracking": [(t_zl, zl[k_zl])],
        "truth_error": [(t_st, st[k_st] - a.truth[k_st]), (t_zl, zl[k_zl] - a.truth[k_zl])],
    }
    for name, spikes in expected.items():
        fig, data = figures.make_figure(name, a)
        lines = _drawn(fig)
        assert any(y.size > 1000 for _, y in lines), name  # a long series is drawn ...
        assert all(y.size <= 2 * figure_data.ENVELOPE_BUCKETS for _, y in lines), name  # ... decimated
        for t_k, v in spikes:
            assert any(np.any((x == t_k) & (y == v)) for x, y in lines), (name, t_k, v)
    fig4 = figure_data.figure_data_strip_error(a)
    assert fig4["max_abs_pulses"] == abs(st[k_st] - a.fir[k_st + d])
    err = st[s0:a.n - d] - a.fir[s0 + d:]
    assert fig4["std_pulses"] == pytest.approx(np.std(err), rel=1e-12)
    assert figure_data.figure_data_raw(a)["dither_peak_pulses"] == np.max(np.abs((a.counts - st)[s0:]))


# --------------------------------------------------------------------------------------------------
# each figure's data against the metrics table


def test_fig4_strip_error_is_the_tables(turntable):
    a, ax, _ = turntable
    d = figure_data.figure_data_strip_error(a)
    vf = ax["vs_fir"]
    err = a.stripped[a.settle:a.n - a.delay] - a.fir[a.settle + a.delay:]
    assert d["n_samples"] == err.size == vf["n_samples"]
    assert close(np.std(err), d["std_pulses"]) and close(d["std_pulses"], vf["strip_err_std_pulses"])
    assert close(d["max_abs_pulses"], vf["strip_err_max_abs_pulses"])
    # what is drawn, thinned, keeps the extremes
    assert close(np.max(np.abs(d["err"])), vf["strip_err_max_abs_pulses"])
    assert close(d["std_pulses"] * a.pulse_arcsec, vf["strip_err_std_arcsec"])


def test_fig5_increment_error_is_the_tables(turntable):
    a, ax, _ = turntable
    d = figure_data.figure_data_increment_error(a)
    vf = ax["vs_fir"]
    assert d["window_samples"] == vf["increment_window_samples"] == a.delay
    assert d["window_ms"] == vf["increment_window_ms"] == 10.0
    assert d["n_samples"] == vf["increment_n_samples"]
    assert close(d["std_pulses"], vf["increment_err_std_pulses"])
    assert close(d["max_abs_pulses"], vf["increment_err_max_abs_pulses"])
    assert close(np.max(np.abs(d["err"])), vf["increment_err_max_abs_pulses"])  # drawn, thinned


def test_fig6_tracking_error_and_detail(turntable):
    a, ax, _ = turntable
    d = figure_data.figure_data_tracking(a)
    vf = ax["vs_fir"]
    assert close(d["err_std_pulses"], vf["zero_lag_err_std_pulses"])
    assert close(d["err_max_abs_pulses"], vf["zero_lag_err_max_abs_pulses"])
    i0, i1 = d["detail_start"], d["detail_stop"]
    assert i1 - i0 == round(figure_data.DETAIL_S * a.fs)
    assert a.settle <= i0 and i1 <= a.n - a.delay
    # the detail is during the turntable's fastest rotation: 100 deg/s
    assert d["detail_rate_deg_s"] == pytest.approx(100.0, rel=0.02)
    np.testing.assert_array_equal(d["err_detail"],
                                  a.zero_lag[i0:i1] - a.fir[i0 + a.delay:i1 + a.delay])
    assert np.max(np.abs(d["err_detail"])) <= vf["zero_lag_err_max_abs_pulses"]
    np.testing.assert_array_equal(d["fir_output_detail"], a.fir[i0:i1])


def test_spectrum_peak_is_the_tables_residual_dither(turntable):
    a, ax, _ = turntable
    di = ax["dither"]
    d = figure_data.figure_data_spectrum(a)  # finds the peak itself, as evaluate does
    assert d["peak_hz"] == di["dither_peak_hz"]
    assert d["reference"] == di["reference"] == "truth"
    assert d["resolution_hz"] == di["spectrum_resolution_hz"]
    amp = d["peak_amplitude_pulses"]
    assert close(amp["raw"], di["raw_dither_amplitude_pulses"])
    for name in ("zero_lag", "stripped", "fir"):
        assert close(amp[name], di[f"{name}_residual_amplitude_pulses"])
        assert d["suppression_db"][name] == pytest.approx(di[f"{name}_residual_dither_db"],
                                                          rel=1e-9)
        assert close(d["amplitude_pulses"][name][d["peak_index"]], amp[name])
    assert d["suppression_db"]["zero_lag"] < -60  # the dither is gone


def test_allan_curves_are_the_tables(turntable):
    a, ax, _ = turntable
    al = ax["allan"]
    d = figure_data.figure_data_allan(a)
    np.testing.assert_allclose(d["tau_s"], al["tau_s"], rtol=REL)
    for name in ("zero_lag", "fir", "zero_lag_err"):
        np.testing.assert_allclose(d["oadev_deg_per_h"][name], al[f"{name}_oadev_deg_per_h"],
                                   rtol=1e-12)
        assert close(d["arw_deg_per_sqrt_h"][name], al[f"{name}_arw_deg_per_sqrt_h"])


def test_lag_found_is_the_tables(turntable):
    a, ax, _ = turntable
    vt = ax["vs_truth"]
    d = figure_data.figure_data_lag(a)
    assert d["reference"] == "truth"
    assert d["shifts"].size == 2 * vt["lag_search_samples"] + 1
    assert close(d["lag_samples"]["zero_lag"], vt["zero_lag_lag_samples"])
    assert close(d["lag_samples"]["fir"], vt["fir_lag_samples"])
    assert d["lag_samples"]["fir"] == pytest.approx(a.delay, abs=0.05)
    # the curve's minimum is where the lag is
    assert d["shifts"][np.argmin(d["curves"]["fir"])] == round(vt["fir_lag_samples"])


def test_truth_error_is_the_tables(turntable):
    a, ax, _ = turntable
    vt = ax["vs_truth"]
    d = figure_data.figure_data_truth_error(a)
    assert d["n_samples"] == vt["n_samples"]
    for name in ("zero_lag", "stripped", "fir"):
        e = getattr(a, name)[a.settle:] - a.truth[a.settle:]
        assert close(np.sqrt(np.mean(e * e)), d["rms_pulses"][name])
        assert close(d["rms_pulses"][name], vt[f"{name}_err_rms_pulses"])
        assert close(d["max_abs_pulses"][name], vt[f"{name}_err_max_abs_pulses"])
        # drawn: the min/max envelope of every sample, at the samples' own times
        t_env, e_env = figure_data.envelope(a.t(a.settle), e)
        np.testing.assert_array_equal(d["err"][name], e_env)
        np.testing.assert_array_equal(d["t_s"][name], t_env)


def test_gains_and_raw_cover_the_record(turntable):
    a, _, _ = turntable
    g = figure_data.figure_data_gains(a)
    if a.method == "kalman-iq":  # its gains are the dither phasor: drawn as envelope and phase
        assert g["kind"] == "phasor"
        # |phasor| as the figure computes it (sqrt of the sum of squares: hypot differs by an ulp)
        env = np.sqrt(a.gains[:, 0] * a.gains[:, 0] + a.gains[:, 1] * a.gains[:, 1])
        np.testing.assert_array_equal(g["envelope_pulses"], figure_data.envelope(a.t(), env)[1])
        assert g["t_s"][-1] <= a.t()[-1] and g["t_phase_s"].size == g["phase_deg"].size
        assert g["envelope_final_pulses"] == pytest.approx(float(np.hypot(*a.gains[-1])))
    else:
        np.testing.assert_array_equal(g["w1"], figure_data.envelope(a.t(), a.gains[:, 0])[1])
        assert g["w1_final"] == a.gains[-1, 0]
    r = figure_data.figure_data_raw(a)
    # drawn through the min/max envelope of every sample (the record is longer than DECIMATE_ABOVE)
    t_env, dither = figure_data.envelope(a.t(), a.counts - a.stripped)
    np.testing.assert_array_equal(r["dither"], dither)
    np.testing.assert_array_equal(r["t_dither_s"], t_env)
    assert 400 < r["dither_peak_pulses"] < 600  # the simulator's +-500 pulse dither


# --------------------------------------------------------------------------------------------------
# what is drawn


def _main_axes(fig):
    """The figure's own axes (not the secondary arcsec/deg axes)."""
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>" and hasattr(ax, "lines")
            and not type(ax).__name__.startswith("Secondary")]


def test_the_drawn_strip_error_has_the_tables_extremes(turntable):
    a, ax, _ = turntable
    fig, d = figures.make_figure("strip_error", a)
    (line,) = [ln for ln in _main_axes(fig)[0].lines if ln.get_label().startswith("stripped")]
    y = line.get_ydata()
    assert d["n_samples"] > figure_data.DECIMATE_ABOVE and y.size <= 2 * figure_data.ENVELOPE_BUCKETS
    assert np.max(np.abs(y)) == pytest.approx(ax["vs_fir"]["strip_err_max_abs_pulses"], rel=REL)


_UNIT = re.compile(r"pulses|arcsec|deg|, s\b|\bs\b|Hz|samples|ms|dimensionless")


@pytest.mark.parametrize("name", list(figures.FIGURES))
def test_every_figure_is_titled_and_labelled_with_units(turntable, name):
    a, _, _ = turntable
    fig, _ = figures.make_figure(name, a)
    axes = _main_axes(fig)
    assert axes
    number = {"raw": "Fig. 2", "gains": "Fig. 3", "strip_error": "Fig. 4",
              "increment_error": "Fig. 5", "tracking": "Fig. 6"}.get(name)
    titles = " ".join(ax.get_title() for ax in axes)
    assert titles.strip()
    if number:
        assert number in titles
    for ax in axes:
        assert _UNIT.search(ax.get_ylabel()), (name, ax.get_ylabel())
    assert any(_UNIT.search(ax.get_xlabel()) for ax in axes), name
    for ax in fig.axes:  # secondary axes carry units too
        if type(ax).__name__.startswith("Secondary"):
            label = ax.get_ylabel() or ax.get_xlabel()
            assert _UNIT.search(label), (name, label)
    assert figures.figure_png(fig)[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", ["raw", "tracking", "allan"])
def test_figure_png_is_savefigs_bytes_and_leaves_the_layout_engine(turntable, name):
    """figure_png lays out once and draws once; savefig (layout engine on) draws twice: the same
    PNG, and the figure keeps its engine and dpi for a later savefig."""
    import io

    a, _, _ = turntable
    fig = figures.make_figure(name, a)[0]
    engine, dpi = fig.get_layout_engine(), fig.dpi
    assert engine is not None
    once = figures.figure_png(fig)
    assert fig.get_layout_engine() is engine and fig.dpi == dpi
    buf = io.BytesIO()
    figures.make_figure(name, a)[0].savefig(buf, format="png", dpi=figures.DPI)
    assert once == buf.getvalue()
    assert figures.pixel_size(fig) == (int(round(figures.WIDTH_IN * figures.DPI)),
                                       int(round(fig.get_size_inches()[1] * figures.DPI)))


def test_library_code_never_touches_pyplot():
    code = ("import sys, numpy as np\n"
            "from rlgdemod import demodulate\nfrom rlgdemod.viz import figure_data, figures\n"
            "k = np.arange(6000)\n"
            "c = np.floor(0.2 * k + 400 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)\n"
            "a = figure_data.gyro_data(c, demodulate(c, fs=4000.0))\n"
            "figures.figure_png(figures.make_figure('tracking', a)[0])\n"
            "print('matplotlib.pyplot' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


# --------------------------------------------------------------------------------------------------
# without truth, several axes, several methods


def test_without_truth(no_truth):
    a, ax = no_truth
    with pytest.raises(InputError, match="truth"):
        figure_data.figure_data_truth_error(a)
    d = figure_data.figure_data_lag(a)
    assert d["reference"] == "time-aligned FIR"
    assert d["lag_samples"]["fir"] == pytest.approx(a.delay, abs=1e-3)
    assert abs(d["lag_samples"]["zero_lag"]) < 0.5
    s = figure_data.figure_data_spectrum(a)
    assert s["reference"] == "aligned FIR" and "fir" not in s["amplitude_pulses"]
    assert close(s["peak_amplitude_pulses"]["zero_lag"],
                 ax["dither"]["zero_lag_residual_amplitude_pulses"])
    assert "zero_lag_err" not in figure_data.figure_data_allan(a)["oadev_deg_per_h"]
    for name, (_, _, _, needs_truth) in figures.FIGURES.items():
        if not needs_truth:
            figures.make_figure(name, a)


def test_each_axis_of_a_three_axis_record():
    counts, out, truth, m = _record("three_axes", 1.5)
    for j in range(3):
        a = figure_data.gyro_data(counts, out, truth, j, metrics=m)
        assert a.gyro == j and a.dither_hz == out.settings[j]["dither_hz"]
        d = figure_data.figure_data_strip_error(a)
        assert close(d["std_pulses"], m["axes"][j]["vs_fir"]["strip_err_std_pulses"])
        fig, _ = figures.make_figure("increment_error", a)
        assert f"(gyro {j})" in fig.axes[0].get_title()  # every gyro of several says which
    with pytest.raises(InputError, match="gyro 3 out of range"):
        figure_data.gyro_data(counts, out, truth, 3)


def test_compare_figures_overlay_each_methods_metrics(turntable):
    counts, kal, truth, mk = _record("turntable", 3.0)
    fir = demodulate(counts, fs=kal.fs, method="fir")
    mf = evaluate(fir, truth, counts=counts, pulse_arcsec=mk["pulse_arcsec"])
    axes = {"kalman": figure_data.gyro_data(counts, kal, truth, metrics=mk),
            "fir": figure_data.gyro_data(counts, fir, truth, metrics=mf)}
    tables = {"kalman": mk["axes"][0], "fir": mf["axes"][0]}
    _, err = figures.make_compare_figure("cmp_error", axes)
    _, lag = figures.make_compare_figure("cmp_lag", axes)
    _, spec = figures.make_compare_figure("cmp_spectrum", axes)
    _, allan = figures.make_compare_figure("cmp_allan", axes)
    for name, ax in tables.items():
        vt = ax["vs_truth"]
        assert close(err["stats"][name]["rms_pulses"], vt["zero_lag_err_rms_pulses"])
        assert close(err["stats"][name]["max_abs_pulses"], vt["zero_lag_err_max_abs_pulses"])
        assert close(lag["lag_samples"][name], vt["zero_lag_lag_samples"])
        assert spec["suppression_db"][name] == pytest.approx(
            ax["dither"]["zero_lag_residual_dither_db"], rel=1e-9)
        assert close(allan["arw_deg_per_sqrt_h"][name],
                     ax["allan"]["zero_lag_err_arw_deg_per_sqrt_h"])
    assert lag["lag_samples"]["fir"] == pytest.approx(40.0, abs=0.05)
    fig, det = figures.make_compare_figure("cmp_detail", axes)
    assert set(det["zero_lag_detail"]) == {"kalman", "fir"} and fig is not None
    # kalman-iq's "gains" are its dither phasor (drawn in its own Fig. 3), fir has none (NaN):
    # no stripping gains to overlay; a stripper's are
    assert figures.make_compare_figure("cmp_gains", axes)[0] is None
    paper = demodulate(counts, fs=kal.fs, method="kalman-paper")
    axes["paper"] = figure_data.gyro_data(counts, paper, truth)
    fig, gains = figures.make_compare_figure("cmp_gains", axes)
    assert fig is not None and set(gains["w1"]) == {"paper"}
    fake = figure_data.gyro_data(counts, fir, truth, metrics=mf)
    fake.gains = np.zeros_like(fake.gains)  # a method that reports no gains: nothing to draw
    assert figures.make_compare_figure("cmp_gains", {"peer": fake})[0] is None
