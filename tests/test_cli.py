"""The rlgdemod command: demod end to end, and every error as one line with a non-zero exit."""

import subprocess
import sys

import numpy as np
import pytest

import rlgdemod
from rlgdemod.cli import main
from conftest import dithered_record


def run(*args):
    r = subprocess.run([sys.executable, "-m", "rlgdemod.cli", *map(str, args)],
                       capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


@pytest.fixture
def recording(tmp_path):
    counts, truth = dithered_record(seconds=1.0, rate=2.0, seed=21)
    p = tmp_path / "rec.npy"
    np.save(p, counts)
    return p, counts


def test_demod_npy_to_npz_matches_python(tmp_path, recording):
    p, counts = recording
    out = tmp_path / "out.npz"
    code, stdout, stderr = run("demod", p, "-o", out, "--chunk-samples", "777")
    assert code == 0, stderr
    assert "4000 samples" in stdout and stderr == ""  # no progress bar in a pipe
    z = np.load(out)
    np.testing.assert_array_equal(z["zero_lag"], rlgdemod.demodulate(counts).zero_lag)
    assert z["zero_lag"].shape == counts.shape


@pytest.mark.parametrize("flags, kwargs", [
    # everything given: the chunking cannot matter; force a short first chunk (4 s + 512 samples)
    (["--method", "kalman-paper", "--dither-hz", "343", "--configure-samples", "0"],
     dict(method="kalman-paper", dither_hz=343.0)),
    # configured from the data: the whole record is in the first chunk, as demodulate() sees it
    ([], {}),
])
def test_demod_in_many_chunks_equals_one_pass(tmp_path, flags, kwargs):
    counts, _ = dithered_record(seconds=6.0, rate=2.0, seed=22)
    p = tmp_path / "rec.npy"
    np.save(p, counts)
    whole = rlgdemod.demodulate(counts, **kwargs)
    for ext in (".npz", ".csv"):
        out = tmp_path / ("out" + ext)
        assert main(["demod", str(p), "-o", str(out), "-q", "--chunk-samples", "777", *flags]) == 0
        zl = (np.load(out)["zero_lag"] if ext == ".npz"
              else np.loadtxt(out, delimiter=",", skiprows=2)[:, 0])
        np.testing.assert_array_equal(zl, whole.zero_lag)


def test_demod_settings_and_per_axis_lists(tmp_path):
    a, _ = dithered_record(seconds=0.5, dither_hz=343.0, seed=1)
    b, _ = dithered_record(seconds=0.5, dither_hz=411.0, seed=2)
    p = tmp_path / "two.npy"
    np.save(p, np.stack([a, b], axis=1))
    out = tmp_path / "two.csv"
    assert main(["demod", str(p), "-o", str(out), "-q", "--method", "kalman-paper",
                 "--dither-hz", "343,411", "--fir-stop-hz", "310,380", "--q3", "0.1"]) == 0
    rows = np.loadtxt(out, delimiter=",", skiprows=2)
    assert rows.shape == (2000, 10)
    ref = rlgdemod.demodulate(b, method="kalman-paper", dither_hz=411.0, fir_stop_hz=380.0, q3=0.1)
    np.testing.assert_array_equal(rows[:, 5], ref.zero_lag)
    assert out.read_text().splitlines()[1].startswith("zero_lag_0,fir_0,stripped_0,w1_0,w2_0")


@pytest.mark.parametrize("args, words", [
    (["demod", "missing.npy", "-o", "o.npz"], "missing.npy: no such file"),
    (["demod", "{rec}", "-o", "{tmp}/nodir/o.npz"], "does not exist"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "-5"], "fs must be a positive"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "500", "--dither-hz", "343"], "fs/2"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "500"], "no clear dither line"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--q1", "0.1"], "unknown setting(s) q1 for method 'kalman-iq'"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fir-taps", "80"], "odd"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--q1", "abc"], "not a number"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--method", "magic"], "unknown method"),
    (["demod", "{rec}"], "required"),
    (["nonsense"], "invalid choice"),
])
def test_errors_are_one_line_and_nonzero(tmp_path, recording, args, words):
    p, _ = recording
    args = [a.format(rec=p, tmp=tmp_path) for a in args]
    code, stdout, stderr = run(*args)
    assert code != 0
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert words in lines[0]
    assert "Traceback" not in stderr


def test_truncated_raw_and_nan_csv_from_the_command_line(tmp_path):
    raw = tmp_path / "r.i16"
    raw.write_bytes(b"\x01\x00\x02")
    code, _, err = run("demod", raw, "-o", tmp_path / "o.npz")
    assert code == 2 and "truncated" in err and len(err.strip().splitlines()) == 1
    c = tmp_path / "n.csv"
    c.write_text("counts\n" + "1\n" * 50 + "nan\n" + "1\n" * 50)
    code, _, err = run("demod", c, "-o", tmp_path / "o.npz")
    assert code == 2 and "sample 50 is nan" in err


def test_demo_prints_the_paper_table_and_writes_its_reports(tmp_path):
    code, stdout, stderr = run("demo", "--seconds", "3", "--report", tmp_path / "demo")
    assert code == 0, stderr
    assert "10 ms increment error" in stdout and "FIR delay: 40 samples = 10 ms" in stdout
    assert "kalman-iq" in stdout and "kalman-paper" in stdout
    for sub in ("kalman-iq", "kalman-paper", "compare"):
        assert (tmp_path / "demo" / sub / "report.html").stat().st_size > 10_000


def test_every_setting_has_a_flag():
    from rlgdemod._methods import REGISTRY
    from rlgdemod.cli import _SETTING_HELP
    from rlgdemod.design import DEFAULT_FILTER_SETTINGS

    method_settings = set().union(*(m.settings for m in REGISTRY.values()))
    assert set(_SETTING_HELP) == set(DEFAULT_FILTER_SETTINGS) | method_settings


def test_simulate_demod_evaluate_chain_three_axes(tmp_path):
    rec = tmp_path / "three.npz"
    out = tmp_path / "three_out.npz"
    assert main(["simulate", "three_axes", "--seconds", "2", "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "-o", str(out), "-q", "--dither-hz", "343,379,411",
                 "--fir-stop-hz", "310,310,310"]) == 0
    code, stdout, stderr = run("evaluate", out, "--truth", rec)
    assert code == 0, stderr
    assert "axis 2" in stdout and "zero_lag_err_rms" in stdout


def test_csv_output_evaluates_without_extra_flags(tmp_path, recording):
    p, _ = recording
    out = tmp_path / "o.csv"
    assert main(["demod", str(p), "-o", str(out), "-q"]) == 0
    code, stdout, stderr = run("evaluate", out)
    assert code == 0, stderr
    assert "strip_err_std" in stdout


def test_progress_bar_on_a_terminal_only(tmp_path, recording):
    # A pseudo-terminal on stderr gets the bar; a pipe (the other tests) gets nothing.
    import os
    import pty

    p, _ = recording
    out = tmp_path / "o.npz"
    pid, fd = pty.fork()
    if pid == 0:  # child: stderr is the terminal
        os.execv(sys.executable, [sys.executable, "-m", "rlgdemod.cli", "demod", str(p), "-o",
                                  str(out), "--chunk-samples", "500"])
    chunks = []
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    _, status = os.waitpid(pid, 0)
    text = b"".join(chunks).decode(errors="replace")
    assert os.waitstatus_to_exitcode(status) == 0, text
    assert "100.0%" in text and "samples/s" in text


def test_demod_and_report_take_the_same_input_and_method_flags():
    from rlgdemod.cli import build_parser

    parser = build_parser()
    flags = {}
    for name in ("demod", "report"):
        sub = parser._subparsers._group_actions[0].choices[name]
        flags[name] = {o for a in sub._actions for o in a.option_strings}
    shared = {"--fs", "--format", "--column", "--counter-bits", "--method", "--zero-lag"}
    assert shared <= flags["demod"] and shared <= flags["report"]
    a = parser.parse_args(["report", "x.npy", "-o", "d"])
    b = parser.parse_args(["demod", "x.npy", "-o", "o.npz"])
    assert a.method is None and b.method is None  # both: the package's default method


def test_wrapped_simulated_truth_is_put_on_the_counts_scale(tmp_path):
    # A 16-bit counter whose first reading has wrapped: evaluate and compare align the truth by
    # whole counter turns, as the report does, instead of reporting 65536 pulses of error.
    rec = tmp_path / "cw.npz"
    assert main(["simulate", "counter_wrap", "--seconds", "2", "--set", "counter_start=40000",
                 "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "-o", str(tmp_path / "o.npz"), "-q"]) == 0
    code, out, err = run("evaluate", tmp_path / "o.npz", "--truth", rec, "--json")
    assert code == 0, err
    import json as _json

    rms = _json.loads(out)["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"]
    assert rms < 0.5
    code, out, err = run("compare", rec, "--truth", rec, "--methods", "kalman-iq", "--no-cost",
                         "--json")
    assert code == 0, err
    assert _json.loads(out)["rows"][0]["err_rms_pulses"] < 0.5


def test_output_over_the_input_is_refused_and_the_input_kept(tmp_path):
    counts, _ = dithered_record(seconds=1.0, seed=3)
    p = tmp_path / "c.csv"
    p.write_text("counts\n" + "".join(f"{c}\n" for c in counts))
    before = p.read_text()
    code, _, err = run("demod", p, "-o", p)
    assert code == 2 and "overwrite the input" in err
    assert p.read_text() == before


@pytest.mark.parametrize("args, words", [
    (["--counter-bits", "0"], "counter_bits must be a whole number from 2 to 64"),
    (["--counter-bits", "32"], "wider than the file's 16-bit samples"),
])
def test_counter_width_that_cannot_be_right_is_refused(tmp_path, args, words):
    raw = tmp_path / "r.i16"
    np.arange(5000, dtype="<i2").tofile(raw)
    code, _, err = run("demod", raw, "-o", tmp_path / "o.npz", "--dither-hz", "343", *args)
    assert code == 2 and words in err


@pytest.mark.parametrize("flags, words", [
    (["--method", "notch", "--notch-bandwidth-hz", "2000", "--dither-hz", "343"],
     "method 'notch' cannot run with these settings"),
    (["--iq-r", "1e300", "--dither-hz", "343"], "method 'kalman-iq' cannot run"),
    (["--bp-stop-db", "1e6", "--method", "kalman-paper", "--dither-hz", "343"],
     "band-pass cannot be designed"),
    (["--method", "lms", "--lms-mu", "1", "--dither-hz", "343"], "'lms' diverged"),
    (["--fir-taps", "3", "--dither-hz", "343", "--method", "kalman-paper"],
     "attenuates the dither at 343 Hz by only"),
    (["--method", "rls", "--rls-p0", "1e300", "--dither-hz", "343"], "rls_p0 (axis 0) must be at most"),
])
def test_settings_that_break_a_method_are_user_errors(tmp_path, recording, flags, words):
    # never an internal error (exit 3), never NaN or garbage written with exit 0
    p, _ = recording
    out = tmp_path / "o.npz"
    code, _, err = run("demod", p, "-o", out, *flags)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_simulate_set_of_a_fixed_argument_is_a_user_error(tmp_path):
    code, _, err = run("simulate", "static", "--set", "seconds=5", "-o", tmp_path / "x.npz")
    assert code == 2 and "give --seconds" in err


def test_reset_forgets_what_the_data_configured():
    a, _ = dithered_record(seconds=2.0, dither_hz=343.0, seed=1)
    b, truth_b = dithered_record(seconds=2.0, dither_hz=560.0, seed=2)
    d = rlgdemod.Demodulator(fs=4000.0)
    d.process(a)
    d.reset()
    again = d.process(b)
    fresh = rlgdemod.Demodulator(fs=4000.0).process(b)
    np.testing.assert_array_equal(again.zero_lag, fresh.zero_lag)
    assert abs(again.settings[0]["autoconfig"]["dither_hz_found"] - 560.0) < 0.1
