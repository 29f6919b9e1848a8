"""The rlgdemod command: demod end to end, and every error as one line with a non-zero exit."""

import importlib.util
import json
import subprocess
import sys

import numpy as np
import pytest

import rlgdemod
from rlgdemod.cli.main import main
from rlgdemod.sim.simulator import simulate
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
    code, stdout, stderr = run("demod", "--fs", "4000", p, "-o", out, "--chunk-samples", "777")
    assert code == 0, stderr
    assert "4000 samples" in stdout and stderr == ""  # no progress bar in a pipe
    z = np.load(out)
    np.testing.assert_array_equal(z["zero_lag"], rlgdemod.demodulate(counts, fs=4000.0).zero_lag)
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
    whole = rlgdemod.demodulate(counts, fs=4000.0, **kwargs)
    for ext in (".npz", ".csv"):
        out = tmp_path / ("out" + ext)
        assert main(["demod", str(p), "--fs", "4000", "-o", str(out), "-q", "--chunk-samples", "777", *flags]) == 0
        if ext == ".npz":
            np.testing.assert_array_equal(np.load(out)["zero_lag"], whole.zero_lag)
        else:  # time_s, zero_lag_pulses, to 0.001 pulse
            zl = np.loadtxt(out, delimiter=",", skiprows=1)[:, 1]
            np.testing.assert_allclose(zl, whole.zero_lag, rtol=0, atol=5e-4 + 1e-9)


def test_demod_settings_and_per_axis_lists(tmp_path):
    a, _ = dithered_record(seconds=0.5, dither_hz=343.0, seed=1)
    b, _ = dithered_record(seconds=0.5, dither_hz=411.0, seed=2)
    p = tmp_path / "two.npy"
    np.save(p, np.stack([a, b], axis=1))
    out = tmp_path / "two.csv"
    assert main(["demod", str(p), "--fs", "4000", "-o", str(out), "-q", "--method", "kalman-paper",
                 "--dither-hz", "343,411", "--fir-stop-hz", "310,380", "--q3", "0.1",
                 "--csv-columns", "all"]) == 0
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    assert rows.shape == (2000, 1 + 2 * 7)  # time, then each quantity for gyros 0 and 1
    ref = rlgdemod.demodulate(b, fs=4000.0, method="kalman-paper", dither_hz=411.0, fir_stop_hz=380.0, q3=0.1)
    np.testing.assert_allclose(rows[:, 2], ref.zero_lag, rtol=0, atol=5e-4 + 1e-9)
    assert out.read_text().splitlines()[0].startswith(
        "time_s,zero_lag_0_pulses,zero_lag_1_pulses,fir_0_pulses,fir_1_pulses,stripped_0_pulses,"
        "stripped_1_pulses,w1_0,w1_1,w2_0,w2_1")


def test_demod_takes_vibration_lines_as_a_comma_list_and_per_gyro(tmp_path):
    rec = simulate("static", 1.5, seed=20, vibration_pulses=30.0, vibration_hz=[150.0])
    p = tmp_path / "rec.npy"
    np.save(p, rec.unwrapped())
    out = tmp_path / "out.npz"
    assert main(["demod", str(p), "--fs", "4000", "-o", str(out), "-q", "--tune", "0",
                 "--iq-vibration-hz", "150"]) == 0
    z = np.load(out)
    assert json.loads(str(z["settings"]))[0]["iq_vibration_hz"] == [150.0]
    ref = rlgdemod.demodulate(rec.unwrapped(), fs=4000.0, tune=False, iq_vibration_hz=[150.0])
    np.testing.assert_array_equal(z["zero_lag"], ref.zero_lag)
    plain = rlgdemod.demodulate(rec.unwrapped(), fs=4000.0, tune=False)
    assert np.abs(plain.zero_lag - ref.zero_lag).max() > 5.0  # the flag changed the design
    # a comma list is one gyro's lines (every gyro's); ';' between gyros, none for no lines
    assert main(["demod", str(p), "--fs", "4000", "-o", str(out), "-q", "--tune", "0",
                 "--iq-vibration-hz", "90,150"]) == 0
    assert json.loads(str(np.load(out)["settings"]))[0]["iq_vibration_hz"] == [90.0, 150.0]
    two = tmp_path / "two.npy"
    np.save(two, np.stack([rec.unwrapped()] * 2, axis=1))
    assert main(["demod", str(two), "--fs", "4000", "-o", str(out), "-q", "--tune", "0",
                 "--dither-hz", "343,343.5", "--iq-vibration-hz", "150;none"]) == 0
    assert [s["iq_vibration_hz"] for s in json.loads(str(np.load(out)["settings"]))] == [[150.0], []]


@pytest.mark.parametrize("args, words", [
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--iq-vibration-hz", "150,x"],
     "--iq-vibration-hz '150,x' is not a number"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--iq-vibration-hz", "340"],
     "setting iq_vibration_hz (gyro 0): the line 340 Hz is within 20 Hz of another tone at 343"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--iq-vibration-hz", "-150"],
     "setting iq_vibration_hz (gyro 0) must be a list of frequencies in Hz"),
    (["demod", "missing.npy", "--fs", "4000", "-o", "o.npz"], "missing.npy: no such file"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/nodir/o.npz"], "does not exist"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "-5"], "fs must be a positive"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "500", "--dither-hz", "343"], "fs/2"),
    (["demod", "{rec}", "-o", "{tmp}/o.npz", "--fs", "500"], "no clear dither line"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--q1", "0.1"], "unknown setting q1 (a setting of kalman-paper, not of kalman-iq) for method 'kalman-iq'"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--fir-taps", "80"], "odd"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--q1", "abc"], "not a number"),
    (["demod", "{rec}", "--fs", "4000", "-o", "{tmp}/o.npz", "--method", "magic"], "unknown method"),
    (["demod", "{rec}", "--fs", "4000"], "required"),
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
    code, _, err = run("demod", "--fs", "4000", raw, "-o", tmp_path / "o.npz")
    assert code == 2 and "truncated" in err and len(err.strip().splitlines()) == 1
    c = tmp_path / "n.csv"
    c.write_text("counts\n" + "1\n" * 50 + "nan\n" + "1\n" * 50)
    code, _, err = run("demod", "--fs", "4000", c, "-o", tmp_path / "o.npz")
    assert code == 2 and "sample 50 is nan" in err


def test_demo_prints_the_paper_table_and_writes_its_reports(tmp_path):
    code, stdout, stderr = run("demo", "--seconds", "3", "--report", tmp_path / "demo")
    assert code == 0, stderr
    assert "10 ms increment error" in stdout and "FIR delay: 40 samples = 10 ms" in stdout
    assert "kalman-iq" in stdout and "kalman-paper" in stdout
    if importlib.util.find_spec("matplotlib") is None:  # no plot extra: the report is skipped
        assert 'the HTML report needs matplotlib: pip install "rlgdemod[plot]"' in stdout
        assert not (tmp_path / "demo").exists()
        return
    for sub in ("kalman-iq", "kalman-paper", "compare"):
        assert (tmp_path / "demo" / sub / "report.html").stat().st_size > 10_000


def test_every_setting_has_a_flag():
    from rlgdemod.methods.registry import REGISTRY
    from rlgdemod.cli.args import SETTING_HELP
    from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS

    method_settings = set().union(*(m.settings for m in REGISTRY.values()))
    assert set(SETTING_HELP) == set(DEFAULT_FILTER_SETTINGS) | method_settings


def test_simulate_demod_evaluate_chain_three_axes(tmp_path):
    rec = tmp_path / "three.npz"
    out = tmp_path / "three_out.npz"
    assert main(["simulate", "three_axes", "--seconds", "2", "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--dither-hz", "343,379,411",
                 "--fir-stop-hz", "310,310,310"]) == 0
    code, stdout, stderr = run("evaluate", out, "--truth", rec)
    assert code == 0, stderr
    assert "axis 2" in stdout and "zero_lag_err_rms" in stdout


def test_csv_output_evaluates_without_extra_flags(tmp_path, recording):
    p, _ = recording
    out = tmp_path / "o.csv"
    # fs and the delay come from the sidecar; the FIR and the stripped angle, which evaluate
    # needs, are in the CSV when asked for (the default CSV holds the time and the output)
    assert main(["demod", str(p), "--fs", "4000", "-o", str(out), "-q", "--csv-columns", "all"]) == 0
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
        os.execv(sys.executable, [sys.executable, "-m", "rlgdemod.cli", "demod", "--fs", "4000", str(p), "-o",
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
    from rlgdemod.cli.main import build_parser

    parser = build_parser()
    flags = {}
    for name in ("demod", "report"):
        sub = parser._subparsers._group_actions[0].choices[name]
        flags[name] = {o for a in sub._actions for o in a.option_strings}
    shared = {"--fs", "--format", "--column", "--counter-bits", "--method", "--fir-combination",
              "--time-column", "--time-unit"}
    assert shared <= flags["demod"] and shared <= flags["report"]
    a = parser.parse_args(["report", "x.npy", "--fs", "4000", "-o", "d"])
    b = parser.parse_args(["demod", "x.npy", "--fs", "4000", "-o", "o.npz"])
    assert a.method is None and b.method is None  # both: the package's default method


def test_wrapped_simulated_truth_is_put_on_the_counts_scale(tmp_path):
    # A 16-bit counter whose first reading has wrapped: evaluate and compare align the truth by
    # whole counter turns, as the report does, instead of reporting 65536 pulses of error.
    rec = tmp_path / "cw.npz"
    assert main(["simulate", "counter_wrap", "--seconds", "2", "--set", "counter_start=40000",
                 "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(tmp_path / "o.npz"), "-q"]) == 0
    code, out, err = run("evaluate", tmp_path / "o.npz", "--truth", rec, "--json")
    assert code == 0, err

    rms = json.loads(out)["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"]
    assert rms < 0.5
    code, out, err = run("compare", rec, "--truth", rec, "--methods", "kalman-iq", "--no-cost",
                         "--json")
    assert code == 0, err
    assert json.loads(out)["rows"][0]["err_rms_pulses"] < 0.5


def test_output_over_the_input_is_refused_and_the_input_kept(tmp_path):
    counts, _ = dithered_record(seconds=1.0, seed=3)
    p = tmp_path / "c.csv"
    p.write_text("counts\n" + "".join(f"{c}\n" for c in counts))
    before = p.read_text()
    code, _, err = run("demod", "--fs", "4000", p, "-o", p)
    assert code == 2 and "overwrite the input" in err
    assert p.read_text() == before


@pytest.mark.parametrize("args, words", [
    (["--counter-bits", "0"], "counter_bits must be a whole number from 2 to 64"),
    (["--counter-bits", "32"], "wider than the file's 16-bit samples"),
])
def test_counter_width_that_cannot_be_right_is_refused(tmp_path, args, words):
    raw = tmp_path / "r.i16"
    np.arange(5000, dtype="<i2").tofile(raw)
    code, _, err = run("demod", "--fs", "4000", raw, "-o", tmp_path / "o.npz", "--dither-hz", "343", *args)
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
    (["--method", "rls", "--rls-p0", "1e300", "--dither-hz", "343"], "rls_p0 (gyro 0) must be at most"),
])
def test_settings_that_break_a_method_are_user_errors(tmp_path, recording, flags, words):
    # never an internal error (exit 3), never NaN or garbage written with exit 0
    p, _ = recording
    out = tmp_path / "o.npz"
    code, _, err = run("demod", "--fs", "4000", p, "-o", out, *flags)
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


# --------------------------------------------------------------------------------------------------
# demod with an external dither pickoff (--pickoff FILE, --pickoff-column NAME)

#: Flags that force several chunks on a 6 s record: a first chunk of 4 s + 512 samples, then 777.
MANY_CHUNKS = ["--chunk-samples", "777", "--configure-samples", "0"]


def record_with_pickoff(seconds=6.0, fs=4000.0, dither_hz=(343.0,), seed=0):
    """Counts of gyros turning at 2 pulses/sample while dithering, and a pickoff of their dither
    (pulses of dither angle): the dither 0.3 sample late plus 0.3 pulse of noise, as
    rlgdemod.metrics.comparison.simulated_pickoff makes one. Shapes (n,) for one gyro, else (n, gyros)."""
    rng = np.random.default_rng(seed)
    k = np.arange(int(round(seconds * fs)))[:, None]
    hz = np.asarray(dither_hz)[None, :]
    phase = rng.uniform(0, 2 * np.pi, hz.shape)
    truth = 2.0 * k + 0.005 * np.cumsum(rng.standard_normal((k.shape[0], hz.shape[1])), axis=0)
    counts = np.floor(truth + 500 * np.sin(2 * np.pi * hz * k / fs + phase)
                      + rng.uniform(size=hz.shape)).astype(np.int64)
    pickoff = (500 * np.sin(2 * np.pi * hz * (k - 0.3) / fs + phase)
               + rng.normal(0.0, 0.3, counts.shape))
    return (counts[:, 0], pickoff[:, 0]) if hz.shape[1] == 1 else (counts, pickoff)


def save_pickoff(path, pickoff):
    """The pickoff in the format the extension says (.npy, .npz, .csv with a header)."""
    if path.suffix == ".npy":
        np.save(path, pickoff)
    elif path.suffix == ".npz":
        np.savez(path, pickoff=pickoff)
    else:
        names = (["pickoff"] if pickoff.ndim == 1
                 else [f"pickoff_{j}" for j in range(pickoff.shape[1])])
        rows = pickoff.reshape(len(pickoff), -1)
        path.write_text(",".join(names) + "\n"
                        + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows))
    return path


def write_csv_recording(path, counts, pickoff):
    """A CSV with the counts and the pickoff side by side: counts,pickoff (or _0, _1 per axis)."""
    c, p = counts.reshape(len(counts), -1), pickoff.reshape(len(pickoff), -1)
    one = c.shape[1] == 1
    axes = range(c.shape[1])
    names = (["counts", "pickoff"] if one
             else [f"counts_{j}" for j in axes] + [f"pickoff_{j}" for j in axes])
    path.write_text(",".join(names) + "\n" + "".join(
        ",".join([str(int(v)) for v in rc] + [repr(float(v)) for v in rp]) + "\n"
        for rc, rp in zip(c, p)))
    return path


@pytest.fixture(scope="module")
def pickoff_record():
    return record_with_pickoff(seed=31)


@pytest.mark.parametrize("chunking", [MANY_CHUNKS, []], ids=["chunked", "one-chunk"])
@pytest.mark.parametrize("method", ["kalman-paper", "lms", "rls"])
def test_demod_with_a_pickoff_file_equals_demodulate(tmp_path, pickoff_record, method, chunking):
    counts, pickoff = pickoff_record
    rec = tmp_path / "rec.npy"
    np.save(rec, counts)
    pk = save_pickoff(tmp_path / "pk.npy", pickoff)
    out = tmp_path / "out.npz"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--method", method, "--pickoff", str(pk),
                 *chunking]) == 0
    z = np.load(out)
    with_pickoff = rlgdemod.demodulate(counts, fs=4000.0, method=method, pickoff=pickoff)
    assert z["zero_lag"].shape == counts.shape
    for name in ("zero_lag", "stripped", "gains"):
        np.testing.assert_array_equal(z[name], getattr(with_pickoff, name))
    # the pickoff is really the reference: without it the same method gives another output
    without = rlgdemod.demodulate(counts, fs=4000.0, method=method)
    assert np.max(np.abs(z["zero_lag"] - without.zero_lag)) > 1.0
    assert '"pickoff": true' in str(z["settings"])


@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_demod_reads_a_pickoff_from_npz_and_csv(tmp_path, pickoff_record, ext):
    counts, pickoff = pickoff_record
    rec = tmp_path / "rec.npy"
    np.save(rec, counts)
    pk = save_pickoff(tmp_path / ("pk" + ext), pickoff)
    out = tmp_path / "out.npz"
    code, stdout, stderr = run("demod", "--fs", "4000", rec, "-o", out, "--method", "kalman-paper", "--pickoff", pk,
                               *MANY_CHUNKS)
    assert code == 0, stderr
    assert f"pickoff {pk}" in stdout
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", pickoff=pickoff)
    np.testing.assert_array_equal(np.load(out)["zero_lag"], whole.zero_lag)


@pytest.mark.parametrize("layout", ["npy", "npz", "npz-fortran"])
def test_demod_with_a_pickoff_per_axis(tmp_path, layout):
    counts, pickoff = record_with_pickoff(dither_hz=(343.0, 411.0), seed=32)
    rec = tmp_path / "rec.npy"
    np.save(rec, counts)
    if layout == "npy":
        pk = save_pickoff(tmp_path / "pk.npy", pickoff)
    else:  # a Fortran-ordered array cannot be streamed by rows: read whole, same result
        pk = tmp_path / "pk.npz"
        np.savez(pk, pickoff=np.asfortranarray(pickoff) if layout == "npz-fortran" else pickoff)
    out = tmp_path / "out.npz"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--method", "rls", "--pickoff", str(pk),
                 *MANY_CHUNKS]) == 0
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="rls", pickoff=pickoff)
    np.testing.assert_array_equal(np.load(out)["zero_lag"], whole.zero_lag)


@pytest.mark.parametrize("chunking", [MANY_CHUNKS, []], ids=["chunked", "one-chunk"])
@pytest.mark.parametrize("pickoff_column", ["pickoff", "1"])
def test_demod_reads_the_pickoff_column_of_a_csv_input(tmp_path, pickoff_record, pickoff_column,
                                                       chunking):
    counts, pickoff = pickoff_record
    rec = write_csv_recording(tmp_path / "rec.csv", counts, pickoff)
    out = tmp_path / "out.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--method", "lms",
                 "--pickoff-column", pickoff_column, *chunking]) == 0
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    assert rows.shape == (len(counts),)  # a CSV of counts (no time column) in: the angles out
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="lms", pickoff=pickoff)
    np.testing.assert_allclose(rows, whole.zero_lag, rtol=0, atol=5e-4 + 1e-9)


def test_demod_reads_one_pickoff_column_per_axis_of_a_csv_input(tmp_path):
    counts, pickoff = record_with_pickoff(seconds=5.0, dither_hz=(343.0, 411.0), seed=33)
    rec = write_csv_recording(tmp_path / "rec.csv", counts, pickoff)
    out = tmp_path / "out.npz"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--method", "kalman-paper",
                 "--column", "counts_0,counts_1", "--pickoff-column", "pickoff_0,pickoff_1",
                 *MANY_CHUNKS]) == 0
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", pickoff=pickoff)
    np.testing.assert_array_equal(np.load(out)["zero_lag"], whole.zero_lag)


@pytest.mark.parametrize("args, words", [
    (["{rec}", "--pickoff", "{tmp}/short.npy", "--method", "lms"],
     "short.npy: the pickoff has 23999 samples, the counts ({rec}) 24000"),
    (["{rec}", "--pickoff", "{tmp}/two.npy", "--method", "lms"],
     "two.npy: the pickoff has 2 axes, the counts ({rec}) 1"),
    # a later chunk: the sample is counted from the start of the record
    (["{rec}", "--pickoff", "{tmp}/nan.npy", "--method", "lms", *MANY_CHUNKS],
     "nan.npy: pickoff sample 20000 is nan"),
    (["{csv}", "--pickoff-column", "pickoff", "--method", "lms", *MANY_CHUNKS],
     "bad.csv: line 20002, column 'pickoff', sample 20000 is inf"),
    (["{csv}", "--pickoff-column", "pickoff", "--method", "lms", "--chunk-samples", "20"],
     "bad.csv: line 20002, column 'pickoff', sample 20000 is inf"),
    (["{csv}", "--pickoff", "{tmp}/word.csv", "--method", "lms"],
     "word.csv: line 12, column 'pickoff': 'abc' is not a number"),
    (["{rec}", "--pickoff", "{tmp}/pk.npy"],
     "--pickoff: method 'kalman-iq' (the default) takes no pickoff reference; give --method with "
     "one that does: kalman, lms, rls, kalman-paper"),
    (["{rec}", "--pickoff", "{tmp}/pk.npy", "--method", "notch"],
     "method 'notch' takes no pickoff reference"),
    (["{csv}", "--pickoff-column", "pickoff", "--method", "fir"],
     "--pickoff-column: method 'fir' takes no pickoff reference"),
    (["{csv}", "--pickoff", "{tmp}/pk.npy", "--pickoff-column", "pickoff", "--method", "lms"],
     "give the pickoff one way, not both"),
    (["{rec}", "--pickoff-column", "pickoff", "--method", "lms"],
     "--pickoff-column pickoff: {rec} is not a CSV (npy)"),
    (["{csv}", "--pickoff-column", "dither", "--method", "lms"],
     "bad.csv: no column named 'dither'; columns: counts, pickoff"),
    (["{csv}", "--pickoff-column", "7", "--method", "lms"], "bad.csv: no column 7"),
    (["{csv}", "--pickoff-column", "counts", "--method", "lms"],
     "column 'counts' would be both the counts and the pickoff"),
    (["{rec}", "--pickoff", "{tmp}/other.npz", "--method", "lms"],
     "other.npz: no array 'pickoff' (arrays: dither)"),
    (["{rec}", "--pickoff", "{tmp}/missing.npy", "--method", "lms"], "missing.npy: no such file"),
    (["{rec}", "--pickoff", "{tmp}/pk.i16", "--method", "lms"],
     "pk.i16: a pickoff must be .npy, .npz (array 'pickoff') or .csv"),
])
def test_pickoff_errors_are_one_line_and_name_the_problem(tmp_path, args, words):
    counts, pickoff = record_with_pickoff(seed=34)
    rec = tmp_path / "rec.npy"
    np.save(rec, counts)
    np.save(tmp_path / "pk.npy", pickoff)
    np.save(tmp_path / "short.npy", pickoff[:-1])
    np.save(tmp_path / "two.npy", np.stack([pickoff, pickoff], axis=1))
    bad = pickoff.copy()
    bad[20000] = np.nan
    np.save(tmp_path / "nan.npy", bad)
    bad[20000] = np.inf
    write_csv_recording(tmp_path / "bad.csv", counts, bad)
    word = save_pickoff(tmp_path / "word.csv", pickoff)
    lines = word.read_text().splitlines()
    lines[11] = "abc"  # line 12: sample 10
    word.write_text("\n".join(lines) + "\n")
    np.savez(tmp_path / "other.npz", dither=pickoff)
    fill = dict(rec=rec, tmp=tmp_path, csv=tmp_path / "bad.csv")
    out = tmp_path / "out.npz"
    code, stdout, stderr = run("demod", "--fs", "4000", *[a.format(**fill) for a in args], "-o", out)
    assert code == 2, stderr
    assert len(stderr.strip().splitlines()) == 1 and "Traceback" not in stderr, stderr
    assert words.format(**fill) in stderr
    assert not out.exists()


def test_demod_refuses_to_write_over_its_pickoff(tmp_path, pickoff_record):
    counts, pickoff = pickoff_record
    rec = tmp_path / "rec.npy"
    np.save(rec, counts)
    pk = save_pickoff(tmp_path / "pk.npz", pickoff)
    before = pk.read_bytes()
    code, _, err = run("demod", "--fs", "4000", rec, "-o", pk, "--method", "lms", "--pickoff", pk)
    assert code == 2 and "would overwrite the pickoff" in err
    assert pk.read_bytes() == before


@pytest.mark.parametrize("ext", [".npy", ".npz"])
def test_a_long_pickoff_is_read_in_bounded_memory(tmp_path, ext):
    # 2 M samples (16 MB of float64) read 4096 at a time: a memory map or a stream out of the
    # archive, never the whole array
    import tracemalloc

    from rlgdemod.io.pickoff import open_pickoff_file

    pickoff = np.random.default_rng(0).normal(0.0, 500.0, 1 << 21)
    path = save_pickoff(tmp_path / ("pk" + ext), pickoff)
    tracemalloc.start()
    try:
        with open_pickoff_file(path, n_axes=1) as source:
            assert source.n_samples == len(pickoff)
            step = 4096
            for start in range(0, len(pickoff), step):
                block = source.read(min(step, len(pickoff) - start))
                assert block[0] == pickoff[start]
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2_000_000, peak


def test_demod_help_lists_the_pickoff_flags_and_the_methods_that_take_one():
    from rlgdemod.methods.registry import REGISTRY
    from rlgdemod.cli.main import build_parser

    demod = build_parser()._subparsers._group_actions[0].choices["demod"]
    helps = {o: a.help for a in demod._actions for o in a.option_strings}
    assert "pulses of dither angle" in helps["--pickoff"]
    assert "pulses of dither angle" in helps["--pickoff-column"]
    takers = {m.name for m in REGISTRY.values() if m.takes_pickoff} - {"kalman"}  # an alias
    assert f"({', '.join(sorted(takers))})" in helps["--pickoff"]


# --------------------------------------------------------------------------------------------------
# input fixes


def one_line_error(code, stderr):
    lines = stderr.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "Traceback" not in stderr, stderr
    return lines[0]


def test_demod_refuses_a_record_stored_axes_by_samples_at_once(tmp_path):
    counts, _ = dithered_record(seconds=2.0, rate=2.0, seed=5)
    p = tmp_path / "threeT.npy"
    np.save(p, np.stack([counts, counts, counts]).astype(np.int64))  # (3, 8000): axes x samples
    code, _, err = run("demod", "--fs", "4000", p, "-o", tmp_path / "o.npz", "--dither-hz", "343", "--method",
                       "kalman-paper")
    line = one_line_error(code, err)
    assert "threeT.npy: shape (3, 8000) reads as 8000 axes of 3 samples" in line
    assert "transpose it (arr.T)" in line
    assert not (tmp_path / "o.npz").exists()


def test_demod_names_the_file_and_axis_of_a_bad_npy(tmp_path):
    p = tmp_path / "empty2d.npy"
    np.save(p, np.zeros((100, 0), dtype=np.int64))
    line = one_line_error(*run("demod", "--fs", "4000", p, "-o", tmp_path / "o.npz")[::2])
    assert "empty2d.npy: shape (100, 0) has no axes" in line
    q = tmp_path / "nan3.npy"
    a = np.zeros((6000, 3))
    a[5000, 2] = np.inf
    np.save(q, a)
    line = one_line_error(*run("demod", "--fs", "4000", q, "-o", tmp_path / "o.npz")[::2])
    assert "nan3.npy: sample 5000, axis 2 is inf" in line


@pytest.mark.parametrize("dtype", ["int16", "uint16"])
def test_demod_unwraps_a_narrow_integer_npy_and_says_so(tmp_path, dtype):
    counts, truth = dithered_record(seconds=2.0, rate=2000.0, seed=8)  # 4000 pulses/s: wraps
    assert np.ptp(counts) > 2**16
    p = tmp_path / "u.npy"
    np.save(p, (counts % 2**16).astype(np.uint64).astype(dtype))
    out = tmp_path / "o.npz"
    code, stdout, stderr = run("demod", "--fs", "4000", p, "-o", out, "--dither-hz", "343", "--method",
                               "kalman-paper")
    assert code == 0, stderr
    assert f"unwrapped as a 16-bit counter: {dtype} samples" in stdout
    z = np.load(out)
    np.testing.assert_array_equal(z["counts"] - z["counts"][0], counts - counts[0])
    want = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="kalman-paper")
    err = z["zero_lag"] - z["counts"][0] - (want.zero_lag - counts[0])
    assert np.max(np.abs(err)) < 1e-6
    assert json.loads(str(z["settings"]))[0]["input_counter_bits"] == 16


def test_demod_column_picks_axes_of_an_npy_or_is_refused_with_one_line(tmp_path):
    counts, _ = dithered_record(seconds=1.0, rate=2.0, seed=9)
    three = np.stack([counts, counts[::-1], counts + 7], axis=1)
    p = tmp_path / "three.npy"
    np.save(p, three)
    out = tmp_path / "o.npz"
    code, stdout, stderr = run("demod", "--fs", "4000", p, "-o", out, "--column", "1", "--dither-hz", "343",
                               "--method", "kalman-paper")
    assert code == 0, stderr
    assert "x 1 gyro(s)" in stdout
    want = rlgdemod.demodulate(three[:, 1], fs=4000.0, dither_hz=343.0, method="kalman-paper")
    np.testing.assert_array_equal(np.load(out)["zero_lag"], want.zero_lag)
    line = one_line_error(*run("demod", "--fs", "4000", p, "-o", out, "--column", "counts")[::2])
    assert "three.npy: column 'counts': an array's columns have no names" in line


def test_evaluate_of_a_header_only_csv_is_one_line_without_a_warning(tmp_path):
    p = tmp_path / "hdr.csv"
    p.write_text("# fs=4000 delay=40\nzero_lag,fir,stripped,w1,w2\n\n")
    line = one_line_error(*run("evaluate", p)[::2])
    assert line == f"rlgdemod: error: {p}: no data rows after the header"


def test_evaluate_reads_a_csv_with_a_byte_order_mark(tmp_path, recording):
    p, _ = recording
    out = tmp_path / "o.csv"
    assert run("demod", "--fs", "4000", p, "-o", out, "--dither-hz", "343", "-q",
               "--csv-columns", "all")[0] == 0
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + out.read_bytes())
    (tmp_path / "bom.csv.json").write_bytes((tmp_path / "o.csv.json").read_bytes())  # its sidecar
    code, stdout, stderr = run("evaluate", bom)
    assert code == 0, stderr
    assert stdout == run("evaluate", out)[1]


def test_demod_reads_a_csv_with_comments_and_takes_fs_from_one(tmp_path):
    counts, _ = dithered_record(seconds=2.0, rate=2.0, seed=4)
    p = tmp_path / "c.csv"
    rows = [f"{i},{c}\n" for i, c in enumerate(counts)]
    rows.insert(500, "# a note\n")
    p.write_text("\n# fs=8000\n\nindex,counts\n" + "".join(rows))
    out = tmp_path / "o.npz"
    code, stdout, stderr = run("demod", p, "-o", out, "--dither-hz", "686", "--method",
                               "kalman-paper")
    assert code == 0, stderr
    assert "fs 8000 Hz" in stdout
    z = np.load(out)
    assert float(z["fs"]) == 8000.0
    np.testing.assert_array_equal(z["counts"], counts)  # the 'counts' column, every sample
    want = rlgdemod.demodulate(counts, fs=8000.0, dither_hz=686.0, method="kalman-paper")
    np.testing.assert_array_equal(z["zero_lag"], want.zero_lag)
    code, stdout, _ = run("demod", p, "-o", out, "--fs", "4000", "--dither-hz", "343")
    assert code == 0 and "fs 4000 Hz" in stdout  # --fs overrides the comment


def test_demod_names_the_file_and_the_default_column_in_its_errors(tmp_path):
    p = tmp_path / "ig.csv"
    # (a time or sample-number column, "index", "time_s", is never the counts by default)
    p.write_text("level,gyro\n" + "".join(f"{i},{i % 7}\n" for i in range(8000)))
    line = one_line_error(*run("demod", "--fs", "4000", p, "-o", tmp_path / "o.npz")[::2])
    assert line.startswith(f"rlgdemod: error: {p}: column 'level' (the first; choose one with "
                           f"--column): ")
    assert "dither" in line
    q = tmp_path / "tc.csv"
    q.write_text("angle,gyro\n" + "".join(f"{i / 4000},{i}\n" for i in range(8000)))
    line = one_line_error(*run("demod", "--fs", "4000", q, "-o", tmp_path / "o.npz")[::2])
    assert "column 'angle' (the first; choose one with --column): sample 1 is not a whole " \
           "number of pulses (0.00025)" in line
    assert "np.float64" not in line


def test_demod_pickoff_column_stays_in_step_across_comments(tmp_path, pickoff_record):
    counts, pickoff = pickoff_record
    p = write_csv_recording(tmp_path / "rec.csv", counts, pickoff)
    lines = p.read_text().splitlines(keepends=True)
    lines.insert(3000, "# a comment between the samples\n")
    lines.insert(0, "# fs=4000\n")
    p.write_text("".join(lines))
    out = tmp_path / "o.npz"
    code, _, stderr = run("demod", "--fs", "4000", p, "-o", out, "--pickoff-column", "pickoff", "--method", "lms",
                          "--dither-hz", "343", *MANY_CHUNKS)
    assert code == 0, stderr
    want = rlgdemod.demodulate(counts, fs=4000.0, method="lms", dither_hz=343.0, pickoff=pickoff)
    np.testing.assert_array_equal(np.load(out)["zero_lag"], want.zero_lag)


def test_simulated_files_carry_or_print_what_demod_needs(tmp_path):
    # a CSV carries fs (and counter_bits) in its comment line; an .npy or raw dump cannot, and
    # simulate says which flags to give
    for ext in (".csv", ".npz", ".npy", ".i32", ".bin"):
        code, stdout, stderr = run("simulate", "static", "--fs", "8000", "--seconds", "1.5",
                                   "--counter-bits", "16", "-o", tmp_path / f"s8{ext}")
        assert code == 0, stderr
        hint = [line for line in stdout.splitlines() if "when demodulating" in line]
        if ext in (".csv", ".npz"):
            assert hint == []
        else:
            flags = "--fs 8000" + (" --format int16" if ext == ".bin" else "")
            assert hint == [f"{tmp_path / ('s8' + ext)}: pass {flags} when demodulating (the file "
                            f"does not record {'it' if ext != '.bin' else 'them'})"]
    assert (tmp_path / "s8.csv").read_text().startswith("# fs=8000 counter_bits=16\ncounts\n")
    code, stdout, stderr = run("demod", tmp_path / "s8.csv", "-o", tmp_path / "o.npz")
    assert code == 0, stderr
    assert "fs 8000 Hz" in stdout and "unwrapped as a 16-bit counter" in stdout
    z = np.load(tmp_path / "o.npz")
    assert float(z["fs"]) == 8000.0
    code, stdout, stderr = run("evaluate", tmp_path / "o.npz", "--truth", tmp_path / "s8.truth.csv",
                               "--counts", tmp_path / "s8.csv", "--json")
    assert code == 0, stderr
    assert json.loads(stdout)["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 0.5
    # the .npy of a 16-bit counter is int16, which demod unwraps; its fs comes from the flag
    code, stdout, stderr = run("demod", tmp_path / "s8.npy", "-o", tmp_path / "o2.npz", "--fs",
                               "8000")
    assert code == 0, stderr
    np.testing.assert_array_equal(np.load(tmp_path / "o2.npz")["zero_lag"], z["zero_lag"])


def test_simulated_counter_that_wraps_demodulates_from_csv_and_npy(tmp_path):
    for ext in (".csv", ".npy"):
        rec = tmp_path / f"cw{ext}"
        assert run("simulate", "counter_wrap", "--seconds", "2", "--set", "counter_start=32000",
                   "-o", rec)[0] == 0
        code, _, stderr = run("demod", "--fs", "4000", rec, "-o", tmp_path / "o.npz", "-q")
        assert code == 0, stderr
        truth = tmp_path / f"cw.truth{ext}"
        code, out, err = run("evaluate", tmp_path / "o.npz", "--truth", truth, "--json")
        assert code == 0, err
        rms = json.loads(out)["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"]
        assert rms < 0.5, (ext, rms)


def test_evaluate_unwraps_counts_as_demod_reads_them(tmp_path):
    counts, _ = dithered_record(seconds=2.0, rate=2000.0, seed=12)  # wraps a 16-bit counter
    wrapped = (counts + 2**15) % 2**16 - 2**15
    p = tmp_path / "c.npy"
    np.save(p, counts)
    out = tmp_path / "o.npz"
    assert run("demod", "--fs", "4000", p, "-o", out, "--dither-hz", "343", "-q")[0] == 0
    want = run("evaluate", out, "--counts", p, "--json")
    assert want[0] == 0, want[2]
    np.save(tmp_path / "w.npy", wrapped.astype(np.int16))
    (tmp_path / "w.csv").write_text("# counter_bits=16\ncounts\n" +
                                    "".join(f"{v}\n" for v in wrapped))
    for name in ("w.npy", "w.csv"):
        assert run("evaluate", out, "--counts", tmp_path / name, "--json")[1] == want[1], name
# demod: defects found in review

@pytest.mark.parametrize("fs", ["nan", "inf", "-inf", "0", "-5"])
@pytest.mark.parametrize("ext", [".npy", ".csv"])
def test_demod_refuses_a_sample_rate_that_is_not_finite_and_positive(tmp_path, capsys, fs, ext):
    # --fs nan / inf reached int(CONFIGURE_SECONDS * fs) before anything checked it: an internal
    # error (exit 3); now the message --fs 0 gets, exit 2, and nothing written
    counts, _ = dithered_record(seconds=1.0, seed=31)
    src = tmp_path / ("rec" + ext)
    np.save(src, counts) if ext == ".npy" else np.savetxt(src, counts, fmt="%d")
    out = tmp_path / "o.csv"
    code = main(["demod", str(src), "--fs", "4000", "-o", str(out), "--dither-hz", "343", f"--fs={fs}"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.splitlines() == [f"rlgdemod: error: fs must be a positive sample rate in Hz, got "
                                f"{float(fs)!r}"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [src.name]


@pytest.mark.parametrize("fs", [float("nan"), float("inf"), 0.0])
def test_demod_names_the_file_whose_own_sample_rate_is_bad(tmp_path, capsys, fs):
    counts, _ = dithered_record(seconds=1.0, seed=32)
    src = tmp_path / "rec.npz"
    np.savez(src, counts=counts, fs=np.float64(fs))
    code = main(["demod", str(src), "-o", str(tmp_path / "o.npz"), "--dither-hz", "343"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert len(err.splitlines()) == 1
    assert err.startswith(f"rlgdemod: error: {src}: fs must be a positive sample rate in Hz, got "
                          f"{fs!r}") and "--fs HZ" in err
    # --fs overrides the file's
    assert main(["demod", str(src), "-o", str(tmp_path / "o.npz"), "--dither-hz", "343", "-q",
                 "--fs", "4000"]) == 0


def _chunk_lengths(monkeypatch):
    """The lengths of the chunks demod hands to Demodulator.process, in order."""
    from rlgdemod.api import Demodulator

    lengths, process = [], Demodulator.process

    def spy(self, chunk, **kw):
        lengths.append(len(chunk))
        return process(self, chunk, **kw)

    monkeypatch.setattr(Demodulator, "process", spy)
    return lengths


@pytest.mark.parametrize("flags, kwargs", [
    (["--dither-hz", "343", "--tune", "0"], dict(dither_hz=343.0, tune=False)),
    # every tuned parameter given: nothing to tune
    (["--dither-hz", "343", "--iq-q-body", "1e-3", "--iq-q-envelope", "1e-4", "--iq-q-phasor",
      "1e-3"], dict(dither_hz=343.0, iq_q_body=1e-3, iq_q_envelope=1e-4, iq_q_phasor=1e-3)),
    (["--method", "lms", "--dither-hz", "343"], dict(method="lms", dither_hz=343.0)),
])
def test_demod_streams_from_the_start_when_nothing_needs_configuring(tmp_path, monkeypatch,
                                                                      flags, kwargs):
    # the first chunk was the whole record up to 2^23 samples even when nothing was configured
    # from it (a CSV then took ~250 bytes a sample); now every chunk is --chunk-samples long
    counts, _ = dithered_record(seconds=5.0, rate=1.0, seed=33)
    src = tmp_path / "rec.csv"
    np.savetxt(src, counts, fmt="%d")
    lengths = _chunk_lengths(monkeypatch)
    out = tmp_path / "o.npz"
    assert main(["demod", str(src), "--fs", "4000", "-o", str(out), "-q", "--chunk-samples", "1000", *flags]) == 0
    assert lengths == [1000] * 20
    np.testing.assert_array_equal(np.load(out)["zero_lag"],
                                  rlgdemod.demodulate(counts, fs=4000.0, **kwargs).zero_lag)


@pytest.mark.parametrize("flags", [[], ["--dither-hz", "343"]])
def test_demod_still_configures_on_the_whole_record_when_it_needs_to(tmp_path, monkeypatch, flags):
    # the dither found or kalman-iq tuned on the record: the first chunk is all of it
    counts, _ = dithered_record(seconds=5.0, rate=1.0, seed=34)
    src = tmp_path / "rec.npy"
    np.save(src, counts)
    lengths = _chunk_lengths(monkeypatch)
    out = tmp_path / "o.npz"
    assert main(["demod", str(src), "--fs", "4000", "-o", str(out), "-q", "--chunk-samples", "1000", *flags]) == 0
    assert lengths == [20000]
    kwargs = {"dither_hz": 343.0} if flags else {}
    np.testing.assert_array_equal(np.load(out)["zero_lag"],
                                  rlgdemod.demodulate(counts, fs=4000.0, **kwargs).zero_lag)


@pytest.mark.parametrize("output, words", [
    ("out.txt", "output must be .csv, .npz or .mat, not '.txt'"),
    ("no-such-folder/out.npz", "does not exist"),
    ("rec.csv", "the output would overwrite the input"),
])
def test_demod_checks_its_output_before_reading_the_input(tmp_path, capsys, output, words):
    # the input's last line is not a number: reading it all first gave that error instead, after
    # the whole read (and the configuration) that the bad output path made useless
    counts, _ = dithered_record(seconds=2.0, seed=35)
    src = tmp_path / "rec.csv"
    src.write_text("".join(f"{c}\n" for c in counts) + "oops\n")
    code = main(["demod", str(src), "--fs", "4000", "-o", str(tmp_path / output)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.splitlines()) == 1 and words in err, err
    assert "oops" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rec.csv"]


#: demod, stopped in its first chunk with the output under way (the job a timeout kills).
_STOPPED_DEMOD = """
import signal, sys, time
from rlgdemod.api import Demodulator
from rlgdemod.cli.main import main

for sig in (signal.SIGTERM, signal.SIGHUP):  # as a job starts, whatever this test inherits (nohup)
    signal.signal(sig, signal.SIG_DFL)

process = Demodulator.process

def stopped(self, chunk, **kw):
    out = process(self, chunk, **kw)
    print("writing", flush=True)
    time.sleep(120)
    return out

Demodulator.process = stopped
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP"])
@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_a_terminated_demod_leaves_nothing_beside_its_output(tmp_path, signame, ext):
    # SIGTERM killed demod where it stood: a tmpXXXX/ folder of .npy arrays (184 MB for a 32 MB
    # input) stayed beside the output; now it unwinds as Ctrl-C does and exits 128 + signal
    import signal

    counts, _ = dithered_record(seconds=2.0, seed=36)
    src = tmp_path / "rec.npy"
    np.save(src, counts)
    folder = tmp_path / "out"
    folder.mkdir()
    p = subprocess.Popen([sys.executable, "-c", _STOPPED_DEMOD, "demod", str(src), "-o",
                          str(folder / ("o" + ext)), "-q", "--fs", "4000", "--dither-hz", "343", "--tune", "0",
                          "--chunk-samples", "1000"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "writing\n"
        assert list(folder.iterdir())  # the scratch arrays or the partial CSV are there
        p.send_signal(getattr(signal, signame))
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode == 128 + getattr(signal, signame), err
    assert err.splitlines() == [f"rlgdemod: terminated by {signame}"]
    assert list(folder.iterdir()) == []


@pytest.mark.parametrize("seconds", ["0.2", "0.05"])
def test_a_demo_too_short_says_the_shortest_seconds_that_works(seconds):
    # the message ended "a shorter settle_s lowers the need" (0.2 s) or "give dither_hz" (0.05 s):
    # the demo has neither option
    from rlgdemod.cli.demo import demo_metrics

    code, _, err = run("demo", "--seconds", seconds, "--no-report")
    assert code == 2 and len(err.splitlines()) == 1, err
    assert "settle_s" not in err and "dither_hz" not in err
    assert f"a {seconds} s demo record" in err and err.rstrip().endswith("give --seconds 0.29 or more")
    metrics = demo_metrics(seconds=0.29)  # and that is the shortest that is enough
    assert metrics["kalman-iq"]["fir_delay_samples"] == 40
    assert run("demo", "--seconds", "0.28", "--no-report")[0] == 2


def test_report_onto_a_file_names_it_once(tmp_path, capsys):
    rec = tmp_path / "s.npz"
    assert main(["simulate", "static", "--seconds", "2", "-o", str(rec)]) == 0
    capsys.readouterr()
    assert main(["report", str(rec), "--fs", "4000", "-o", str(rec)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count(str(rec)) == 1 and "not a folder" in err, err


def test_report_names_the_file_whose_fs_is_bad(tmp_path, capsys):
    path = tmp_path / "nanfs.npz"
    np.savez(path, counts=np.arange(8000, dtype=np.int64), fs=np.nan)
    assert main(["report", str(path), "-o", str(tmp_path / "rep")]) == 2
    err = capsys.readouterr().err.strip()
    assert str(path) in err and "--fs" in err and "\n" not in err, err


@pytest.mark.parametrize("value", ["nan", "-5", "0"])
def test_evaluate_refuses_a_bad_dither_hz(tmp_path, capsys, value):
    rec, out = tmp_path / "s.npz", tmp_path / "o.csv"
    assert main(["simulate", "static", "--seconds", "3", "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q"]) == 0
    capsys.readouterr()
    assert main(["evaluate", str(out), "--dither-hz", value]) == 2
    assert "--dither-hz must be a positive number" in capsys.readouterr().err


def test_report_names_the_file_when_no_dither_is_found(tmp_path, capsys):
    path = tmp_path / "flat.npy"
    np.save(path, np.arange(8000, dtype=np.int64))   # a ramp: no dither in it
    assert main(["report", str(path), "--fs", "4000", "-o", str(tmp_path / "rep")]) == 2
    err = capsys.readouterr().err.strip()
    assert str(path) in err and "dither" in err and "\n" not in err, err


def _evaluate_json(capsys, *args):

    capsys.readouterr()
    code = main(["evaluate", *map(str, args), "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def _wrapped_turntable(tmp_path, capsys, ext=".npy"):
    rec = tmp_path / f"cs{ext}"
    assert main(["simulate", "turntable", "--seconds", "4", "--counter-bits", "16", "--set",
                 "counter_start=50000", "-o", str(rec)]) == 0
    capsys.readouterr()
    return rec


def test_evaluate_puts_an_npy_or_csv_truth_on_the_counter_scale(tmp_path, capsys):
    # The truth of a wrapped counter is one turn (2**16) off the demodulated angles: the width
    # comes from the output's settings (input_counter_bits) or from --counts, not only from an
    # .npz truth.
    rec = _wrapped_turntable(tmp_path, capsys)
    truth_npy = tmp_path / "cs.truth.npy"
    assert truth_npy.exists()
    out_npz, out_csv = tmp_path / "cso.npz", tmp_path / "cso.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out_npz), "-q"]) == 0
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out_csv), "-q", "--csv-columns", "all"]) == 0
    truth_csv = tmp_path / "t.csv"
    np.savetxt(truth_csv, np.load(truth_npy), header="truth", comments="")
    for out, extra in ((out_npz, []), (out_csv, ["--counts", rec])):
        for truth in (truth_npy, truth_csv):
            got = _evaluate_json(capsys, out, "--truth", truth, *extra)
            rms = got["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"]
            assert rms < 1.0, (out, truth, rms)


def test_evaluate_reads_csv_comments_as_demod_does(tmp_path, capsys):
    # '# fs = 8000; counter_bits = 16' (spaces, ';') and a comment after the header are read,
    # as by demod: the counts are unwrapped and the residual-dither figures match the .npy's.
    rec = _wrapped_turntable(tmp_path, capsys)
    out = tmp_path / "o.npz"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q"]) == 0
    want = _evaluate_json(capsys, out, "--counts", rec)
    wrapped = np.load(rec)
    for i, text in enumerate(["# recorded on the bench, fs = 4000; counter_bits = 16\ncounts\n",
                              "counts\n# fs=4000 counter_bits=16\n"]):
        p = tmp_path / f"c{i}.csv"
        with open(p, "w") as fh:
            fh.write(text)
            np.savetxt(fh, wrapped, fmt="%d")
        assert main(["demod", str(p), "--fs", "4000", "-o", str(tmp_path / "d.npz"), "-q"]) == 0
        got = _evaluate_json(capsys, out, "--counts", p)
        assert got == want, p


def test_evaluate_refuses_a_truth_or_counts_csv_without_the_named_column(tmp_path, capsys):
    rec = _wrapped_turntable(tmp_path, capsys)
    out = tmp_path / "o.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--csv-columns", "all"]) == 0
    capsys.readouterr()
    for flag, stem in (("--truth", "truth"), ("--counts", "counts")):
        assert main(["evaluate", str(out), flag, str(out)]) == 2
        captured = capsys.readouterr()
        err = captured.err.strip()
        assert captured.out == "" and "\n" not in err, err
        assert str(out) in err and f"no column '{stem}'" in err, err
        assert "time_s, zero_lag_pulses, fir_pulses, stripped_pulses, phasor_i_pulses" in err, err
    # headerless: the columns in order, as before
    truth = np.load(tmp_path / "cs.truth.npy")
    bare = tmp_path / "bare.csv"
    np.savetxt(bare, np.column_stack([truth, truth * 0]), delimiter=",")
    named = tmp_path / "named.csv"
    np.savetxt(named, np.column_stack([truth * 0, truth]), delimiter=",", header="x,truth",
               comments="")
    got = _evaluate_json(capsys, out, "--truth", bare, "--counts", rec)
    assert got == _evaluate_json(capsys, out, "--truth", named, "--counts", rec)


def test_evaluate_takes_raw_counts_dumps(tmp_path, capsys):
    rec = _wrapped_turntable(tmp_path, capsys)
    out = tmp_path / "o.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--csv-columns", "all"]) == 0
    raw = tmp_path / "r16.i16"
    np.load(rec).astype("<i2").tofile(raw)
    truth = tmp_path / "cs.truth.npy"
    want = _evaluate_json(capsys, out, "--counts", rec, "--truth", truth)
    got = _evaluate_json(capsys, out, "--counts", raw, "--truth", truth)
    assert got == want
    assert got["axes"][0]["vs_truth"]["zero_lag_err_rms_pulses"] < 1.0
    # a format evaluate does not take: the message says which it does
    bad = tmp_path / "t.txt"
    bad.write_text("1\n2\n")
    assert main(["evaluate", str(out), "--truth", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(bad) in err and ".npy, .npz, .csv, .mat or .h5" in err, err


def test_evaluate_aligns_a_separate_truth_with_a_wrapped_csv_output(tmp_path, capsys):
    # demod's CSV output carries the input's counter width, so a .csv/.npy truth of a counter that
    # wrapped before its first sample is put on the counter's scale (was ~65536 pulses of error)
    import re

    rec, out = tmp_path / "cs.csv", tmp_path / "cso.csv"
    assert main(["simulate", "turntable", "--seconds", "4", "--counter-bits", "16",
                 "--set", "counter_start=50000", "-o", str(rec)]) == 0
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", "--csv-columns", "all"]) == 0
    assert json.loads((tmp_path / "cso.csv.json").read_text())["input_counter_bits"] == 16
    capsys.readouterr()
    assert main(["evaluate", str(out), "--truth", str(tmp_path / "cs.truth.csv"), "--json"]) == 0
    text = capsys.readouterr().out
    rms = [float(v) for v in re.findall(r'"zero_lag_err_rms_pulses": ([0-9.e+-]+)', text)]
    assert rms and max(rms) < 1.0, rms


def test_cli_demod_takes_the_new_methods(tmp_path):
    rec = simulate("static", 0.5, seed=3)
    np.save(tmp_path / "c.npy", rec.counts)
    rc = main(["demod", str(tmp_path / "c.npy"), "--fs", "4000", "-o", str(tmp_path / "o.npz"), "-q",
                   "--method", "rls", "--zero-lag", "on", "--rls-lambda", "0.9",
                   "--counter-bits", "32"])
    assert rc == 0
    with np.load(tmp_path / "o.npz") as z:
        assert json.loads(str(z["settings"]))[0]["rls_lambda"] == 0.9
