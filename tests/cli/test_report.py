"""``rlgdemod report`` (rlgdemod.cli.report): the truth a simulated record carries, wrapped axes,
CSV input, errors as one line."""

import json
import re

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="the report needs matplotlib (the [plot] extra)")

from rlgdemod.cli.main import main  # noqa: E402
from rlgdemod.cli.simulate import write_record  # noqa: E402
from rlgdemod.sim.simulator import simulate  # noqa: E402


def test_cli_report_uses_the_truth_a_simulate_npz_carries(tmp_path, capsys):
    rec = simulate("radar_scan", seconds=1.5, seed=2, pulse_arcsec=0.5)
    write_record(rec, tmp_path / "rec.npz")
    assert main(["report", str(tmp_path / "rec.npz"), "--fs", "4000", "-o", str(tmp_path / "out"),
                 "--method", "kalman-paper", "--q3", "0.04"]) == 0
    assert "with truth" in capsys.readouterr().out
    text = (tmp_path / "out" / "report.html").read_text()
    assert 'id="fig-0-truth_error"' in text
    m = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert m["pulse_arcsec"] == 0.5  # from the file's parameters
    assert "vs_truth" in m["axes"][0]
    assert "<td>q3</td><td class=\"num\">0.04</td>" in text


def test_cli_report_three_wrapped_axes_and_a_truth_file(tmp_path):
    rec = simulate("three_axes", seconds=1.0, seed=2, counter_bits=16, counter_start=32767)
    assert rec.counts[0, 0] < 0  # the first reading has wrapped: the truth must follow
    write_record(rec, tmp_path / "rec.npz")
    np.save(tmp_path / "truth.npy", rec.truth)
    assert main(["report", str(tmp_path / "rec.npz"), "--fs", "4000", "--truth", str(tmp_path / "truth.npy"),
                 "--dither-hz", "343,379,411", "-o", str(tmp_path / "out"), "-q"]) == 0
    m = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert m["n_axes"] == 3
    for ax in m["axes"]:
        assert ax["vs_truth"]["zero_lag_err_rms_pulses"] < 5.0  # truth on the counter's scale


def test_cli_report_csv_without_truth_and_errors(tmp_path, capsys):
    rec = simulate("static", seconds=1.0, seed=2)
    np.savetxt(tmp_path / "c.csv", rec.counts, fmt="%d", header="counts", comments="")
    assert main(["report", str(tmp_path / "c.csv"), "--fs", "4000", "-o", str(tmp_path / "o"),
                 "--method", "lms", "--zero-lag", "on"]) == 0
    assert "without truth" in capsys.readouterr().out
    text = (tmp_path / "o" / "report.html").read_text()
    assert 'id="fig-0-truth_error"' not in text and "method lms" in text
    assert main(["report", str(tmp_path / "missing.npy"), "--fs", "4000", "-o", str(tmp_path / "o")]) == 2
    assert "no such file" in capsys.readouterr().err
    np.save(tmp_path / "short.npy", rec.counts[:200])
    assert main(["report", str(tmp_path / "short.npy"), "--fs", "4000", "-o", str(tmp_path / "o")]) == 2
    assert "needs at least 0.1 s of record" in capsys.readouterr().err  # to find the dither
    assert main(["report", str(tmp_path / "short.npy"), "--fs", "4000", "-o", str(tmp_path / "o"),
                 "--dither-hz", "343"]) == 2
    assert "too short" in capsys.readouterr().err



def test_cli_report_truth_of_another_length_or_from_a_csv(tmp_path, capsys):
    rec = simulate("turntable", seconds=2.0, seed=2)
    np.save(tmp_path / "c.npy", rec.counts)
    np.save(tmp_path / "t.npy", rec.truth[:-5])  # streamed: its shape is checked first
    assert main(["report", str(tmp_path / "c.npy"), "--fs", "4000", "--truth",
                 str(tmp_path / "t.npy"), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert f"{tmp_path / 't.npy'} has {rec.truth.size - 5} samples but {tmp_path / 'c.npy'}" in err
    np.savetxt(tmp_path / "t.csv", rec.truth, header="truth", comments="")  # read whole
    assert main(["report", str(tmp_path / "c.npy"), "--fs", "4000", "--truth",
                 str(tmp_path / "t.csv"), "-o", str(tmp_path / "o"), "-q"]) == 0
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert m["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 5.0

# --------------------------------------------------------------------------------------------------
# the streamed report (the record on disk, read a block at a time) against the in-memory one


_NUMBER = re.compile(r"[-+−]?\d+(?:[.,]\d+)*(?:e[-+]?\d+)?")


def _page_text(path) -> str:
    """The page without its images and its time of writing."""
    text = re.sub(r"data:image/png;base64,[A-Za-z0-9+/=]+", "", path.read_text())
    return re.sub(r"Written by rlgdemod .*? on [^.]*\.", "", text)


def _floats_close(a, b, path=""):
    """Every number of two metrics dicts within 1e-9 relative (ints, strings, None equal)."""
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _floats_close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            _floats_close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-300), path
    else:
        assert a == b, path


@pytest.mark.parametrize("scenario, seconds, gyros", [
    ("turntable", 20.0, 1),
    pytest.param("three_axes", 18.0, 3, marks=pytest.mark.slow)])
def test_streamed_report_shows_the_in_memory_reports_numbers(tmp_path, monkeypatch, scenario,
                                                             seconds, gyros):
    """``rlgdemod report`` streams the record through the demodulator onto disk in chunks and
    reads it back a block at a time; ``write_report`` on the whole record in memory (the old
    path: one demodulate() call, arrays) must give every number of metrics.json and of the
    page (tables, captions, summary) to 1e-9. Chunks, views and thinning are made small here so
    that a short record goes through each of them many times."""
    import rlgdemod.cli.report as cli_report
    from rlgdemod import demodulate
    from rlgdemod.core.counter import CounterUnwrapper, truth_on_counter_scale
    from rlgdemod.metrics import kernels
    from rlgdemod.report.html import write_report

    rec = simulate(scenario, seconds=seconds, seed=5)
    write_record(rec, tmp_path / "rec.npz")
    monkeypatch.setattr(cli_report, "_CHUNK", 5000)  # demodulated and stored 5000 at a time
    # slices longer than the kernels' own blocks (at most 65537 samples) stay on disk
    monkeypatch.setattr(kernels, "VIEW_ABOVE_SAMPLES", 70_000)
    assert main(["report", str(tmp_path / "rec.npz"), "-o", str(tmp_path / "new"), "-q"]) == 0

    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    result = demodulate(counts, fs=rec.fs)
    truth = truth_on_counter_scale(rec.truth, counts[:1], rec.counter_bits)
    names = None if gyros == 1 else ["0", "1", "2"]
    new = json.loads((tmp_path / "new" / "metrics.json").read_text())
    write_report(tmp_path / "old", counts, result, truth, pulse_arcsec=new["pulse_arcsec"],
                 gyro_names=names)
    old = json.loads((tmp_path / "old" / "metrics.json").read_text())
    assert new["n_axes"] == gyros and "vs_truth" in new["axes"][0]
    _floats_close(old, new)

    old_page = _page_text(tmp_path / "old" / "report.html")
    new_page = _page_text(tmp_path / "new" / "report.html")
    # the page's every number (the settings table lists the input file, the title its name)
    body = (lambda t: t[t.index('<section id="summary"'):t.index('<h3>Evaluation and report')])
    a, b = _NUMBER.findall(body(old_page)), _NUMBER.findall(body(new_page))
    assert len(a) == len(b) > 200
    for x, y in zip(a, b):
        fx, fy = (float(v.replace("−", "-").replace(",", "")) for v in (x, y))
        assert fy == pytest.approx(fx, rel=1e-9, abs=1e-12), (x, y)
    assert _NUMBER.sub("#", body(old_page)) == _NUMBER.sub("#", body(new_page))


def test_streamed_report_without_truth_shows_the_in_memory_numbers(tmp_path, monkeypatch):
    """Without a truth the residual dither is measured against the FIR aligned by its delay: the
    report streamed in chunks of 3001 samples and read back a block at a time gives the in-memory
    report's numbers."""
    import rlgdemod.cli.report as cli_report
    from rlgdemod import demodulate
    from rlgdemod.core.counter import CounterUnwrapper
    from rlgdemod.report.html import write_report

    rec = simulate("turntable", seconds=12.0, seed=6)
    counts = CounterUnwrapper(rec.counter_bits).process(rec.counts)
    np.save(tmp_path / "c.npy", counts)
    monkeypatch.setattr(cli_report, "_CHUNK", 3001)
    assert main(["report", str(tmp_path / "c.npy"), "--fs", str(rec.fs), "-o",
                 str(tmp_path / "new"), "-q"]) == 0
    new = json.loads((tmp_path / "new" / "metrics.json").read_text())
    write_report(tmp_path / "old", counts, demodulate(counts, fs=rec.fs),
                 pulse_arcsec=new["pulse_arcsec"])
    old = json.loads((tmp_path / "old" / "metrics.json").read_text())
    assert new["axes"][0]["dither"]["reference"] == "aligned_fir"
    assert "zero_lag_residual_amplitude_pulses" in new["axes"][0]["dither"]
    _floats_close(old, new)


def test_cli_report_bridges_the_gaps_a_time_column_gives(tmp_path, capsys):
    # without --time-column a record's missing samples are jumps (the dither's phase lost), with it
    # they are bridged as demod bridges them, and the report says so
    rec = simulate("dropped_samples", seconds=3.0, seed=3)
    write_record(rec, tmp_path / "rec.npz")
    rms = {}
    for name, extra in (("blind", []), ("bridged", ["--time-column", "sample_numbers"])):
        assert main(["report", str(tmp_path / "rec.npz"), "-o", str(tmp_path / name), "-q",
                     *extra]) == 0
        m = json.loads((tmp_path / name / "metrics.json").read_text())
        rms[name] = (m["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"],
                     m["axes"][0]["vs_fir"]["zero_lag_err_std_pulses"])
    # against the truth and against the FIR (its pairs across a gap left out)
    assert min(rms["blind"]) > 5.0 and max(rms["bridged"]) < 0.3, rms
    text = (tmp_path / "bridged" / "report.html").read_text()
    assert re.search(r"time_column</td><td>sample_numbers: \d+ missing samples bridged", text)
    capsys.readouterr()
    # a time column the record does not have: one line, exit status 2
    assert main(["report", str(tmp_path / "rec.npz"), "-o", str(tmp_path / "x"),
                 "--time-column", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope" in err[0], err
