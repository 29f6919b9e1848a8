"""rlgdemod.io.writers and results: one output row per input sample in each format, read back
as written, opened with their readers' defaults (pandas, scipy.io, numpy), nothing left behind on
failure."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

import rlgdemod
from rlgdemod.errors import InputError
from rlgdemod.cli.main import build_parser, main
from rlgdemod.io import ResultWriter, load_result
from rlgdemod.io.output_names import QUANTITIES
from conftest import dithered_record


@pytest.fixture
def counts():
    return dithered_record(seconds=0.5, rate=3.0, start=1000, seed=11)[0]


@pytest.mark.parametrize("ext", [".npz", ".csv", ".mat"])
def test_writer_streams_one_output_row_per_input_sample(tmp_path, counts, ext):
    out_path = tmp_path / ("out" + ext)
    demod = rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0, n_gyros=1)
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=demod.delay, method="kalman",
                      settings=demod.settings, csv_quantities=QUANTITIES) as w:
        for chunk in np.array_split(counts, 5):
            w.write(demod.process(chunk), chunk)
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0)
    back = load_result(out_path)
    assert back.delay == 40 and back.fs == 4000.0 and back.method == "kalman"
    if ext == ".csv":  # 0.001 pulse
        np.testing.assert_allclose(back.zero_lag, whole.zero_lag, rtol=0, atol=5e-4)
        np.testing.assert_allclose(back.gains, whole.gains, rtol=1e-6, atol=1e-12)
        rows = np.loadtxt(out_path, delimiter=",", skiprows=1)
        assert rows.shape == (len(counts), 1 + 3 + 2 + 2)  # time, 3 angles, w1, w2, counts, rejected
    else:
        np.testing.assert_array_equal(back.zero_lag, whole.zero_lag)
        np.testing.assert_array_equal(back.gains, whole.gains)
    assert back.settings[0]["fir_taps"] == 81


def _three_gyro_csv(tmp_path, seconds=2.0):
    """A recording as pandas writes it: time_s and counts_x, counts_y, counts_z."""
    pd = pytest.importorskip("pandas")
    cols = [dithered_record(seconds=seconds, rate=r, dither_hz=f, seed=i, start=10_000 * i)[0]
            for i, (r, f) in enumerate(((3.0, 343.0), (-2.0, 379.0), (0.5, 411.0)))]
    fs = 4000.0
    frame = pd.DataFrame({"time_s": np.arange(len(cols[0])) / fs,
                          **{f"counts_{g}": c for g, c in zip("xyz", cols)}})
    path = tmp_path / "rec.csv"
    frame.to_csv(path, index=False)
    return path, np.column_stack(cols)


def test_pandas_reads_the_csv_output_with_its_defaults_one_column_per_output(tmp_path):
    pd = pytest.importorskip("pandas")
    rec, counts = _three_gyro_csv(tmp_path)
    for columns, want in ((None, ["time_s", "zero_lag_x_pulses", "zero_lag_y_pulses",
                                  "zero_lag_z_pulses"]),
                          ("all", None)):
        out = tmp_path / f"out_{columns}.csv"
        flags = [] if columns is None else ["--csv-columns", columns]
        assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q", *flags]) == 0
        assert not out.read_text().startswith("#")
        frame = pd.read_csv(out)  # no options: the header is the first line
        assert len(frame) == len(counts)
        if want is not None:
            assert list(frame.columns) == want
        else:  # every quantity, the gyros named as the input names them, the gains as kalman-iq's
            for name in ("fir_y_pulses", "stripped_z_pulses", "phasor_i_x_pulses",
                         "phasor_q_z_pulses", "counts_y_pulses", "rejected_x"):
                assert name in frame.columns, name
            assert not any(c.startswith(("zero_lag_0", "w1", "w2")) for c in frame.columns)
            assert frame["rejected_x"].dtype.kind == "i" and frame["counts_y_pulses"].dtype.kind == "i"
            np.testing.assert_array_equal(frame["counts_y_pulses"].to_numpy(), counts[:, 1])
        assert all(frame[c].dtype == np.float64 for c in frame.columns
                   if c.endswith(("_s", "zero_lag_x_pulses")))
        np.testing.assert_allclose(frame["time_s"].to_numpy(), np.arange(len(counts)) / 4000.0,
                                   rtol=0, atol=1e-12)
        side = json.loads(Path(f"{out}.json").read_text())
        assert side["fs_hz"] == 4000.0 and side["delay_samples"] == 40
        assert side["gyro_names"] == ["x", "y", "z"]
        units = {c["name"]: c["unit"] for c in side["columns"]}
        assert units["time_s"] == "s" and units["zero_lag_x_pulses"] == "pulses"
        assert list(units) == list(frame.columns)


def test_the_csv_output_is_at_most_twice_its_input_csv(tmp_path):
    rec, counts = _three_gyro_csv(tmp_path)
    out = tmp_path / "out.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q"]) == 0
    ratio = out.stat().st_size / rec.stat().st_size
    assert ratio <= 2.0, ratio
    # rlgdemod simulate's CSV, counts alone (no time column): its layout kept, the angles alone
    sim = tmp_path / "sim.csv"
    assert main(["simulate", "turntable", "--seconds", "3", "-o", str(sim)]) == 0
    out1 = tmp_path / "out1.csv"
    assert main(["demod", str(sim), "-o", str(out1), "-q"]) == 0
    assert out1.read_text().splitlines()[0] == "zero_lag_pulses"
    assert out1.stat().st_size / sim.stat().st_size <= 2.0
    with_time = tmp_path / "out2.csv"  # a time column asked for: there, at its size
    assert main(["demod", str(sim), "-o", str(with_time), "-q", "--csv-columns", "time,zero_lag"]) == 0
    assert with_time.read_text().splitlines()[0] == "time_s,zero_lag_pulses"
    # and 0.001 pulse is kept: the .npz's angles, rounded
    npz = tmp_path / "out.npz"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(npz), "-q"]) == 0
    got = np.loadtxt(out, delimiter=",", skiprows=1)[:, 1:]
    np.testing.assert_allclose(got, np.load(npz)["zero_lag"], rtol=0, atol=5e-4 + 1e-9)


def test_npz_and_mat_outputs_open_with_numpy_and_scipy_defaults(tmp_path):
    scipy_io = pytest.importorskip("scipy.io")
    rec, counts = _three_gyro_csv(tmp_path, seconds=1.5)
    npz, mat = tmp_path / "out.npz", tmp_path / "out.mat"
    for out in (npz, mat):
        assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q"]) == 0
    z = np.load(npz)  # allow_pickle=False, the default: no object arrays anywhere
    assert list(z["gyro_names"]) == ["x", "y", "z"] and list(z["gain_names"]) == ["phasor_i", "phasor_q"]
    meta = json.loads(str(z["metadata"]))
    assert meta["units"]["zero_lag"] == "pulses" and meta["gain_unit"] == "pulses"
    assert meta["fs_hz"] == 4000.0 and meta["input_columns"] == ["counts_x", "counts_y", "counts_z"]
    np.testing.assert_array_equal(z["time_s"], np.arange(len(counts)) / 4000.0)
    m = scipy_io.loadmat(mat)
    assert m["zero_lag"].shape == (len(counts), 3) and m["time_s"].shape == (len(counts), 1)
    np.testing.assert_array_equal(m["zero_lag"], z["zero_lag"])
    np.testing.assert_array_equal(m["phasor_q"], z["gains"][:, :, 1])
    assert float(m["fs"][0, 0]) == 4000.0 and str(m["method"][0]) == "kalman-iq"
    assert [str(g[0]) for g in m["gyro_names"].ravel()] == ["x", "y", "z"]
    assert json.loads(str(m["metadata"][0]))["delay_samples"] == 40
    back = load_result(mat)
    np.testing.assert_array_equal(back.zero_lag, z["zero_lag"])
    np.testing.assert_array_equal(back.gains, z["gains"])


def test_a_compact_csv_is_refused_by_what_needs_the_fir_with_what_to_do(tmp_path):
    rec, _ = _three_gyro_csv(tmp_path, seconds=1.5)
    out = tmp_path / "out.csv"
    assert main(["demod", str(rec), "--fs", "4000", "-o", str(out), "-q"]) == 0
    with pytest.raises(InputError, match=r"out\.csv: no fir column .*--csv-columns all"):
        load_result(out)
    with pytest.raises(InputError, match="--csv-columns 'zero_lag,speed': choose from"):
        main_raises(["demod", str(rec), "--fs", "4000", "-o", str(out), "--csv-columns",
                     "zero_lag,speed"])
    with pytest.raises(InputError, match=r"--csv-columns: .*out\.npz is not a \.csv"):
        main_raises(["demod", str(rec), "--fs", "4000", "-o", str(tmp_path / "out.npz"),
                     "--csv-columns", "all"])


def main_raises(argv):
    """Run a command as main() does, but let its InputError through."""
    args = build_parser().parse_args(argv)
    return args.func(args)


def test_unwritable_output_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        ResultWriter(tmp_path / "no" / "dir" / "o.npz", 10, 1, fs=4000.0, delay=40, method="k")
    with pytest.raises(InputError, match=r"\.csv, \.npz or \.mat"):
        ResultWriter(tmp_path / "o.txt", 10, 1, fs=4000.0, delay=40, method="k")


def test_writer_records_the_width_the_input_was_unwrapped_from(tmp_path, counts):
    out_path = tmp_path / "out.npz"
    demod = rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0)
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=demod.delay, method="kalman",
                      input_counter_bits=16) as w:
        w.write(demod.process(counts), counts)
        w.set_settings(demod.settings)
    settings = json.loads(str(np.load(out_path)["settings"]))
    assert settings[0]["input_counter_bits"] == 16 and settings[0]["counter_bits"] is None


def test_result_writer_leaves_nothing_when_the_archive_write_fails(tmp_path, monkeypatch):
    # a full disk or an interrupt while the .npz is written: no .partial archive, no scratch folder
    import rlgdemod
    counts = np.arange(4000, dtype=np.int64) * 3
    res = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    out = tmp_path / "o.npz"

    def full_disk(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", full_disk)
    with pytest.raises(OSError):
        with ResultWriter(out, n_samples=len(counts), n_gyros=1, fs=4000.0, delay=res.delay,
                          method=res.method) as w:
            w.write(res, counts)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_result_writer_scratch_is_removed_when_its_removal_is_interrupted(tmp_path, monkeypatch):
    # demod turns SIGTERM into an exception; arriving inside the scratch folder's removal it used
    # to leave the folder (TemporaryDirectory detaches its finalizer before removing)
    import shutil
    import tempfile

    import rlgdemod
    counts = np.arange(4000, dtype=np.int64) * 3
    res = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, tune=False)
    real_rmtree = shutil.rmtree
    calls = []

    def interrupted_rmtree(path, *a, **k):
        calls.append(path)
        if len(calls) == 1:
            raise KeyboardInterrupt  # what the SIGTERM handler raises, mid-removal
        return real_rmtree(path, *a, **k)

    monkeypatch.setattr(tempfile.TemporaryDirectory, "_rmtree", staticmethod(interrupted_rmtree),
                        raising=False)
    monkeypatch.setattr(shutil, "rmtree", interrupted_rmtree)
    out = tmp_path / "o.npz"
    with pytest.raises(KeyboardInterrupt):
        with ResultWriter(out, n_samples=len(counts), n_gyros=1, fs=4000.0, delay=res.delay,
                          method=res.method) as w:
            w.write(res, counts)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.npz"]


def _open_files() -> set[str]:
    """The files this process has open (Linux's /proc)."""
    fds = Path("/proc/self/fd")
    out = set()
    for fd in fds.iterdir():
        try:
            out.add(os.readlink(fd))
        except OSError:  # the folder's own descriptor, gone by now
            pass
    return out


@pytest.mark.skipif(not Path("/proc/self/fd").is_dir(), reason="needs Linux's /proc/self/fd")
@pytest.mark.parametrize("ext", [".npz", ".csv", ".mat"])
def test_load_result_reads_each_format_back_and_closes_its_file(tmp_path, counts, ext):
    out_path = tmp_path / f"out{ext}"
    whole = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="fir")
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=whole.delay, method="fir",
                      settings=whole.settings, csv_quantities=QUANTITIES) as w:
        w.write(whole, counts)
    back = load_result(out_path)
    assert str(out_path.resolve()) not in _open_files()
    np.testing.assert_allclose(back.zero_lag, whole.zero_lag, rtol=0,
                               atol=5e-4 if ext == ".csv" else 0)  # the CSV: 0.001 pulse
    assert np.isnan(back.gains).all() and np.isnan(whole.gains).all()  # fir has no gains: NaN
    assert (back.method, back.delay, back.fs) == ("fir", whole.delay, 4000.0)


def test_load_result_names_what_is_missing(tmp_path):
    path = tmp_path / "bare.npz"
    np.savez(path, zero_lag=np.zeros(3), fir=np.zeros(3), stripped=np.zeros(3))
    with pytest.raises(InputError, match=r"bare\.npz: missing array\(s\) gains, fs, delay"):
        load_result(path)
