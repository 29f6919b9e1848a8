"""rlgdemod.io.writers and results: one output row per input sample in each format, read back
as written, nothing left behind on failure."""

import json
import os
from pathlib import Path

import numpy as np
import pytest

import rlgdemod
from rlgdemod.errors import InputError
from rlgdemod.io import ResultWriter, load_result
from conftest import dithered_record


@pytest.fixture
def counts():
    return dithered_record(seconds=0.5, rate=3.0, start=1000, seed=11)[0]


@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_writer_streams_one_output_row_per_input_sample(tmp_path, counts, ext):
    out_path = tmp_path / ("out" + ext)
    demod = rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0, n_gyros=1)
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=demod.delay, method="kalman",
                      settings=demod.settings) as w:
        for chunk in np.array_split(counts, 5):
            w.write(demod.process(chunk), chunk)
    whole = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper", dither_hz=343.0)
    if ext == ".npz":
        back = load_result(out_path)
        np.testing.assert_array_equal(back.zero_lag, whole.zero_lag)
        np.testing.assert_array_equal(back.gains, whole.gains)
        assert back.delay == 40 and back.fs == 4000.0
        assert json.loads(str(np.load(out_path)["settings"]))[0]["fir_taps"] == 81
    else:
        rows = np.loadtxt(out_path, delimiter=",", skiprows=2)
        assert rows.shape == (len(counts), 5)
        np.testing.assert_array_equal(rows[:, 0], whole.zero_lag)  # %.17g round-trips exactly


def test_unwritable_output_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        ResultWriter(tmp_path / "no" / "dir" / "o.npz", 10, 1, fs=4000.0, delay=40, method="k")
    with pytest.raises(InputError, match=".npz or .csv"):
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
        with ResultWriter(out, n_samples=len(counts), n_axes=1, fs=4000.0, delay=res.delay,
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
        with ResultWriter(out, n_samples=len(counts), n_axes=1, fs=4000.0, delay=res.delay,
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
@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_load_result_reads_either_format_back_and_closes_its_file(tmp_path, counts, ext):
    out_path = tmp_path / f"out{ext}"
    whole = rlgdemod.demodulate(counts, fs=4000.0, dither_hz=343.0, method="fir")
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=whole.delay, method="fir",
                      settings=whole.settings) as w:
        w.write(whole, counts)
    back = load_result(out_path)
    assert str(out_path.resolve()) not in _open_files()
    np.testing.assert_array_equal(back.zero_lag, whole.zero_lag)  # %.17g round-trips exactly
    assert np.isnan(back.gains).all() and np.isnan(whole.gains).all()  # fir has no gains: NaN
    assert (back.method, back.delay, back.fs) == ("fir", whole.delay, 4000.0)


def test_load_result_names_what_is_missing(tmp_path):
    path = tmp_path / "bare.npz"
    np.savez(path, zero_lag=np.zeros(3), fir=np.zeros(3), stripped=np.zeros(3))
    with pytest.raises(InputError, match=r"bare\.npz: missing array\(s\) gains, fs, delay"):
        load_result(path)
