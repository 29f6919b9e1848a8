"""rlgdemod.io.matfile and open_counts on .mat (v5 by scipy.io, v7.3 by h5py) and HDF5 files."""

import sys

import h5py
import numpy as np
import pytest
import scipy.io

from rlgdemod.errors import InputError
from rlgdemod.io import open_counts
from rlgdemod.io.matfile import is_mat_v73, open_named_arrays


@pytest.fixture
def three():
    rng = np.random.default_rng(4)
    return np.cumsum(rng.integers(-40, 40, (2000, 3)), axis=0).astype(np.int64)


def test_mat_v5_matrix_vector_and_fs(tmp_path, three):
    p = tmp_path / "rec.mat"
    scipy.io.savemat(p, {"gyro": three.astype(np.int32), "fs": 4000.0, "note": "bench 3"})
    src = open_counts(p)
    assert (src.n_axes, src.fs, src.columns, src.counter_bits) == (3, 4000.0, ["gyro"], 32)
    np.testing.assert_array_equal(src.read(), three)
    q = tmp_path / "vec.mat"
    scipy.io.savemat(q, {"counts": three[:, 0].astype(float)})  # saved as a 1 x n row
    np.testing.assert_array_equal(open_counts(q).read(), three[:, 0])


def test_mat_v73_written_by_h5py_reads_as_matlab_shapes(tmp_path, three, save_mat73):
    p = tmp_path / "rec73.mat"
    save_mat73(p, {"counts": three.astype(float), "fs": 4000.0, "t": np.arange(2000) / 4000})
    assert is_mat_v73(p)
    src = open_counts(p)
    assert (src.n_samples, src.n_axes, src.fs) == (2000, 3, 4000.0)
    assert src.timebase.fs == 4000.0
    np.testing.assert_array_equal(src.read(), three)


def test_hdf5_dataset_by_path_attributes_and_listing(tmp_path, three):
    p = tmp_path / "rec.h5"
    with h5py.File(p, "w") as f:
        g = f.create_group("imu")
        g.attrs["fs"] = 2000.0
        g.create_dataset("gyro", data=three)
        g.create_dataset("temperature", data=np.full(2000, 21.5))
    with pytest.raises(InputError, match=r"rec\.h5: several arrays could be the counts \(HDF5\): "
                                         r"imu/gyro \(2000, 3\) int64, imu/temperature \(2000,\) "
                                         r"float64; choose one with --variable NAME"):
        open_counts(p)
    for name in ("imu/gyro", "/imu/gyro", "gyro"):
        src = open_counts(p, variable=name)
        assert src.fs == 2000.0 and src.columns == ["imu/gyro"]
        np.testing.assert_array_equal(np.concatenate(list(src.chunks(333))), three)
    with pytest.raises(InputError, match=r"no array 'gyros' \(HDF5\); it holds: imu/gyro"):
        open_counts(p, variable="gyros")


def test_mat_listing_when_missing_or_ambiguous(tmp_path):
    p = tmp_path / "two.mat"
    scipy.io.savemat(p, {"a": np.arange(10.0), "b": np.arange(10.0), "fs": 100.0})
    with pytest.raises(InputError, match=r"two\.mat: several arrays could be the counts \(MAT v5\): "
                                         r"a \(10,\) float64, b \(10,\) float64, fs \(scalar\)"):
        open_counts(p)
    with pytest.raises(InputError, match=r"no array 'c' \(MAT v5\); it holds: a"):
        open_counts(p, variable="c")
    np.testing.assert_array_equal(open_counts(p, variable="b").read(), np.arange(10))
    e = tmp_path / "none.mat"
    scipy.io.savemat(e, {"fs": 100.0, "label": "x"})
    with pytest.raises(InputError, match=r"no array of counts \(MAT v5\); it holds: fs \(scalar\), "
                                         r"label \(not numeric\)"):
        open_counts(e)


def test_not_a_mat_file(tmp_path):
    p = tmp_path / "bad.mat"
    p.write_bytes(b"hello, not matlab" * 20)
    with pytest.raises(InputError, match=r"bad\.mat: not a readable \.mat file"):
        open_counts(p)


def test_named_arrays_skip_time_truth_and_pickoff(tmp_path, three):
    p = tmp_path / "rec.mat"
    scipy.io.savemat(p, {"time_s": np.arange(2000) / 4000, "gyro": three[:, 0].astype(float),
                         "truth": three[:, 0] + 0.5})
    f = open_named_arrays(p)
    assert f.choose(None)[0] == "gyro"


def test_without_h5py_it_says_which_extra(tmp_path, monkeypatch, three):
    p = tmp_path / "rec.h5"
    with h5py.File(p, "w") as f:
        f.create_dataset("counts", data=three)
    monkeypatch.setitem(sys.modules, "h5py", None)  # import h5py raises ImportError
    with pytest.raises(InputError, match=r"rec\.h5: reading an HDF5 file needs h5py: pip install "
                                         r"'rlgdemod\[hdf5\]'"):
        open_counts(p)
