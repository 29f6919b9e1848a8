"""The report's figures drawn in a child process (rlgdemod.viz.drawing): the same bytes as drawn
here, errors raised as here, and a child that dies costs nothing but time."""

from __future__ import annotations

import re
import sys

import pytest

pytest.importorskip("matplotlib", reason="the figures need matplotlib (the [plot] extra)")

from rlgdemod import demodulate  # noqa: E402
from rlgdemod.core.counter import CounterUnwrapper  # noqa: E402
from rlgdemod.metrics.evaluation import evaluate  # noqa: E402
from rlgdemod.report import html  # noqa: E402
from rlgdemod.sim.simulator import simulate  # noqa: E402
from rlgdemod.viz import drawing, figure_data, figures  # noqa: E402

needs_python = pytest.mark.skipif(not sys.executable, reason="no sys.executable to start a child")


@pytest.fixture(scope="module")
def record():
    rec = simulate("turntable", seconds=3.0, seed=4)
    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    out = demodulate(counts, fs=rec.fs)
    return rec, counts, out


@pytest.fixture(scope="module")
def figure_inputs(record):
    rec, counts, out = record
    m = evaluate(out, rec.truth, counts=counts, pulse_arcsec=rec.params["pulse_arcsec"])
    a = figure_data.gyro_data(counts, out, rec.truth, metrics=m)
    return {name: figures.FIGURES[name][1](a) for name in ("raw", "allan", "truth_error")}


@needs_python
def test_a_child_draws_the_bytes_drawn_here(figure_inputs):
    with drawing.Drawer(apart=True) as drawer:
        assert drawer.apart
        handles = {name: drawer.submit(name, data) for name, data in figure_inputs.items()}
        got = {name: h.result() for name, h in handles.items()}
    for name, data in figure_inputs.items():
        png, size = drawing.draw_png(name, data)
        assert got[name][1] == size
        assert got[name][0] == png, name


@needs_python
def test_a_figure_that_fails_in_the_child_raises_as_here(figure_inputs):
    with drawing.Drawer(apart=True) as drawer:
        bad = drawer.submit("raw", {})
        with pytest.raises(KeyError):
            bad.result()
        good = drawer.submit("raw", figure_inputs["raw"])  # the child goes on after an error
        assert good.result()[0] == drawing.draw_png("raw", figure_inputs["raw"])[0]
        assert drawer.apart


@needs_python
def test_a_child_that_dies_leaves_every_figure_drawn_here(figure_inputs):
    data = figure_inputs["allan"]
    want = drawing.draw_png("allan", data)
    with drawing.Drawer(apart=True) as drawer:
        first = [drawer.submit("allan", data) for _ in range(2)]
        drawer._children[0].proc.kill()  # killed with a figure pending, or just after drawing it
        later = [drawer.submit("allan", data) for _ in range(3)]
        assert all(h.result() == want for h in first + later)
        drawer._children[1].proc.kill()
        last = [drawer.submit("allan", data) for _ in range(2)]
        assert all(h.result() == want for h in last)


def test_a_short_record_is_drawn_here():
    with drawing.Drawer(apart=False) as drawer:
        assert not drawer.apart


@needs_python
def test_the_report_is_the_same_page_drawn_apart_or_here(record, tmp_path, monkeypatch):
    rec, counts, out = record
    apart = []

    class Spy(drawing.Drawer):
        def __exit__(self, *exc):
            apart.append(self.apart)
            super().__exit__(*exc)

    monkeypatch.setattr(html, "Drawer", Spy)
    pages = []
    for threshold in (1 << 62, 0):  # drawn here, then every figure in the child
        monkeypatch.setattr(html, "DRAW_APART_FROM_SAMPLES", threshold)
        folder = tmp_path / str(threshold)
        html.write_report(folder, counts, out, rec.truth, pulse_arcsec=rec.params["pulse_arcsec"])
        page = (folder / "report.html").read_bytes()
        pages.append(re.sub(rb"\d{4}-\d\d-\d\d \d\d:\d\d", b"(when)", page))  # the minute it ran
    assert apart == [False, True]
    assert pages[0] == pages[1]
    assert pages[0].count(b"data:image/png;base64,") >= 8


@needs_python
def test_the_child_draws_with_the_callers_matplotlib_settings(figure_inputs):
    import matplotlib

    data = figure_inputs["raw"]
    plain = drawing.draw_png("raw", data)
    with matplotlib.rc_context({"lines.linewidth": 3.5, "axes.facecolor": "#ffeedd"}):
        styled = drawing.draw_png("raw", data)
        with drawing.Drawer(apart=True) as drawer:
            got = drawer.submit("raw", data).result()
    assert styled[0] != plain[0]
    assert got == styled
