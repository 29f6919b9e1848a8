"""rlgdemod.metrics.comparison: one row per method, the same scoring (`rlgdemod compare`: tests/cli)."""

import pytest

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
    t = compare(record.counts, fs=record.fs, counter_bits=record.counter_bits, methods="fir,kalman,lms")
    assert t.reference == "aligned_fir"
    assert all(r["cost_ns_per_sample"] > 0 for r in t.rows)
    assert t.rows[0]["lag_samples"] == pytest.approx(40.0, abs=0.05)


def test_cost_column_times_the_reported_configuration_without_tuning_again(monkeypatch):
    # The accuracy run tunes kalman-iq once on the whole record; rebuilding it to be timed must not
    # tune again: on a static record a tuning of the start alone keeps iq_q_body at the
    # manoeuvre-safe floor, and a different core from the one whose accuracy is reported would be
    # timed.
    import rlgdemod.methods.kalman_iq as iqkf
    import rlgdemod.methods.kalman_iq_tuning as tuning
    from rlgdemod.methods.registry import IQ_TUNED_KEYS

    tunings, designs = [], []
    real_tune, real_design = tuning.tune_iqkf, iqkf.design_iqkf

    def counting_tune(*args, **kwargs):
        tunings.append(kwargs.get("starts"))  # the windows tuned on, for a failure message
        return real_tune(*args, **kwargs)

    def recording_design(*args, **kwargs):
        designs.append(kwargs)
        return real_design(*args, **kwargs)

    monkeypatch.setattr(tuning, "tune_iqkf", counting_tune)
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
    from rlgdemod.viz import figures

    t = compare(record, methods=["fir", "kalman"], time_cost=False)
    figures.save_figure(figures.plot_comparison_errors(t), tmp_path / "errors.png")
    assert (tmp_path / "errors.png").stat().st_size > 1000


