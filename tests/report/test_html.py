"""Tests of rlgdemod.report.html and ``rlgdemod report``: the HTML in a real browser, the figures'
data against the numbers in the page's metrics table, several axes, no truth, several methods, the
command."""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

pytest.importorskip("matplotlib", reason="the report needs matplotlib (the [plot] extra)")

from rlgdemod import demodulate  # noqa: E402
from rlgdemod.viz import figure_data, figures  # noqa: E402
from rlgdemod.core.counter import CounterUnwrapper  # noqa: E402
from rlgdemod.cli.main import main  # noqa: E402
from rlgdemod.errors import InputError  # noqa: E402
from rlgdemod.metrics.table import format_cell  # noqa: E402
from rlgdemod.report.html import MISSING_MATPLOTLIB, write_compare_report, write_report  # noqa: E402
from rlgdemod.sim.simulator import simulate  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


class Page(HTMLParser):
    """What the tests read from a report: images, metrics cells, sections, figure ids."""

    def __init__(self, text: str):
        super().__init__()
        self.images, self.cells, self.sections, self.tables = [], {}, [], []
        self.format_cell = None
        self._text = []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a)
        elif tag == "section":
            self.sections.append(a.get("id"))
        elif tag == "table":
            self.tables.append(a)
        elif tag == "td" and "data-key" in a:
            self.format_cell, self._text = a, []

    def handle_data(self, data):
        if self.format_cell is not None:
            self._text.append(data)

    def handle_endtag(self, tag):
        if tag == "td" and self.format_cell is not None:
            a = self.format_cell
            axis = int(a["data-axis"]) if "data-axis" in a else None
            key = (a["data-key"], axis)
            self.cells.setdefault(key, []).append((a["data-value"], "".join(self._text)))
            self.format_cell = None

    def value(self, key: str, axis: int = 0, column: int = 0) -> float:
        """The full-precision value of a metrics cell, checked against the text shown."""
        raw, shown = self.cells[(key, axis)][column]
        v = float(raw)
        assert shown == format_cell(v), (key, shown)
        return v


def _record(scenario, seconds, **kw):
    """A simulated record, its unwrapped counts and their demodulation at its dither frequency."""
    rec = simulate(scenario, seconds=seconds, seed=5, **kw)
    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    return rec, counts, demodulate(counts, fs=rec.fs, dither_hz=rec.params["dither_hz"])


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    rec, counts, out = _record("turntable", 3.0)
    d = tmp_path_factory.mktemp("report")
    path = write_report(d, counts, out, rec.truth, pulse_arcsec=rec.params["pulse_arcsec"],
                        title="turntable <test> & co", extra_settings={"input": "simulated"})
    return path, rec, counts, out


# --------------------------------------------------------------------------------------------------
# in a real browser


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


#: Run by the browser on a copy of the report (the report itself ships no script): what the page
#: rendered, written on <body> for --dump-dom to show.
PROBE = """<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {
    if (imgs[i].complete && imgs[i].naturalWidth > 0) { ok++; }
  }
  var b = document.body.dataset;
  b.imagesLoaded = ok;
  b.imagesTotal = imgs.length;
  b.metricsTables = document.querySelectorAll('table.metrics').length;
  b.metricsCells = document.querySelectorAll('table.metrics td[data-key]').length;
  b.ready = 'yes';
});
</script>"""


def _open_in_browser(path: Path, tmp_path: Path) -> dict:
    exe = _chromium()
    if exe is None:
        pytest.skip("no chromium on PATH (.ci/run installs Debian's chromium package): the "
                    "browser test needs it")
    page = path.read_text()
    assert "<script" not in page  # the report a user gets has no script
    probed = tmp_path / "probed.html"  # self-contained: it shows the same anywhere
    probed.write_text(page.replace("</body>", PROBE + "</body>"))
    cmd = [exe, "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run",
           f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=10000", "--dump-dom",
           probed.resolve().as_uri()]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120,
                         env={**os.environ, "HOME": str(tmp_path)})
    assert out.returncode == 0, out.stderr[-2000:]

    class Body(HTMLParser):
        attrs: dict = {}

        def handle_starttag(self, tag, attrs):
            if tag == "body":
                Body.attrs = dict(attrs)

    Body().feed(out.stdout)
    return Body.attrs


@pytest.mark.slow  # starts a headless browser
def test_every_image_loads_in_chromium_and_the_metrics_table_is_there(report, tmp_path):
    path = report[0]
    body = _open_in_browser(path, tmp_path)
    assert body.get("data-ready") == "yes", "the page's load handler did not run"
    n_img = len(Page(path.read_text()).images)
    assert n_img == len(figures.FIGURES)  # one per figure, with a truth
    assert int(body["data-images-total"]) == n_img
    assert int(body["data-images-loaded"]) == n_img, "an image did not decode"
    assert int(body["data-metrics-tables"]) == 1
    assert int(body["data-metrics-cells"]) > 40


# --------------------------------------------------------------------------------------------------
# the page itself


def test_images_are_embedded_pngs(report):
    path = report[0]
    page = Page(path.read_text())
    ids = {img["id"] for img in page.images}
    assert ids == {f"fig-0-{name}" for name in figures.FIGURES}
    for img in page.images:
        assert img["src"].startswith("data:image/png;base64,")
        png = base64.b64decode(img["src"].split(",", 1)[1])
        assert png[:8] == PNG
        w, h = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
        assert (w, h) == (int(img["width"]), int(img["height"]))
        assert img["alt"]
    assert sorted(p.name for p in path.parent.iterdir()) == ["metrics.json", "report.html"]
    text = path.read_text()
    assert "turntable &lt;test&gt; &amp; co" in text  # the title, escaped
    assert "src=\"http" not in text and "<link" not in text  # nothing fetched from outside


def test_each_figures_data_is_the_number_in_the_table(report):
    """Recompute every figure's data and compare it with the metrics table the page shows."""
    path, rec, counts, out = report
    page = Page(path.read_text())
    metrics = json.loads((path.parent / "metrics.json").read_text())
    a = figure_data.gyro_data(counts, out, rec.truth, metrics=metrics)
    rel = 1e-12

    def eq(x, key):
        assert x == pytest.approx(page.value(key), rel=rel, abs=1e-12), key

    eq(figure_data.figure_data_strip_error(a)["std_pulses"], "vs_fir.strip_err_std_pulses")
    eq(figure_data.figure_data_strip_error(a)["max_abs_pulses"], "vs_fir.strip_err_max_abs_pulses")
    inc = figure_data.figure_data_increment_error(a)
    eq(inc["max_abs_pulses"], "vs_fir.increment_err_max_abs_pulses")
    eq(inc["std_pulses"], "vs_fir.increment_err_std_pulses")
    eq(inc["window_ms"], "vs_fir.increment_window_ms")
    tr = figure_data.figure_data_tracking(a)
    eq(tr["err_std_pulses"], "vs_fir.zero_lag_err_std_pulses")
    eq(tr["err_max_abs_pulses"], "vs_fir.zero_lag_err_max_abs_pulses")
    lag = figure_data.figure_data_lag(a)
    eq(lag["lag_samples"]["zero_lag"], "vs_truth.zero_lag_lag_samples")
    eq(lag["lag_samples"]["fir"], "vs_truth.fir_lag_samples")
    te = figure_data.figure_data_truth_error(a)
    for name in ("zero_lag", "stripped", "fir"):
        eq(te["rms_pulses"][name], f"vs_truth.{name}_err_rms_pulses")
        eq(te["max_abs_pulses"][name], f"vs_truth.{name}_err_max_abs_pulses")
    sp = figure_data.figure_data_spectrum(a)
    eq(sp["peak_hz"], "dither.dither_peak_hz")
    eq(sp["peak_amplitude_pulses"]["raw"], "dither.raw_dither_amplitude_pulses")
    for name in ("zero_lag", "stripped", "fir"):
        assert sp["suppression_db"][name] == pytest.approx(
            page.value(f"dither.{name}_residual_dither_db"), rel=1e-9)
    al = figure_data.figure_data_allan(a)
    for name in ("zero_lag", "fir", "zero_lag_err"):
        eq(al["arw_deg_per_sqrt_h"][name], f"allan.{name}_arw_deg_per_sqrt_h")
    # the record table: the FIR delay and settling the figures used
    raw, _ = page.cells[("fir_delay_samples", None)][0]
    assert int(raw) == out.delay == a.delay
    raw, _ = page.cells[("settle_samples", None)][0]
    assert int(raw) == a.settle
    # the lag found is in the summary too
    assert f"{lag['lag_samples']['fir']:+.3f} samples" in path.read_text()


def test_every_statistic_is_computed_over_every_sample(tmp_path):
    """The page's numbers against plain NumPy over every settled sample, on a record long enough
    that its figures are decimated, with one sample of the stripped output 25 pulses off: a number
    read from a drawing or a subsample would miss it, or get the spread wrong."""
    rec, counts, out = _record("turntable", 6.0)
    assert counts.size > figure_data.DECIMATE_ABOVE
    k = 13_579
    st = out.stripped.copy()
    st[k] += 25.0
    out = dataclasses.replace(out, stripped=st)
    pa = rec.params["pulse_arcsec"]
    path = write_report(tmp_path, counts, out, rec.truth, pulse_arcsec=pa)
    page = Page(path.read_text())
    m = json.loads((tmp_path / "metrics.json").read_text())
    s0, d, n, fs = m["settle_samples"], out.delay, counts.size, out.fs
    zl, fir, truth = out.zero_lag, out.fir, rec.truth

    def std_max(e):
        return np.std(e), np.max(np.abs(e))

    def rms_max(e):
        return np.sqrt(np.mean(e * e)), np.max(np.abs(e))

    strip = st[s0:n - d] - fir[s0 + d:]
    inc = (st[s0 + d:n - d] - st[s0:n - 2 * d]) - (fir[s0 + 2 * d:] - fir[s0 + d:n - d])
    expected = {}
    for key, (spread, peak) in (("strip_err_std", std_max(strip)),
                                ("increment_err_std", std_max(inc)),
                                ("zero_lag_err_std", std_max(zl[s0:n - d] - fir[s0 + d:]))):
        expected[f"vs_fir.{key}_pulses"] = spread
        expected[f"vs_fir.{key.replace('_std', '_max_abs')}_pulses"] = peak
    for name, x in (("zero_lag", zl), ("stripped", st), ("fir", fir)):
        rms, peak = rms_max(x[s0:] - truth[s0:])
        expected[f"vs_truth.{name}_err_rms_pulses"] = rms
        expected[f"vs_truth.{name}_err_max_abs_pulses"] = peak
    e = zl[s0:] - truth[s0:]
    expected["vs_truth.zero_lag_drift_pulses"] = np.mean(e[-4000:]) - np.mean(e[:4000])
    for key, value in expected.items():
        assert page.value(key) == pytest.approx(value, rel=1e-12, abs=1e-12), key
    assert page.value("vs_fir.strip_err_max_abs_pulses") == abs(strip[k - s0])  # the one sample

    # the lag: the definition's search, one pass per shift, refined by the same parabola
    max_lag = m["axes"][0]["vs_truth"]["lag_search_samples"]
    for name, x in (("zero_lag", zl), ("fir", fir)):
        k0, k1 = max(s0, max_lag), n - max_lag
        var = np.array([np.var(x[k0:k1] - truth[k0 - s:k1 - s])
                        for s in range(-max_lag, max_lag + 1)])
        i = int(np.argmin(var))
        y0, y1, y2 = var[i - 1:i + 2]
        lag = i - max_lag + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
        assert page.value(f"vs_truth.{name}_lag_samples") == pytest.approx(lag, rel=1e-9,
                                                                          abs=1e-9)

    # the angle random walk: the overlapping Allan deviation at tau = 1 s by its definition
    m1 = int(fs)
    for name, x in (("zero_lag", zl), ("fir", fir), ("zero_lag_err", zl - truth)):
        theta = x[s0:] * pa
        d2 = theta[2 * m1:] - 2 * theta[m1:-m1] + theta[:-2 * m1]
        sigma = np.sqrt(np.mean(d2 * d2) / 2.0) / (m1 / fs)
        assert page.value(f"allan.{name}_arw_deg_per_sqrt_h") == pytest.approx(
            sigma / 60.0, rel=1e-9), name

    # the residual dither: every 1 s segment detrended, Hann windowed, zero-padded 4x, averaged
    seg = int(fs)
    window = scipy.signal.get_window("hann", seg)
    peak_hz = page.value("dither.dither_peak_hz")
    for key, x in (("raw_dither_amplitude", counts), ("zero_lag_residual_amplitude", zl),
                   ("stripped_residual_amplitude", st)):
        y = (x[s0:] - truth[s0:])
        segs = scipy.signal.detrend(y[:y.size // seg * seg].reshape(-1, seg), axis=1)
        power = np.mean(np.abs(np.fft.rfft(segs * window, 4 * 4096, axis=1)) ** 2, axis=0)
        freqs = np.fft.rfftfreq(4 * 4096, 1.0 / fs)
        amp = np.sqrt(power) * 2.0 / window.sum()
        assert page.value(f"dither.{key}_pulses") == pytest.approx(
            amp[np.argmin(np.abs(freqs - peak_hz))], rel=1e-9), key


def test_every_setting_used_is_listed(report):
    path, _, _, out = report
    text = path.read_text()
    for key, value in out.settings[0].items():
        if not isinstance(value, dict):
            assert f"<td>{key}</td>" in text, key
    assert "fir_report.stopband_attenuation_db" in text
    assert "<td>input</td><td>simulated</td>" in text


def test_three_axes_without_truth(tmp_path):
    rec, counts, out = _record("three_axes", 1.0)
    path = write_report(tmp_path, counts, out)
    page = Page(path.read_text())
    assert [s for s in page.sections if s.startswith("gyro-")] == ["gyro-0", "gyro-1", "gyro-2"]
    per_axis = [name for name, (_, _, _, needs_truth) in figures.FIGURES.items() if not needs_truth]
    ids = {f"fig-{j}-{n}" for j in range(3) for n in per_axis}
    assert {img["id"] for img in page.images} == ids
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    for j in range(3):
        a = figure_data.gyro_data(counts, out, None, j, metrics=metrics)
        assert figure_data.figure_data_strip_error(a)["std_pulses"] == pytest.approx(
            page.value("vs_fir.strip_err_std_pulses", axis=j), rel=1e-12)
    assert ("vs_truth.zero_lag_err_rms_pulses", 0) not in page.cells
    for j in range(3):
        assert page.value("vs_fir.strip_err_std_pulses", axis=j) < 3.0  # 0.5 % coupled dither
    assert "no truth" in path.read_text()


def test_wrapped_counts_are_unwrapped_from_the_settings(tmp_path):
    rec = simulate("counter_wrap", seconds=1.0, seed=1)
    out = demodulate(rec.counts, fs=rec.fs, counter_bits=rec.counter_bits)
    path = write_report(tmp_path, rec.counts, out, rec.truth)  # wrapped counts given
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert m["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 2.0
    assert path.exists()


def test_compare_report_overlays_any_dict_of_results(tmp_path):
    rec, counts, kal = _record("turntable", 2.0)
    results = {"kalman": kal, "fir alone": demodulate(counts, fs=rec.fs, method="fir")}
    path = write_compare_report(tmp_path, counts, results, rec.truth)
    page = Page(path.read_text())
    # every comparison figure but the gains: kalman-iq's are its dither phasor (its own Fig. 3),
    # the FIR has none
    assert {img["id"] for img in page.images} == {f"fig-0-{n}" for n in figures.COMPARE_FIGURES
                                                  if n != "cmp_gains"}
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert list(m) == ["kalman", "fir alone"]
    for col, name in enumerate(results):
        v = page.value("vs_truth.zero_lag_err_rms_pulses", column=col)
        assert v == pytest.approx(m[name]["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"],
                                  rel=1e-12)
    assert "<th>fir alone</th>" in path.read_text()
    with pytest.raises(InputError, match="no results"):
        write_compare_report(tmp_path, counts, {})


def test_bad_inputs_say_what_is_wrong(tmp_path):
    rec, counts, out = _record("static", 1.0)
    with pytest.raises(InputError, match=r"counts have shape \(10,\)"):
        write_report(tmp_path, counts[:10], out)
    with pytest.raises(InputError, match="truth has shape"):
        write_report(tmp_path, counts, out, rec.truth[:-1])
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(InputError, match="not a folder"):
        write_report(f, counts, out)


def test_missing_matplotlib_is_a_clear_error(tmp_path, monkeypatch, capsys):
    assert MISSING_MATPLOTLIB == 'the report needs matplotlib: pip install "rlgdemod[plot]"'
    code = "import sys; sys.modules['matplotlib'] = None\nimport rlgdemod.viz.figures\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode != 0 and MISSING_MATPLOTLIB in out.stderr
    code = ("import sys; sys.modules['matplotlib'] = None\n"
            "import numpy as np\n"
            "from rlgdemod import demodulate\n"
            "from rlgdemod.errors import InputError\n"
            "from rlgdemod.report.html import write_report\n"
            "c = np.zeros(6000, dtype=np.int64)\n"
            "try:\n"
            f"    write_report({str(tmp_path)!r}, c, demodulate(c, fs=4000.0, dither_hz=343.0))\n"
            "except InputError as e:\n"
            "    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == MISSING_MATPLOTLIB, out.stderr
    rec, counts, res = _record("static", 1.0)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    np.save(tmp_path / "c.npy", counts)
    assert main(["report", str(tmp_path / "c.npy"), "--fs", "4000", "-o", str(tmp_path / "r")]) == 2
    assert MISSING_MATPLOTLIB in capsys.readouterr().err


# --------------------------------------------------------------------------------------------------
# short records and other gains (the command: tests/cli/test_report.py)


def test_the_shortest_record_the_metrics_accept(tmp_path):
    """settle + 2 x delay + 64 samples: no Allan deviation at 1 s, a short lag search, no
    warning."""
    k = np.arange(1144)
    counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
    out = demodulate(counts, fs=4000.0)
    for truth in (0.3 * k, None):
        path = write_report(tmp_path / str(truth is None), counts, out, truth)
        assert len(Page(path.read_text()).images) == len(figures.FIGURES) - (truth is None)
    path = write_compare_report(tmp_path / "cmp", counts,
                                {"a": out, "b": demodulate(counts, fs=4000.0, method="fir")})
    assert Page(path.read_text()).images


def test_methods_without_gains_or_with_other_gains(tmp_path):
    """fir reports NaN gains (Fig. 3 is replaced by a sentence); notch's gains are c and rho."""
    rec, counts, _ = _record("fast_tracking", 1.0)
    fir = demodulate(counts, fs=rec.fs, method="fir")
    path = write_report(tmp_path / "fir", counts, fir, rec.truth)
    page = Page(path.read_text())
    assert "fig-0-gains" not in {img["id"] for img in page.images}
    assert 'id="fig-0-gains-none"' in path.read_text()
    notch = demodulate(counts, fs=rec.fs, method="notch")
    a = figure_data.gyro_data(counts, notch, rec.truth)
    fig, d = figures.make_figure("gains", a)
    assert d["names"] == ("c", "rho") and "c, rho" in fig.axes[0].get_title()
    results = {"fir": fir, "notch": notch, "kalman": demodulate(counts, fs=rec.fs)}
    path = write_compare_report(tmp_path / "cmp", counts, results, rec.truth)
    assert len(Page(path.read_text()).images) == len(figures.COMPARE_FIGURES)


# --------------------------------------------------------------------------------------------------
# the report says what it shows: the input's gyro names, kalman-iq's phasor as envelope and phase,
# no ARW read from a turning record, the paper's values as the paper's


def _section_text(page_text: str, fig_id: str) -> str:
    """The caption of figure ``fig_id`` (the text after its image, up to the next image)."""
    import re
    i = page_text.index(f'id="{fig_id}"')
    j = page_text.find("<img", i + 1)
    text = re.sub(r'src="[^"]*"', "", page_text[i:j if j > 0 else None])
    return re.sub(r"<[^>]+>", " ", text)


def test_the_report_names_the_gyros_as_the_input_does(tmp_path):
    pd = pytest.importorskip("pandas")
    rec = simulate("three_axes", seconds=3.0, seed=2)
    frame = pd.DataFrame({"time_s": np.arange(len(rec.counts)) / rec.fs,
                          **{f"counts_{g}": rec.counts[:, j] for j, g in enumerate("xyz")}})
    src = tmp_path / "rec.csv"
    frame.to_csv(src, index=False)
    assert main(["report", str(src), "--fs", "4000", "-o", str(tmp_path / "rep"), "-q"]) == 0
    text = (tmp_path / "rep" / "report.html").read_text()
    page = Page(text)
    assert [s for s in page.sections if s.startswith("gyro-")] == ["gyro-0", "gyro-1", "gyro-2"]
    for g in "xyz":
        assert f"Gyro {g}: figures" in text and f"(gyro {g})" in text
    assert "Axis" not in text and "axis 0" not in text.lower().replace("data-axis", "")


def test_kalman_iq_fig3_is_the_dithers_envelope_and_phase(tmp_path):
    rec, counts, out = _record("turntable", 3.0)
    a = figure_data.gyro_data(counts, out, rec.truth)
    d = figure_data.figure_data_gains(a)
    assert d["kind"] == "phasor" and d["carrier_hz"] == pytest.approx(rec.params["dither_hz"])
    # the envelope is the dither's amplitude, the simulator's, within a pulse once settled
    s0 = a.settle
    env = d["envelope_pulses"][s0:]
    assert np.median(env) == pytest.approx(rec.params["dither_pulses"], abs=1.0)
    # the phase against the nominal dither is steady: no offset from a dither it was given
    assert abs(d["frequency_offset_hz"]) < 0.01
    assert np.ptp(d["phase_deg"][s0:]) < 5.0
    fig = figures.plot_gains(d)
    title = fig.axes[0].get_title()
    assert title.startswith("Fig. 3 (kalman-iq): the dither's envelope and phase")
    assert "stripping gains" not in title and "pulses," not in title
    import matplotlib.pyplot as plt
    plt.close(fig)
    path = write_report(tmp_path, counts, out, rec.truth, pulse_arcsec=rec.params["pulse_arcsec"])
    caption = _section_text(path.read_text(), "fig-0-gains")
    assert "envelope" in caption and "phase" in caption and "w1" not in caption
    # a stripper's gains are still its gains
    kp = demodulate(counts, fs=rec.fs, method="kalman-paper", dither_hz=rec.params["dither_hz"])
    assert figure_data.figure_data_gains(figure_data.gyro_data(counts, kp))["kind"] == "gains"


def test_an_allan_arw_is_not_read_from_a_turning_record(tmp_path):
    pa = 0.466
    rec, counts, out = _record("turntable", 6.0)
    a = figure_data.gyro_data(counts, out, None, pulse_arcsec=pa)
    al = figure_data.figure_data_allan(a)
    assert al["turning"] and al["rate_std_1s_deg_per_h"] > 1e4  # steps of tens of deg/s
    assert set(al["arw_withheld"]) == {"zero_lag", "fir"}
    path = write_report(tmp_path / "turn", counts, out, pulse_arcsec=pa)
    text = path.read_text()
    caption = _section_text(text, "fig-0-allan")
    assert "The record turns" in caption and "no angle random walk is read" in caption
    assert "not angle random walks" in text  # the metrics' notes, beside the table's numbers
    # a record at rest: the ARW is read, and said
    rest, c2, o2 = _record("static", 6.0)
    al2 = figure_data.figure_data_allan(figure_data.gyro_data(c2, o2, None, pulse_arcsec=pa))
    assert not al2["turning"] and al2["arw_withheld"] == []
    path = write_report(tmp_path / "rest", c2, o2, pulse_arcsec=pa)
    caption = _section_text(path.read_text(), "fig-0-allan")
    assert "Angle random walk read at τ = 1 s: zero-lag" in caption and "turns" not in caption


def test_the_papers_reference_values_are_worded_as_the_papers(report):
    path, *_ = report
    text = path.read_text()
    assert "Paper:" not in text
    for fig_id, value in (("fig-0-raw", "±500 pulses"), ("fig-0-strip_error", "±1 pulse"),
                          ("fig-0-increment_error", "±2 pulses")):
        caption = _section_text(text, fig_id)
        assert "the seed paper reports" in caption.lower() and value in caption, fig_id
