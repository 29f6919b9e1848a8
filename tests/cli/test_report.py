"""``rlgdemod report`` (rlgdemod.cli.report): the truth a simulated record carries, wrapped axes,
CSV input, errors as one line."""

import json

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
