"""rlgdemod.io.readers: every input format, chunked reading, unwrapping, and errors that name the
place."""

import numpy as np
import pytest

import rlgdemod
from rlgdemod.errors import InputError
from rlgdemod.io import open_counts
from conftest import dithered_record


@pytest.fixture
def counts():
    return dithered_record(seconds=0.5, rate=3.0, start=1000, seed=11)[0]


@pytest.mark.parametrize("chunk", [1, 7, 1000, 1 << 18])
def test_npy_roundtrip_in_chunks(tmp_path, counts, chunk):
    p = tmp_path / "c.npy"
    np.save(p, counts)
    src = open_counts(p)
    assert (src.n_samples, src.n_axes) == (len(counts), 1)
    np.testing.assert_array_equal(np.concatenate(list(src.chunks(chunk))), counts)


@pytest.mark.parametrize("fmt, dtype, bits", [("int16", "<i2", 16), ("int32", "<i4", 32),
                                              ("int64", "<i8", 64)])
def test_raw_dumps_unwrap_modulo_their_width(tmp_path, fmt, dtype, bits):
    true = np.cumsum(np.full(5000, 97, dtype=np.int64)) + 2**14  # crosses 2^15 many times
    raw = true.astype(dtype)  # wraps, as a counter does
    p = tmp_path / "c.bin"
    raw.tofile(p)
    src = open_counts(p, fmt=fmt)
    got = np.concatenate(list(src.chunks(333)))
    np.testing.assert_array_equal(got - got[0], true - true[0])


def test_truncated_raw_file(tmp_path):
    p = tmp_path / "c.i32"
    p.write_bytes(b"\x01\x00\x00\x00\x02\x00")
    with pytest.raises(InputError, match=r"c\.i32.*truncated.*6 bytes"):
        open_counts(p)


def test_csv_by_name_index_and_several_axes(tmp_path, counts):
    p = tmp_path / "c.csv"
    other = counts[::-1].copy()
    p.write_text("time,gyro_x,gyro_y\n" + "".join(f"{i / 4000},{a},{b}\n"
                                                   for i, (a, b) in enumerate(zip(counts, other))))
    np.testing.assert_array_equal(open_counts(p, column="gyro_x").read(), counts)
    np.testing.assert_array_equal(open_counts(p, column=2).read(), other)
    both = open_counts(p, column="gyro_x,gyro_y")
    assert both.n_axes == 2
    np.testing.assert_array_equal(both.read(), np.stack([counts, other], axis=1))


def test_csv_errors_name_line_and_column(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text("counts\n1\n2\nabc\n4\n")
    with pytest.raises(InputError, match=r"c\.csv: line 4, column 'counts': 'abc' is not a number"):
        open_counts(p).read()
    with pytest.raises(InputError, match="no column named 'gyro'"):
        open_counts(p, column="gyro")
    q = tmp_path / "empty.csv"
    q.write_text("counts\n")
    with pytest.raises(InputError, match="empty"):
        open_counts(q)


def test_nan_and_fraction_name_the_sample(tmp_path):
    p = tmp_path / "c.npy"
    a = np.arange(100, dtype=np.float64)
    a[57] = np.nan
    np.save(p, a)
    with pytest.raises(InputError, match=r"c\.npy: sample 57 is nan"):
        list(open_counts(p).chunks(10))
    a[57] = 3.5
    np.save(p, a)
    with pytest.raises(InputError, match="sample 57 is not a whole number"):
        open_counts(p).read()


def test_non_numeric_dtype_and_missing_file(tmp_path):
    p = tmp_path / "c.npy"
    np.save(p, np.array(["a", "b"]))
    with pytest.raises(InputError, match="dtype"):
        open_counts(p)
    with pytest.raises(InputError, match="no such file"):
        open_counts(tmp_path / "nope.npy")
    with pytest.raises(InputError, match="extension"):
        open_counts(tmp_path / "c.dat")


def test_counts_beyond_2_pow_53_are_refused_by_sample():
    from rlgdemod.core.counter import as_counts

    a = np.full(10, 2**53 - 5, dtype=np.int64)
    a[7] = 2**53 + 1
    with pytest.raises(InputError, match="sample 7 is beyond"):
        as_counts(a)
    as_counts(a[:7])  # below: fine


def test_csv_integers_are_read_exactly(tmp_path):
    p = tmp_path / "c.csv"
    big = [2**52 + 1, 2**52 + 3, 2**52 + 7]
    p.write_text("counts\n" + "".join(f"{v}\n" for v in big))
    got = open_counts(p).read()
    assert got.dtype == np.int64 and got.tolist() == big


def test_open_counts_takes_fs_and_counter_bits_from_the_npz(tmp_path):
    p = tmp_path / "rec.npz"
    # a 16-bit counter's readings, wrapping
    raw = (np.arange(0, 100_000, 997) % 65536 - 32768).astype(np.int64)
    np.savez(p, counts=raw, fs=np.float64(2000.0), counter_bits=np.int64(16))
    src = open_counts(p)
    assert (src.fs, src.counter_bits) == (2000.0, 16)
    np.testing.assert_array_equal(np.diff(src.read()), 997)
    np.savez(p, counts=raw, counter_bits=np.int64(64))
    assert open_counts(p).counter_bits is None  # 64 bits never wrap: nothing to unwrap
    np.savez(p, counts=raw, fs=np.array("fast"))
    with pytest.raises(InputError, match=r"rec\.npz: 'fs' must be one number"):
        open_counts(p)


def test_open_counts_refuses_a_npy_named_npz(tmp_path):
    p = tmp_path / "array.npz"
    with open(p, "wb") as fh:
        np.save(fh, np.arange(3))
    with pytest.raises(InputError, match=r"array\.npz: not a \.npz archive .*--format npy"):
        open_counts(p)
    np.testing.assert_array_equal(open_counts(p, fmt="npy").read(), [0, 1, 2])


# --------------------------------------------------------------------------------------------------
# input fixes: layout, axes, float32, narrow integers, --column for arrays, CSV comments and BOM


def test_an_array_stored_axes_by_samples_is_refused_with_its_shape(tmp_path, counts):
    three = np.stack([counts, counts + 5, counts - 5], axis=1)
    p = tmp_path / "threeT.npy"
    np.save(p, three.T)  # (3, n): n "axes" of 3 samples
    with pytest.raises(InputError, match=rf"threeT\.npy: shape \(3, {len(counts)}\) reads as "
                                         rf"{len(counts)} axes of 3 samples; .*transpose it"):
        open_counts(p)
    with pytest.raises(InputError, match=r"counts: shape \(3, \d+\) reads as \d+ axes .*transpose"):
        rlgdemod.demodulate(three.T, fs=4000.0, dither_hz=343.0, method="kalman-paper")
    wide = np.zeros((1000, 65), dtype=np.int64)  # more rows than columns, but 65 axes
    np.save(p, wide)
    with pytest.raises(InputError, match=r"threeT\.npy: shape \(1000, 65\) reads as 65 axes.*at "
                                         r"most 64"):
        open_counts(p)
    with pytest.raises(InputError, match="n_gyros must be 1 to 64, got 1000"):
        rlgdemod.Demodulator(fs=4000.0, n_gyros=1000, dither_hz=343.0)
    np.save(p, three)  # the right way round
    assert open_counts(p).n_axes == 3


def test_a_npy_with_no_axes_names_the_file(tmp_path):
    p = tmp_path / "empty2d.npy"
    np.save(p, np.zeros((100, 0), dtype=np.int64))
    with pytest.raises(InputError, match=r"empty2d\.npy: shape \(100, 0\) has no axes"):
        open_counts(p)


def test_non_finite_and_fractional_counts_name_the_axis_and_print_plain_numbers(tmp_path):
    a = np.zeros((100, 3))
    a[57, 2] = np.inf
    p = tmp_path / "three.npy"
    np.save(p, a)
    with pytest.raises(InputError, match=r"three\.npy: sample 57, axis 2 is inf"):
        open_counts(p).read()
    a[57, 2] = 0.25
    np.save(p, a)
    with pytest.raises(InputError, match=r"sample 57, axis 2 is not a whole number of pulses "
                                         r"\(0\.25\);") as e:
        list(open_counts(p).chunks(10))
    assert "np.float64" not in str(e.value)
    with pytest.raises(InputError, match=r"counts: sample 3 is not a whole number of pulses "
                                         r"\(0\.00025\)"):
        rlgdemod.demodulate(np.array([0.0, 1.0, 2.0, 0.00025]), fs=4000.0)


def test_float32_counts_beyond_2_pow_24_are_refused(tmp_path):
    exact = np.arange(1000, dtype=np.int64) + (2**24 - 500)
    p = tmp_path / "f32.npy"
    np.save(p, exact.astype(np.float32))  # 2^24 + 1 is stored as 2^24: silently a pulse off
    with pytest.raises(InputError, match=r"f32\.npy: sample 500 is 16777216\.0, at or beyond "
                                         r"\+-2\^24 \(16777216\), where float32 .*int64 or float64"):
        open_counts(p).read()
    np.save(p, exact[:500].astype(np.float32))  # below 2^24: every whole number is exact
    assert open_counts(p).read()[-1] == 2**24 - 1
    np.save(p, exact.astype(np.float64))  # float64 holds them all
    assert open_counts(p).read()[501] == 2**24 + 1
    with pytest.raises(InputError, match=r"counts: sample 0 is -16777716\.0, at or beyond"):
        rlgdemod.demodulate(-exact[::-1].astype(np.float32), fs=4000.0)


@pytest.mark.parametrize("dtype", ["int8", "uint8", "int16", "uint16", "int32", "uint32"])
@pytest.mark.parametrize("ext", [".npy", ".npz"])
def test_narrow_integer_arrays_are_unwrapped_modulo_their_width(tmp_path, dtype, ext):
    width = 8 * np.dtype(dtype).itemsize
    step = min(97, 2 ** (width - 2))
    true = np.arange(3000, dtype=np.int64) * step + 5  # crosses the type's range many times
    raw = (true % 2**width).astype(np.uint64).astype(dtype)  # what a wrapping counter shows
    p = tmp_path / ("c" + ext)
    if ext == ".npy":
        np.save(p, raw)
    else:
        np.savez(p, counts=raw)
    src = open_counts(p)
    assert (src.counter_bits, src.counter_bits_from) == (width, f"{dtype} samples")
    assert src.unwrap_note == f", unwrapped as a {width}-bit counter: {dtype} samples"
    got = np.concatenate(list(src.chunks(333)))
    np.testing.assert_array_equal(got - got[0], true - true[0])
    assert open_counts(p, counter_bits=width - 1).counter_bits == width - 1  # the flag overrides
    with pytest.raises(InputError, match=rf"counter_bits {width + 1} is wider than the file's "
                                         rf"{width}-bit samples \({dtype}\)"):
        open_counts(p, counter_bits=width + 1)


def test_wide_and_float_arrays_are_not_unwrapped_and_npz_metadata_comes_first(tmp_path):
    p = tmp_path / "c.npy"
    for dtype in ("int64", "uint64", "float64", "float32"):
        np.save(p, np.arange(10).astype(dtype))
        src = open_counts(p)
        assert (src.counter_bits, src.unwrap_note) == (None, "")
    q = tmp_path / "c.npz"
    np.savez(q, counts=np.arange(10, dtype=np.int32), counter_bits=np.int64(20))
    assert (open_counts(q).counter_bits, open_counts(q).counter_bits_from) == \
        (20, "the file's counter_bits")
    np.savez(q, counts=np.arange(10, dtype=np.int64), counter_bits=np.int64(64))
    assert open_counts(q).counter_bits is None


@pytest.mark.parametrize("ext", [".npy", ".npz"])
def test_column_picks_the_axes_of_an_array(tmp_path, counts, ext):
    three = np.stack([counts, counts + 5, counts - 5], axis=1)
    p = tmp_path / ("c" + ext)
    np.save(p, three) if ext == ".npy" else np.savez(p, counts=three)
    one = open_counts(p, column="2")
    assert one.n_axes == 1
    np.testing.assert_array_equal(np.concatenate(list(one.chunks(97))), three[:, 2])
    two = open_counts(p, column="2, 0")
    assert two.n_axes == 2
    np.testing.assert_array_equal(two.read(), three[:, [2, 0]])
    np.testing.assert_array_equal(open_counts(p, column=1).read(), three[:, 1])
    assert open_counts(p).n_axes == 3  # default: every axis
    with pytest.raises(InputError, match=rf"c\{ext}: no column 3; the array has 3 columns \(axes\): "
                                         r"0 to 2"):
        open_counts(p, column="0,3")
    with pytest.raises(InputError, match=rf"c\{ext}: column 'gyro_x': an array's columns have no "
                                         r"names; choose axes by 0-based index \(0 to 2\)"):
        open_counts(p, column="gyro_x")
    bad = three.astype(np.float64)
    bad[10, 2] = np.nan
    np.save(p, bad) if ext == ".npy" else np.savez(p, counts=bad)
    with pytest.raises(InputError, match=r"sample 10, axis 2 is nan"):  # the file's axis number
        open_counts(p, column="0,2").read()
    with pytest.raises(InputError, match=rf"c\{ext}: axis 2: sample 10 is nan"):
        open_counts(p, column="2").read()


def test_column_of_a_1d_array_and_of_a_raw_dump(tmp_path, counts):
    p = tmp_path / "c.npy"
    np.save(p, counts)
    np.testing.assert_array_equal(open_counts(p, column="0").read(), counts)
    with pytest.raises(InputError, match=r"no column 1; the array has one axis \(a 1-D array\)"):
        open_counts(p, column="1")
    r = tmp_path / "c.i32"
    counts.astype("<i4").tofile(r)
    # a raw dump's columns are its --axes (interleaved), here one
    with pytest.raises(InputError, match=r"c\.i32: no column 1; the array has one axis"):
        open_counts(r, column="1")


def test_csv_with_a_byte_order_mark_is_read_by_column_name(tmp_path, counts):
    p = tmp_path / "bom.csv"
    p.write_bytes(b"\xef\xbb\xbf" + ("time,counts\n" + "".join(f"{i},{c}\n" for i, c in
                                                                enumerate(counts))).encode())
    np.testing.assert_array_equal(open_counts(p, column="counts").read(), counts)
    np.testing.assert_array_equal(open_counts(p, column="time").read(), np.arange(len(counts)))
    assert open_counts(p).columns == ["counts"]


def test_csv_comment_lines_are_skipped_anywhere_and_give_fs(tmp_path, counts):
    p = tmp_path / "c.csv"
    body = [f"{c}\n" for c in counts]
    body.insert(100, "# a note in the middle\n")
    p.write_text("# recorded 2024 on the rate table\n# fs=8000 counter_bits=32\n\n\ncounts\n"
                 + "".join(body) + "# the end\n")
    src = open_counts(p)
    assert (src.n_samples, src.fs, src.counter_bits) == (len(counts), 8000.0, 32)
    assert src.counter_bits_from == "the file's counter_bits"
    np.testing.assert_array_equal(np.concatenate(list(src.chunks(37))), counts)
    assert open_counts(p, counter_bits=20).counter_bits == 20  # the flag overrides
    p.write_text("# fs=fast\ncounts\n1\n2\n")
    with pytest.raises(InputError, match=r"c\.csv: comment 'fs=fast' is not a positive number"):
        open_counts(p)
    p.write_text("counts\n1\n2\n")
    assert (open_counts(p).fs, open_counts(p).counter_bits) == (None, None)


def test_csv_with_blank_lines_before_its_header(tmp_path, counts):
    p = tmp_path / "c.csv"
    p.write_text("\n\n  \ncounts\n" + "".join(f"{c}\n" for c in counts))
    src = open_counts(p)
    assert src.n_samples == len(counts)
    np.testing.assert_array_equal(src.read(), counts)


def test_csv_defaults_to_its_counts_columns(tmp_path, counts):
    p = tmp_path / "c.csv"
    p.write_text("time_s,counts\n" + "".join(f"{i / 4000},{c}\n" for i, c in enumerate(counts)))
    src = open_counts(p)
    assert src.columns == ["counts"]
    np.testing.assert_array_equal(src.read(), counts)
    three = np.stack([counts, counts + 1, counts + 2], axis=1)
    for names in (["counts_x", "counts_y", "counts_z"], ["counts_0", "counts_1", "counts_2"]):
        p.write_text(f"index,{','.join(names)}\n" + "".join(
            f"{i},{a},{b},{c}\n" for i, (a, b, c) in enumerate(three)))
        src = open_counts(p)
        assert (src.n_axes, src.columns) == (3, names)
        np.testing.assert_array_equal(src.read(), three)


def test_csv_errors_name_the_column_taken_by_default(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("time_s,gyro\n" + "".join(f"{i / 4000},{i}\n" for i in range(10)))
    src = open_counts(p)  # a time column is not the counts: it gives the rate
    assert src.columns == ["gyro"] and src.timebase.fs == 4000.0
    p.write_text("angle,gyro\n" + "".join(f"{i / 4000},{i}\n" for i in range(10)))
    with pytest.raises(InputError) as e:
        open_counts(p).read()
    assert str(e.value).endswith("t.csv: column 'angle' (the first; choose one with --column): "
                                 "sample 1 is not a whole number of pulses (0.00025); scale an "
                                 "interpolating counter to integer units first")
    p.write_text("a,b\n1,x\n")
    with pytest.raises(InputError, match=r"t\.csv: line 2, column 'b': 'x' is not a number"):
        open_counts(p, column="b").read()
    p.write_text("1,2\n3,nan\n")  # no header: columns by number
    with pytest.raises(InputError, match=r"t\.csv: sample 1, column 1 is nan"):
        open_counts(p, column="0,1").read()
    with pytest.raises(InputError, match=r"t\.csv: column 0 \(the first; choose one with "
                                         r"--column\): sample 0 is not a whole"):
        p.write_text("0.5,2\n")
        open_counts(p).read()


def test_csv_chunk_memory_is_a_few_bytes_per_row(tmp_path):
    # demod reads up to 2^23 rows in its first chunk: as Python lists of ints that was ~250 bytes
    # a row (2 GB); parsed into an int64 buffer it is 8, plus the buffer's growth.
    import tracemalloc

    n = 200_000
    path = tmp_path / "big.csv"
    path.write_text("counts\n" + "\n".join(str(1_000_000_007 + 3 * k) for k in range(n)) + "\n")
    src = open_counts(path)
    tracemalloc.start()
    chunk = next(src.chunks(first_samples=1 << 23))
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert chunk.shape == (n,) and chunk.dtype == np.int64
    assert chunk[0] == 1_000_000_007 and chunk[-1] == 1_000_000_007 + 3 * (n - 1)
    assert peak / n < 48, f"{peak / n:.0f} bytes per row"


def test_csv_chunk_turns_float_at_a_fraction_and_names_it(tmp_path):
    path = tmp_path / "frac.csv"
    path.write_text("counts\n1\n2\n3.5\n4\n")
    with pytest.raises(InputError, match=r"sample 2 .*3\.5"):
        list(open_counts(path).chunks())
    path.write_text("counts\n1\n99999999999999999999\n")
    with pytest.raises(InputError, match="line 3, column 'counts'.*beyond the int64 range"):
        list(open_counts(path).chunks())


def test_headerless_csv_with_trailing_commas_keeps_its_first_sample(tmp_path):
    path = tmp_path / "trail.csv"
    path.write_text("".join(f"{v},\n" for v in (10, 11, 13, 16)))
    assert open_counts(path).read().tolist() == [10, 11, 13, 16]


