"""report.stored: the working copy of a record on disk, read back a block at a time, and a truth
read in blocks from a .npy or an .npz member."""

import numpy as np
import pytest

from rlgdemod.errors import InputError
from rlgdemod.metrics import kernels
from rlgdemod.report.stored import RecordStore, StoredResult, stream_truth


def test_store_gives_back_what_was_appended_as_blocks_and_views(tmp_path, monkeypatch):
    monkeypatch.setattr(kernels, "VIEW_ABOVE_SAMPLES", 1000)
    x = np.random.default_rng(1).standard_normal((5000, 2))
    with RecordStore(tmp_path, n_gyros=2) as store:
        for i in range(0, 5000, 777):
            for j in range(2):
                store.append("zero_lag", j, x[i:i + 777, j])
                for name in ("fir", "stripped", "gain_0", "gain_1"):
                    store.append(name, j, x[i:i + 777, j] * 2)
        zl = store.table("zero_lag")
        assert zl.shape == (5000, 2)
        col = zl[:, 1]
        view = col[100:]  # longer than VIEW_ABOVE_SAMPLES: nothing read yet, a Blocks
        assert isinstance(view, kernels.Blocks) and view.size == 4900
        np.testing.assert_array_equal(view[5:905], x[105:1005, 1])
        np.testing.assert_array_equal(zl[10:20], x[10:20])
        res = StoredResult(store, fs=4000.0, delay=40, method="kalman", settings=[{}, {}],
                           gain_names=("w1", "w2"))
        np.testing.assert_array_equal(res.gains[:, 3][0:50], 2 * x[:50, 1])
        root = store.root
        assert root.exists()
    assert not root.exists()  # removed on leaving


@pytest.mark.parametrize("suffix", [".npy", ".npz"])
@pytest.mark.parametrize("shape", [(70_001,), (70_001, 3)])
def test_stream_truth_reads_npy_and_npz_members_in_blocks(tmp_path, suffix, shape):
    truth = np.random.default_rng(2).standard_normal(shape).astype(np.float32)
    path = tmp_path / f"t{suffix}"
    if suffix == ".npy":
        np.save(path, truth)
    else:
        np.savez_compressed(path, counts=np.zeros(3), truth=truth)
    got_shape, blocks = stream_truth(path)
    assert got_shape == shape
    parts = list(blocks(rows=10_000))
    assert len(parts) == 8 and all(p.dtype == np.float64 for p in parts)
    np.testing.assert_array_equal(np.concatenate(parts).reshape(shape), truth)


def test_stream_truth_declines_what_it_cannot_stream(tmp_path):
    np.savez(tmp_path / "a.npz", counts=np.zeros(3))  # no truth member
    assert stream_truth(tmp_path / "a.npz") is None
    np.save(tmp_path / "f.npy", np.asfortranarray(np.zeros((4, 3))))
    assert stream_truth(tmp_path / "f.npy") is None
    (tmp_path / "t.csv").write_text("truth\n1\n")
    assert stream_truth(tmp_path / "t.csv") is None
    (tmp_path / "bad.npy").write_bytes(b"not an array at all")
    with pytest.raises(InputError, match="bad.npy: not a readable .npy array"):
        stream_truth(tmp_path / "bad.npy")
