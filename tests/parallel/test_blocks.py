"""rlgdemod.parallel.blocks: a segment task's window of the record, and its rows of the outputs."""

import pickle

import numpy as np
import pytest

pytest.importorskip("dask", reason="dask is not installed (pip install 'rlgdemod[dask]')")

import dask.array as da  # noqa: E402

from rlgdemod.parallel import blocks  # noqa: E402


@pytest.fixture
def record(tmp_path):
    x = np.arange(50_000, dtype=np.int64).reshape(25_000, 2) * 3 - 7
    path = tmp_path / "rec.npy"
    np.save(path, x)
    return x, path


def test_a_window_of_a_npy_reads_its_samples_by_offset_and_carries_no_data(record):
    x, path = record
    arr = blocks.from_npy(path, 4000)
    w = blocks.window(arr, 3999, 12_001)  # across three chunks
    assert isinstance(w, blocks.Window) and w.shape == (8002, 2) and len(w) == 8002
    wire = pickle.dumps(w)
    assert len(wire) < 2000  # the path and the bounds, not 128 kB of samples
    assert np.array_equal(np.asarray(pickle.loads(wire)), x[3999:12_001])


def test_a_window_of_any_dask_array_computes_only_its_chunks(record):
    x, _ = record
    arr = da.from_array(x, chunks=(1000, 2)) + 0  # no reader registered: through the graph
    w = blocks.window(arr, 2500, 4100)
    assert isinstance(w, blocks.Window)
    # culled: the window's three chunks (of 25) and what derives them, not the whole graph
    assert len(w._piece.dask) < len(arr.dask) // 4
    assert np.array_equal(w.read(), x[2500:4100])
    assert np.array_equal(blocks.read(arr, 0, 1), x[:1])


def test_a_numpy_record_is_sliced():
    x = np.arange(10)
    w = blocks.window(x, 2, 5)
    assert isinstance(w, np.ndarray) and w.tolist() == [2, 3, 4]


@pytest.mark.parametrize("shape, dtype", [((100,), np.float64), ((100, 3), np.int64),
                                          ((100, 3, 2), np.float64), ((100,), np.uint8)])
def test_write_rows_writes_in_place_exactly_those_rows(tmp_path, shape, dtype):
    path = tmp_path / "out.npy"
    np.lib.format.open_memmap(path, mode="w+", dtype=dtype, shape=shape).flush()
    rng = np.random.default_rng(0)
    full = (rng.uniform(0, 200, size=shape)).astype(dtype)
    for a, b in ((40, 100), (0, 17), (17, 40)):  # any order, as the tasks finish
        blocks.write_rows(path, a, full[a:b])
    got = np.load(path)
    assert got.dtype == dtype and got.shape == shape and np.array_equal(got, full)
    blocks.write_rows(path, 0, full[:0])  # nothing to write: the file is untouched
    assert np.array_equal(np.load(path), full)


def test_write_rows_refuses_rows_that_do_not_fit(tmp_path):
    path = tmp_path / "out.npy"
    np.lib.format.open_memmap(path, mode="w+", dtype=np.float64, shape=(10, 2)).flush()
    with pytest.raises(ValueError, match="do not fit"):
        blocks.write_rows(path, 8, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="do not fit"):
        blocks.write_rows(path, 0, np.zeros((3, 3)))
    assert not np.load(path).any()


def test_create_npy_makes_the_file_open_memmap_would(tmp_path):
    """Zeros of the shape and dtype, the same header, written without mapping (no msync)."""
    from rlgdemod.parallel.blocks import RowWriter, create_npy

    for shape, dtype in (((1000,), np.float64), ((1000, 2), np.float64), ((7, 3), np.int64),
                         ((1000,), np.uint8)):
        a, b = tmp_path / "a.npy", tmp_path / "b.npy"
        create_npy(a, shape, dtype)
        np.lib.format.open_memmap(b, mode="w+", dtype=dtype, shape=shape).flush()
        assert a.read_bytes() == b.read_bytes()
        with RowWriter(a) as w:
            w.write(2, np.ones((3,) + shape[1:], dtype=dtype))
        got = np.load(a)
        assert got.shape == shape and got.dtype == dtype and got.sum() == 3 * np.prod(shape[1:])


def test_a_window_reads_by_pieces_what_it_reads_whole(record):
    """By offset, a piece at a time, where it has a reader; a Dask array's window whole (its
    chunks computed once), then sliced; a NumPy block sliced."""
    x, path = record
    for arr in (blocks.from_npy(path, 4000), da.from_array(x, chunks=3000)):
        w = blocks.window(arr, 3999, 12_001)
        got = list(w.pieces(1000))
        assert [a for a, _ in got] == list(range(3999, 12_001, 1000))
        assert max(p.shape[0] for _, p in got) == 1000
        assert np.array_equal(np.concatenate([p for _, p in got]), x[3999:12_001])
    got = list(blocks.pieces(x[10:2010], 10, 700))
    assert [a for a, _ in got] == [10, 710, 1410]
    assert np.array_equal(np.concatenate([p for _, p in got]), x[10:2010])
