"""``rlgdemod compare`` (rlgdemod.cli.compare): a scenario or a file, JSON, plot and report,
errors as one line."""

import json

import numpy as np
import pytest

from rlgdemod.cli import main as cli_main
from rlgdemod.sim.simulator import simulate


def test_cli_compare_scenario_json_and_plot(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    rc = cli_main(["compare", "static", "--seconds", "1", "--methods", "fir,kalman,rls+zl",
                   "--json", "--no-cost", "--plot", str(tmp_path / "e.png")])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["method"] for r in out["rows"]] == ["fir", "kalman", "rls+zl"]
    assert (tmp_path / "e.png").exists()


def test_cli_compare_file_with_truth(tmp_path, capsys):
    rec = simulate("slow_tracking", 1.0, seed=2)
    np.save(tmp_path / "c.npy", rec.counts)
    np.save(tmp_path / "t.npy", rec.truth)
    rc = cli_main(["compare", str(tmp_path / "c.npy"), "--fs", "4000", "--truth", str(tmp_path / "t.npy"),
                   "--counter-bits", str(rec.counter_bits), "--methods", "fir,notch+zl",
                   "--no-cost"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "errors against the truth" in text and "notch+zl" in text


@pytest.mark.parametrize("argv, match", [
    (["compare", "nosuch"], "neither a scenario"),
    (["compare", "static", "--methods", "lms+zq"], "unknown method 'lms\\+zq'"),
    (["compare", "static", "--truth", "t.npy"], "--truth and --pickoff are for a FILE"),
    (["compare", "static", "--lms-mu", "-1", "--methods", "lms"], "lms_mu"),
])
def test_cli_errors_are_one_line_exit_2(argv, match, capsys):
    assert cli_main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("rlgdemod: error:")
    import re
    assert re.search(match, err), err


def test_cli_compare_report_overlays_the_methods(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    rc = cli_main(["compare", "fast_tracking", "--seconds", "1.5", "--methods",
                   "kalman-iq,kalman,fir", "--no-cost", "--report", str(tmp_path / "rep")])
    assert rc == 0
    out = capsys.readouterr().out
    assert "kalman-iq" in out and "report:" in out
    html = (tmp_path / "rep" / "report.html").read_text()
    for label in ("kalman-iq", "kalman", "fir"):
        assert label in html
    assert html.count("data:image/png;base64,") >= 3
