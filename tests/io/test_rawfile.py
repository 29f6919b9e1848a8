"""rlgdemod.io.rawfile and raw dumps through open_counts: widths, signs, byte orders, axes."""

import numpy as np
import pytest

from rlgdemod.errors import InputError
from rlgdemod.io import open_counts
from rlgdemod.io.rawfile import RAW_EXTENSIONS, open_raw, raw_dtype


def test_dtypes():
    assert raw_dtype("uint16", "big") == np.dtype(">u2")
    assert raw_dtype("int32") == np.dtype("<i4")
    assert set(RAW_EXTENSIONS.values()) == {"int8", "int16", "int32", "int64", "uint8", "uint16",
                                            "uint32", "uint64"}
    with pytest.raises(InputError, match="byte order must be 'little' or 'big'"):
        raw_dtype("int16", "middle")


@pytest.mark.parametrize("fmt, code", [("uint16", "u2"), ("int16", "i2"), ("uint32", "u4"),
                                       ("int32", "i4"), ("uint8", "u1")])
@pytest.mark.parametrize("order", ["little", "big"])
def test_wrapping_words_of_every_sign_and_order_unwrap(tmp_path, fmt, code, order):
    bits = 8 * int(code[1])
    step = 3 if bits == 8 else 97
    true = np.cumsum(np.full(3000, step, np.int64)) + 17  # wraps many times
    p = tmp_path / "c.bin"
    true.astype(("<" if order == "little" else ">") + code).tofile(p)  # wraps modulo 2^bits
    src = open_counts(p, fmt=fmt, byte_order=order)
    got = np.concatenate(list(src.chunks(333)))
    np.testing.assert_array_equal(got - got[0], true - true[0])
    assert src.counter_bits == bits


def test_interleaved_axes(tmp_path):
    rng = np.random.default_rng(0)
    three = np.cumsum(rng.integers(-50, 50, (1000, 3)), axis=0) + [100, -2_000_000, 7_000_000]
    p = tmp_path / "three.i32"
    three.astype("<i4").tofile(p)
    src = open_counts(p, axes=3)
    assert (src.n_samples, src.n_axes) == (1000, 3)
    np.testing.assert_array_equal(src.read(), three)
    np.testing.assert_array_equal(open_counts(p, axes=3, column="2").read(), three[:, 2])
    # read as one axis, the "steps" between the axes are no gyro's
    with pytest.raises(InputError, match=r"three\.i32: the counts step by a median of .* pulses a "
                                         r"sample.*several axes interleaved \(--axes N\)"):
        open_counts(p).read()


def test_truncated_frames_and_bad_axes(tmp_path):
    p = tmp_path / "c.i16"
    np.arange(10, dtype="<i2").tofile(p)
    with pytest.raises(InputError, match=r"20 bytes is not a whole number of 3 interleaved axes "
                                         r"of 2-byte words"):
        open_raw(p, "int16", axes=3)
    with pytest.raises(InputError, match="--axes must be a whole number of at least 1"):
        open_raw(p, "int16", axes=0)
    with pytest.raises(InputError, match="--axes and --byte-order are for raw dumps"):
        np.save(tmp_path / "c.npy", np.arange(10))
        open_counts(tmp_path / "c.npy", axes=2)
