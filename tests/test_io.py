"""rlgdemod.io: every input format, chunked reading, unwrapping, and errors that name the place."""

import json

import numpy as np
import pytest

import rlgdemod
from rlgdemod.errors import InputError
from rlgdemod.io import NpzMetadata, ResultWriter, load_result, npz_metadata, open_counts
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


@pytest.mark.parametrize("ext", [".npz", ".csv"])
def test_writer_streams_one_output_row_per_input_sample(tmp_path, counts, ext):
    out_path = tmp_path / ("out" + ext)
    demod = rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0, n_axes=1)
    with ResultWriter(out_path, len(counts), 1, fs=4000.0, delay=demod.delay, method="kalman",
                      settings=demod.settings) as w:
        for chunk in np.array_split(counts, 5):
            w.write(demod.process(chunk), chunk)
    whole = rlgdemod.demodulate(counts, method="kalman-paper", dither_hz=343.0)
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


def test_counts_beyond_2_pow_53_are_refused_by_sample():
    from rlgdemod._counter import as_counts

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


def test_npz_metadata_reads_what_simulate_writes(tmp_path):
    from rlgdemod.cli_simulate import write_record
    from rlgdemod.simulate import simulate

    rec = simulate("static", 0.2, seed=3, pulse_arcsec=0.5, counter_bits=16)
    p = tmp_path / "sim.npz"
    write_record(rec, p)
    meta = npz_metadata(p, read_truth=True)
    assert (meta.fs, meta.counter_bits, meta.pulse_arcsec) == (rec.fs, 16, 0.5)
    np.testing.assert_array_equal(meta.truth, rec.truth)
    assert npz_metadata(p).truth is None  # the truth only when asked for


def test_npz_metadata_of_a_bare_archive_is_all_none(tmp_path):
    p = tmp_path / "bare.npz"
    np.savez(p, counts=np.arange(5), params_json=np.array("not json"))
    meta = npz_metadata(p, read_truth=True)
    assert meta == NpzMetadata() and meta.truth is None


@pytest.mark.parametrize("fields, match", [
    ({"fs": np.array([4000.0, 8000.0])},
     r"bad\.npz: 'fs' must be one number, got float64 of shape \(2,\)"),
    ({"counter_bits": np.int64(1)},
     r"bad\.npz: counter_bits must be a whole number from 2 to 64, got 1"),
    ({"counter_bits": np.array("sixteen")}, r"bad\.npz: 'counter_bits' must be one number"),
    ({"truth": np.array(["a", "b"])}, r"bad\.npz: array 'truth' is not numeric"),
    ({"fs": np.array([object()], dtype=object)}, r"bad\.npz: 'fs' must be one number"),
])
def test_npz_metadata_names_the_file_and_the_bad_field(tmp_path, fields, match):
    p = tmp_path / "bad.npz"
    np.savez(p, counts=np.arange(5), **fields)
    with pytest.raises(InputError, match=match):
        npz_metadata(p, read_truth=True)


def test_npz_metadata_refuses_what_is_not_an_archive(tmp_path):
    with pytest.raises(InputError, match=r"nope\.npz: no such file"):
        npz_metadata(tmp_path / "nope.npz")
    p = tmp_path / "text.npz"
    p.write_text("counts\n1\n")
    with pytest.raises(InputError, match=r"text\.npz: not a readable \.npz archive"):
        npz_metadata(p)
    q = tmp_path / "array.npz"
    with open(q, "wb") as fh:
        np.save(fh, np.arange(3))
    with pytest.raises(InputError, match=r"array\.npz: not a \.npz archive"):
        npz_metadata(q)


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
