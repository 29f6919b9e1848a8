"""rlgdemod.metrics.comparison and `rlgdemod compare`: one row per method, the same scoring, errors as one line."""

import json

import numpy as np
import pytest

from rlgdemod.cli import main as cli_main
from rlgdemod.metrics.comparison import DEFAULT_ROWS, compare, parse_label, simulated_pickoff
from rlgdemod.errors import InputError
from rlgdemod.sim.simulator import simulate


@pytest.fixture(scope="module")
def record():
    return simulate("fast_tracking", 1.5, seed=1)


def test_every_default_row_and_the_pickoff_rows(record):
    t = compare(record, pickoff=simulated_pickoff(record), time_cost=False)
    labels = [r["method"] for r in t.rows]
    assert labels == list(DEFAULT_ROWS) + ["kalman/pickoff", "lms/pickoff", "rls/pickoff"]
    assert t.reference == "truth"
    by = {r["method"]: r for r in t.rows}
    assert by["fir"]["lag_samples"] == pytest.approx(40.0, abs=0.05)
    assert by["integer-period"]["lag_samples"] == pytest.approx(4000 / 343 / 2, abs=0.1)
    for label in ("kalman", "lms", "rls", "notch+zl", "rls/pickoff"):
        assert abs(by[label]["lag_samples"]) < 0.1, label
        assert by[label]["err_rms_pulses"] < 2.0, label
    assert by["fir"]["err_rms_pulses"] > 100  # 40 samples late on a 31 deg/s sine
    assert all(r["cost_ns_per_sample"] is None for r in t.rows)
    text = t.format()
    assert "err RMS pulses" in text and "cost ns/sample" in text and "rls/pickoff" in text


def test_cost_is_measured_and_without_truth_the_aligned_fir_is_the_reference(record):
    t = compare(record.counts, counter_bits=record.counter_bits, methods="fir,kalman,lms")
    assert t.reference == "aligned_fir"
    assert all(r["cost_ns_per_sample"] > 0 for r in t.rows)
    assert t.rows[0]["lag_samples"] == pytest.approx(40.0, abs=0.05)


def test_cost_column_times_the_reported_configuration_without_tuning_again(monkeypatch):
    # The accuracy run tunes kalman-iq once on the whole record; rebuilding it to be timed must not
    # tune again: on a static record a tuning of the start alone keeps iq_q_body at the
    # manoeuvre-safe floor, and a different core from the one whose accuracy is reported would be
    # timed.
    import rlgdemod.methods.kalman_iq as iqkf
    from rlgdemod.methods.registry import IQ_TUNED_KEYS

    tunings, designs = [], []
    real_tune, real_design = iqkf.tune_iqkf, iqkf.design_iqkf

    def counting_tune(*args, **kwargs):
        tunings.append(kwargs.get("starts"))  # the windows tuned on, for a failure message
        return real_tune(*args, **kwargs)

    def recording_design(*args, **kwargs):
        designs.append(kwargs)
        return real_design(*args, **kwargs)

    monkeypatch.setattr(iqkf, "tune_iqkf", counting_tune)
    monkeypatch.setattr(iqkf, "design_iqkf", recording_design)
    t = compare(simulate("static", 1.5, seed=1), methods=["kalman-iq"])
    assert t.rows[0]["cost_ns_per_sample"] > 0
    assert len(tunings) == 1
    used = t.results["kalman-iq"].settings[0]
    timed = designs[-1]  # the cost column's core is designed last
    assert {k: timed[k] for k in IQ_TUNED_KEYS} == {k: used[k] for k in IQ_TUNED_KEYS}


def test_cost_of_a_measured_period_times_the_period_measured(record, monkeypatch):
    from rlgdemod.methods import registry as _methods

    measured = []
    real_measure = _methods.measure_dither_hz

    def counting_measure(counts, fs):
        measured.append(len(counts))
        return real_measure(counts, fs)

    monkeypatch.setattr(_methods, "measure_dither_hz", counting_measure)
    t = compare(record, methods=["integer-period"], period_samples="measure")
    assert t.rows[0]["cost_ns_per_sample"] > 0
    assert measured == [record.counts.shape[0]]  # on the whole record, once: not again for the cost
    assert t.results["integer-period"].settings[0]["period_samples_used"] == \
        pytest.approx(4000 / 343, rel=1e-3)


def test_labels():
    assert parse_label("notch+zl") == ("notch", True, False)
    for bad, match in (("fir+zl", "no stripper"), ("notch/pickoff", "no pickoff"),
                       ("magic", "unknown method 'magic'")):
        with pytest.raises(InputError, match=match):
            parse_label(bad)
    with pytest.raises(InputError, match="needs a pickoff"):
        compare(simulate("static", 1.0, seed=0), methods=["lms/pickoff"], time_cost=False)


def test_plot_writes_a_figure(record, tmp_path):
    pytest.importorskip("matplotlib")
    t = compare(record, methods=["fir", "kalman"], time_cost=False)
    t.plot(tmp_path / "errors.png")
    assert (tmp_path / "errors.png").stat().st_size > 1000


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
    rc = cli_main(["compare", str(tmp_path / "c.npy"), "--truth", str(tmp_path / "t.npy"),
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


def test_cli_demod_takes_the_new_methods(tmp_path):
    rec = simulate("static", 0.5, seed=3)
    np.save(tmp_path / "c.npy", rec.counts)
    rc = cli_main(["demod", str(tmp_path / "c.npy"), "-o", str(tmp_path / "o.npz"), "-q",
                   "--method", "rls", "--zero-lag", "on", "--rls-lambda", "0.9",
                   "--counter-bits", "32"])
    assert rc == 0
    with np.load(tmp_path / "o.npz") as z:
        assert json.loads(str(z["settings"]))[0]["rls_lambda"] == 0.9


def test_cli_compare_report_overlays_the_methods(tmp_path, capsys):
    rc = cli_main(["compare", "fast_tracking", "--seconds", "1.5", "--methods",
                   "kalman-iq,kalman,fir", "--no-cost", "--report", str(tmp_path / "rep")])
    assert rc == 0
    out = capsys.readouterr().out
    assert "kalman-iq" in out and "report:" in out
    html = (tmp_path / "rep" / "report.html").read_text()
    for label in ("kalman-iq", "kalman", "fir"):
        assert label in html
    assert html.count("data:image/png;base64,") >= 3
