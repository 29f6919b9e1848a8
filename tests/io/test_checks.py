"""rlgdemod.io.checks: the plausibility checks, one by one."""

import numpy as np
import pytest

from rlgdemod.errors import InputError
from rlgdemod.io.checks import (MAX_MEDIAN_STEP, check_fits_width, check_steps, dither_findings,
                                wrap_error, wrap_width)


def _ramp(n=5000, step=37, start=0):
    return start + step * np.arange(n, dtype=np.int64)


@pytest.mark.parametrize("bits", [8, 16, 24, 32])
@pytest.mark.parametrize("signed", [True, False])
def test_a_wrapping_counter_is_recognised_at_its_width(bits, signed):
    step = 3 if bits == 8 else 97
    top = 1 << (bits - 1) if signed else 1 << bits  # where the counter's readings wrap
    true = top - 20 * step + step * np.arange(100)
    raw = true - (true >= top) * (1 << bits)  # as the counter reads them
    found = wrap_width(raw, None)
    assert found is not None and found[0] == bits and found[1] == 20
    assert found[2] == step - (1 << bits)
    text = str(wrap_error("rec.csv", found, 0))
    assert f"jump by {step - (1 << bits)} at sample 19 to 20" in text
    assert f"give --counter-bits {bits}" in text and "--counter-bits 64 if the jumps are real" in text


def test_no_wrap_in_unwrapped_counts_or_a_single_glitch():
    assert wrap_width(_ramp(), None) is None
    glitch = _ramp(1000, 5)
    glitch[500] += 1 << 20  # a read error: one sample off, not a wrap
    assert wrap_width(glitch, None) is None
    assert wrap_width(np.array([3]), None) is None


def test_wrap_across_two_chunks():
    assert wrap_width(np.array([-32760, -32750]), np.array([32760])) == (16, 0, -65520)


def test_values_beyond_the_width():
    check_fits_width(np.array([-128, 255]), 8, "counter_bits given", "r.npy", 0)
    with pytest.raises(InputError, match=r"r\.npy: sample 11 is 3000000, which an 8-bit counter "
                                         r"cannot read \(-128 to 255; counter_bits given\): these "
                                         r"counts need at least 22 bits"):
        check_fits_width(np.array([5, 3_000_000]), 8, "counter_bits given", "r.npy", 10)


def test_steps_no_gyro_makes():
    check_steps(_ramp(step=int(MAX_MEDIAN_STEP) // 2), "r", raw_dump=False)
    big = _ramp(step=int(MAX_MEDIAN_STEP) * 3)
    with pytest.raises(InputError, match=r"r: the counts step by a median of 3e\+05 pulses.*"
                                         r"--column, --variable"):
        check_steps(big, "r", raw_dump=False)
    with pytest.raises(InputError, match=r"\(axis 1\).*--axes N"):
        check_steps(np.stack([_ramp(), big], axis=1), "r", raw_dump=True)


def test_dither_no_gyro_has():
    ok = [{"autoconfig": {"dither_hz_found": 343.0, "dither_amplitude_pulses": 500.0}}]
    assert dither_findings(ok, "r") == []
    assert dither_findings([{"dither_hz": 1333.0}], "r") == []  # given, not found: not checked
    with pytest.raises(InputError, match=r"r: the dither found at 1333.3 Hz \(1.3e\+09 pulses\) is "
                                         r"larger than any gyro's.*--axes N.*give --dither-hz "
                                         r"1333.3"):
        dither_findings([{"autoconfig": {"dither_hz_found": 1333.3,
                                         "dither_amplitude_pulses": 1.3e9}}], "r", raw_dump=True)
    slow = [ok[0], {"autoconfig": {"dither_hz_found": 171.5, "dither_amplitude_pulses": 500.0}}]
    (line,) = dither_findings(slow, "r")
    assert line.startswith("r (gyro 1): the dither found at 171.5 Hz (500 pulses) is slower than "
                           "gyros dither (200 to 1000 Hz)") and "give --dither-hz 171.5" in line
    tiny = [{"autoconfig": {"dither_hz_found": 400.0, "dither_amplitude_pulses": 0.2}}]
    assert "smaller than a gyro's mechanical dither" in dither_findings(tiny, "r")[0]


def test_a_dither_at_fs_over_n_in_a_raw_dump_is_n_interleaved_axes():
    found = [{"fs_hz": 4000.0, "autoconfig": {"dither_hz_found": 1333.4,
                                              "dither_amplitude_pulses": 1390.0}}]
    with pytest.raises(InputError, match=r"rec\.i32: the dither found at 1333.4 Hz \(1.39e\+03 "
                                         r"pulses\) is fs/3 \(4000/3 Hz\), the mark of 3 axes "
                                         r"interleaved in one dump: give --axes 3"):
        dither_findings(found, "rec.i32", raw_dump=True)
    assert len(dither_findings(found, "rec.csv")) == 1  # not a raw dump: a warning only
