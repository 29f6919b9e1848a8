"""Issue 12's input cases, one by one, end to end through `rlgdemod demod`: recordings written by
pandas, numpy, scipy.io and h5py (not by the project's writer) give the right result, or one line
on stderr that says what to do."""

import h5py
import numpy as np
import pandas as pd
import pytest
import scipy.io

import rlgdemod
from rlgdemod.cli.batch import INPUT_EXTENSIONS
from rlgdemod.cli.main import main
from rlgdemod.core.counter import truth_on_counter_scale
from rlgdemod.io import load_result
from rlgdemod.sim.simulator import simulate


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_line(code, err, status=2):
    lines = err.strip().splitlines()
    assert code == status and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.fixture(scope="module")
def three():
    return simulate("three_axes", seconds=2.0, seed=1)


@pytest.mark.slow  # three gyros configured and tuned, twice or more
def test_european_excel_csv_semicolons_and_decimal_commas(tmp_path, capsys, three):
    c, fs = three.counts, three.fs
    p = tmp_path / "eu.csv"
    pd.DataFrame({"Zeit_s": np.arange(len(c)) / fs, "time_s": np.arange(len(c)) / fs,
                  "counts_x": c[:, 0], "counts_y": c[:, 1], "counts_z": c[:, 2]}).to_csv(
        p, sep=";", decimal=",", index=False)
    assert "0,00025;" in p.read_text().splitlines()[2]
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "eu.npz")  # fs from time_s
    assert code == 0 and err == "", err
    got = load_result(tmp_path / "eu.npz")
    want = rlgdemod.demodulate(c, fs=fs)
    assert got.fs == fs
    np.testing.assert_array_equal(got.zero_lag, want.zero_lag)
    code, _, err = run(capsys, "demod", p, "-o", tmp_path / "eu2.npz", "--dither-hz",
                       "343,379,411")
    assert code == 0, err
    np.testing.assert_array_equal(load_result(tmp_path / "eu2.npz").zero_lag, rlgdemod.demodulate(
        c, fs=fs, dither_hz=[343.0, 379.0, 411.0]).zero_lag)


def test_csv_of_a_16_bit_counter_that_wraps(tmp_path, capsys):
    rec = simulate("counter_wrap", seconds=2.0, seed=3)  # int16 readings: wraps every ~0.17 s
    p = tmp_path / "wrap.csv"
    pd.DataFrame({"gyro": rec.counts.astype(np.int64)}).to_csv(p, index=False)
    line = one_line(*run(capsys, "demod", p, "-o", tmp_path / "w.npz", "--fs", rec.fs)[::2])
    assert "every value fits in 16 bits: a 16-bit counter that wraps; give --counter-bits 16" in line
    code, _, err = run(capsys, "demod", p, "-o", tmp_path / "w.npz", "--fs", rec.fs,
                       "--counter-bits", "16")
    assert code == 0, err
    got = load_result(tmp_path / "w.npz").zero_lag
    truth = truth_on_counter_scale(rec.truth, got[:1], 16)
    settle = int(0.25 * rec.fs)
    assert np.abs(got - truth)[settle:].max() < 20  # pulses: unwrapped, not 9e5 off


@pytest.mark.slow  # three gyros configured and tuned, twice or more
def test_three_axis_interleaved_int32_dump(tmp_path, capsys, three):
    c = three.counts + np.array([1_300_000_000, -700_000_000, 5_000_000])  # counters' offsets
    p = tmp_path / "three.i32"
    c.astype("<i4").tofile(p)
    line = one_line(*run(capsys, "demod", p, "-o", tmp_path / "t.npz", "--fs", "4000")[::2])
    assert "the counts step by a median of" in line and "--axes N" in line
    code, _, err = run(capsys, "demod", p, "-o", tmp_path / "t.npz", "--fs", "4000", "--axes", "3")
    assert code == 0, err
    np.testing.assert_array_equal(load_result(tmp_path / "t.npz").zero_lag,
                                  rlgdemod.demodulate(c, fs=4000.0).zero_lag)
    # counters that start together: steps like a gyro's, but the "dither" is at fs/3
    three.counts.astype("<i4").tofile(p)
    line = one_line(*run(capsys, "demod", p, "-o", tmp_path / "t.npz", "--fs", "4000")[::2])
    assert "is fs/3 (4000/3 Hz), the mark of 3 axes interleaved in one dump: give --axes 3" in line


def test_8_khz_csv_with_a_time_column_and_no_fs(tmp_path, capsys):
    rec = simulate("static", seconds=2.0, seed=2, fs=8000.0)
    p = tmp_path / "t8k.csv"
    pd.DataFrame({"time_s": np.arange(len(rec.counts)) / 8000.0, "gyro": rec.counts}).to_csv(
        p, index=False)
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "a.npz")
    assert code == 0 and err == "" and "fs 8000 Hz" in out, err
    found = load_result(tmp_path / "a.npz").settings[0]["autoconfig"]["dither_hz_found"]
    assert abs(found - rec.params["dither_hz"]) < 1.0
    # --fs that the time column contradicts: used, with a warning on stderr and in the settings
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "b.npz", "--fs", "4000")
    assert code == 0
    first = err.splitlines()[0]
    assert first.startswith("rlgdemod: warning: ") and "--fs 4000 Hz differs from the time column " \
        "'time_s', whose step of 0.000125 s is 8000 Hz; using --fs" in first
    warnings = load_result(tmp_path / "b.npz").settings[0]["warnings"]
    assert len(warnings) == len(err.splitlines()) and first.endswith(warnings[0])
    # the file's own fs against its time column, no --fs: which is right? an error
    q = tmp_path / "both.csv"
    q.write_text("# fs=4000\n" + p.read_text())
    line = one_line(*run(capsys, "demod", q, "-o", tmp_path / "c.npz")[::2])
    assert "the file's fs 4000 Hz and its time column 'time_s'" in line and "--fs HZ" in line


def test_the_rate_rule_is_the_same_for_compare(tmp_path, capsys):
    rec = simulate("static", seconds=2.0, seed=2, fs=8000.0)
    p = tmp_path / "t8k.csv"
    pd.DataFrame({"t": np.arange(len(rec.counts)) / 8000.0, "gyro": rec.counts}).to_csv(
        p, index=False)
    code, out, err = run(capsys, "compare", p, "--methods", "fir", "--no-cost", "--json")
    assert code == 0, err


def test_counter_bits_too_narrow_for_the_values(tmp_path, capsys, three):
    p = tmp_path / "m.npy"
    np.save(p, three.counts[:, 0] + 3_000_000)
    line = one_line(*run(capsys, "demod", p, "-o", tmp_path / "m.npz", "--fs", "4000",
                         "--counter-bits", "8")[::2])
    assert "which an 8-bit counter cannot read (-128 to 255; counter_bits given)" in line
    assert "need at least 22 bits" in line  # 3e6 < 2^22


@pytest.mark.slow  # three gyros configured and tuned, twice or more
def test_mat_v5_mat_v73_and_hdf5(tmp_path, capsys, three, save_mat73):
    c, fs = three.counts, three.fs
    want = rlgdemod.demodulate(c, fs=fs).zero_lag
    scipy.io.savemat(tmp_path / "v5.mat", {"gyro": c.astype(np.int32), "fs": fs})
    save_mat73(tmp_path / "v73.mat", {"gyro": c.astype(np.float64), "fs": fs})
    with h5py.File(tmp_path / "rec.h5", "w") as f:
        f.create_dataset("imu/counts", data=c).attrs["fs"] = fs
    for name in ("v5.mat", "v73.mat", "rec.h5"):
        code, _, err = run(capsys, "demod", tmp_path / name, "-o", tmp_path / f"{name}.npz")
        assert code == 0, (name, err)
        np.testing.assert_array_equal(load_result(tmp_path / f"{name}.npz").zero_lag, want)
    scipy.io.savemat(tmp_path / "two.mat", {"a": c[:, 0] * 1.0, "b": c[:, 1] * 1.0, "fs": fs})
    line = one_line(*run(capsys, "demod", tmp_path / "two.mat", "-o", tmp_path / "x.npz")[::2])
    assert "several arrays could be the counts (MAT v5): a (8000,) float64, b (8000,) float64, " \
           "fs (scalar); choose one with --variable NAME" in line
    line = one_line(*run(capsys, "demod", tmp_path / "two.mat", "-o", tmp_path / "x.npz",
                         "--variable", "c")[::2])
    assert "no array 'c' (MAT v5); it holds: a (8000,)" in line
    code, _, err = run(capsys, "demod", tmp_path / "two.mat", "-o", tmp_path / "x.npz",
                       "--variable", "b")
    assert code == 0, err


def test_empty_npy_and_an_n_by_1_npy(tmp_path, capsys, three):
    np.save(tmp_path / "e.npy", np.empty((0,), np.int64))
    line = one_line(*run(capsys, "demod", tmp_path / "e.npy", "-o", tmp_path / "e.npz", "--fs",
                         "4000")[::2])
    assert line.endswith("e.npy: the record is empty")
    np.save(tmp_path / "e2.npy", np.empty((0, 3), np.int64))
    one_line(*run(capsys, "demod", tmp_path / "e2.npy", "-o", tmp_path / "e.npz", "--fs",
                  "4000")[::2])
    col = three.counts[:, :1]
    np.save(tmp_path / "n1.npy", col)
    code, _, err = run(capsys, "demod", tmp_path / "n1.npy", "-o", tmp_path / "n1.npz", "--fs",
                       "4000")
    assert code == 0, err
    got = load_result(tmp_path / "n1.npz").zero_lag
    np.testing.assert_array_equal(got.reshape(-1), rlgdemod.demodulate(col[:, 0], fs=4000.0).zero_lag)


def test_a_detected_dither_no_gyro_has(tmp_path, capsys):
    k = np.arange(8000)
    huge = np.round(2e5 * np.sin(2 * np.pi * 343.0 * k / 4000.0)).astype(np.int64)
    np.save(tmp_path / "huge.npy", huge)
    line = one_line(*run(capsys, "demod", tmp_path / "huge.npy", "-o", tmp_path / "h.npz",
                         "--fs", "4000")[::2])
    assert "the dither found at 343 Hz (2e+05 pulses) is larger than any gyro's" in line
    assert line.endswith("give --dither-hz 343")
    code, _, err = run(capsys, "demod", tmp_path / "huge.npy", "-o", tmp_path / "h.npz", "--fs",
                       "4000", "--dither-hz", "343")  # the override
    assert code == 0, err
    fast = np.round(300 * np.sin(2 * np.pi * 1500.0 * k / 4000.0) + 0.5 * k).astype(np.int64)
    np.save(tmp_path / "fast.npy", fast)
    code, _, err = run(capsys, "demod", tmp_path / "fast.npy", "-o", tmp_path / "f.npz", "--fs",
                       "4000", "--method", "fir")
    line = one_line(code, err, status=0)
    assert line.startswith("rlgdemod: warning: ") and "the dither found at 1500 Hz" in line
    assert "faster than gyros dither (200 to 1000 Hz)" in line
    assert load_result(tmp_path / "f.npz").settings[0]["warnings"] == [line[len("rlgdemod: "
                                                                                 "warning: "):]]


def test_a_pandas_csv_with_its_index_column(tmp_path, capsys):
    rec = simulate("static", seconds=1.0, seed=5)
    p = tmp_path / "indexed.csv"
    pd.DataFrame({"gyro": rec.counts}).to_csv(p)  # index=True: an unnamed first column 0, 1, 2...
    assert p.read_text().startswith(",gyro\n0,")
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "i.npz", "--fs", rec.fs)
    assert code == 0 and err == "", err
    np.testing.assert_array_equal(load_result(tmp_path / "i.npz").zero_lag,
                                  rlgdemod.demodulate(rec.counts, fs=rec.fs).zero_lag)


def test_missing_samples_that_nothing_bridges_are_a_warning(tmp_path, capsys):
    rec = simulate("dropped_samples", seconds=2.0, seed=0)  # the kept samples' numbers
    p = tmp_path / "drop.csv"
    pd.DataFrame({"sample": rec.sample_numbers, "gyro": rec.counts}).to_csv(p, index=False)
    code, _, err = run(capsys, "demod", p, "-o", tmp_path / "d.npz", "--fs", rec.fs)
    line = one_line(code, err, status=0)
    assert "the sample-number column 'sample' skips samples" in line
    assert line.endswith("give --time-column sample to bridge the gaps")
    code, _, err = run(capsys, "demod", p, "-o", tmp_path / "d.npz", "--fs", rec.fs,
                       "--time-column", "sample")
    assert code == 0 and err == "", err


def test_a_time_column_in_milliseconds_gives_the_rate_and_bridges_gaps(tmp_path, capsys):
    rec = simulate("dropped_samples", seconds=2.0, seed=0)
    p = tmp_path / "ms.csv"
    pd.DataFrame({"time_ms": rec.sample_numbers * (1e3 / rec.fs), "gyro": rec.counts}).to_csv(
        p, index=False)
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "a.npz", "--time-column", "time_ms")
    assert code == 0 and err == "" and f"fs {rec.fs:g} Hz" in out, err
    want = rlgdemod.demodulate(rec.counts, fs=rec.fs, t=rec.sample_numbers).zero_lag
    np.testing.assert_allclose(load_result(tmp_path / "a.npz").zero_lag, want, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name, sep", [("logged.txt", " "), ("logged.tsv", "\t")])
def test_a_logger_s_text_table_by_its_extension(tmp_path, capsys, name, sep):
    # .txt and .tsv are text tables read as a .csv is (the separator sniffed); a folder's .txt is
    # left out of a batch (more often a note), named ones are read
    rec = simulate("static", seconds=2.0, seed=4)
    p = tmp_path / name
    rows = "".join(f"{k / rec.fs:.5f}{sep}{v}\n" for k, v in enumerate(rec.counts))
    p.write_text(f"# fs={rec.fs:g}\ntime_s{sep}counts\n" + rows)
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "t.npz")
    assert code == 0 and err == "", err
    want = rlgdemod.demodulate(rec.counts, fs=rec.fs).zero_lag
    np.testing.assert_array_equal(load_result(tmp_path / "t.npz").zero_lag, want)
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "t2.npz", "--time-column", "time_s")
    assert code == 0 and err == "", err
    np.testing.assert_allclose(load_result(tmp_path / "t2.npz").zero_lag, want, rtol=0, atol=1e-9)
    assert (p.suffix in INPUT_EXTENSIONS) == (p.suffix == ".tsv")


def test_a_time_variable_of_a_mat_or_hdf5_file_bridges_its_gaps(tmp_path, capsys):
    rec = simulate("static", seconds=2.0, seed=6, drop_samples=[3000, 6000], drop_lengths=[7, 20])
    t = 100.0 + rec.sample_numbers / rec.fs  # a clock that did not start at 0
    want = rlgdemod.demodulate(rec.counts, fs=rec.fs, t=rec.sample_numbers).zero_lag
    mat, h5 = tmp_path / "g.mat", tmp_path / "g.h5"
    scipy.io.savemat(mat, {"gyro": rec.counts.reshape(-1, 1).astype(float), "t": t.reshape(1, -1),
                           "fs": rec.fs})
    with h5py.File(h5, "w") as f:
        f["counts"] = rec.counts
        f["time_s"] = t
        f.attrs["fs"] = rec.fs
    for path, name in ((mat, "t"), (h5, "time_s")):
        out = tmp_path / (path.stem + path.suffix[1:] + ".npz")
        code, text, err = run(capsys, "demod", path, "-o", out, "--time-column", name)
        assert code == 0 and err == "", err
        assert "27 missing samples bridged" in text
        got = load_result(out)
        np.testing.assert_array_equal(got.zero_lag, want)
    line = one_line(*run(capsys, "demod", h5, "-o", tmp_path / "x.npz", "--time-column",
                         "nope")[::2])
    assert "no array 'nope'" in line and "time_s" in line


def test_columns_beside_the_counts_taken_by_default_are_named_not_dropped(tmp_path, capsys):
    # a block's x, y, z with no `counts` column: the first is read, the others were left unread
    # without a word; now a warning names them and the flag that reads them
    rec = simulate("three_axes", seconds=2.0, seed=1)
    p = tmp_path / "xyz.csv"
    pd.DataFrame({"time_s": np.arange(len(rec.counts)) / rec.fs, "x": rec.counts[:, 0],
                  "y": rec.counts[:, 1], "z": rec.counts[:, 2]}).to_csv(p, index=False)
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "one.npz", "--dither-hz", "343")
    line = one_line(code, err, status=0)
    assert "read column 'x' as the counts of one gyro; columns 'y', 'z' beside it are not " \
           "read (--column x,y,z to take each as a gyro" in line
    kept = load_result(tmp_path / "one.npz").settings[0]["warnings"]
    assert line.removeprefix("rlgdemod: warning: ") in kept
    code, out, err = run(capsys, "demod", p, "-o", tmp_path / "three.npz", "--column", "x,y,z",
                         "--dither-hz", "343,379,411")
    assert code == 0 and err == "", err
    # a truth or a pickoff beside the counts is not a gyro
    q = tmp_path / "with_truth.csv"
    pd.DataFrame({"gyro": rec.counts[:, 0], "truth": rec.truth[:, 0]}).to_csv(q, index=False)
    code, out, err = run(capsys, "demod", q, "-o", tmp_path / "t.npz", "--fs", rec.fs,
                         "--dither-hz", "343")
    assert code == 0 and err == "", err
