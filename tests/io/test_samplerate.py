"""rlgdemod.io.samplerate: the one rule for the sample rate, and time columns."""

import numpy as np
import pytest

from rlgdemod.errors import InputError
from rlgdemod.io.samplerate import (TimeBase, find_time_name, gap_warning, resolve_sample_rate,
                                    time_column_kind, timebase_from_values)


@pytest.mark.parametrize("name, kind", [
    ("time_s", ("s", 1.0)), ("t", ("s", 1.0)), ("Time [ms]", ("s", 1e-3)), ("time_us", ("s", 1e-6)),
    ("timestamp", ("s", 1.0)), ("seconds", ("s", 1.0)), ("sample", ("samples", 1.0)),
    ("sample_number", ("samples", 1.0)), ("index", ("samples", 1.0)),
    ("counts", None), ("gyro_x", None), ("temperature", None), ("tilt", None)])
def test_time_column_kind(name, kind):
    assert time_column_kind(name) == kind


def test_find_time_name():
    assert find_time_name(["counts_x", "time_s", "t"]) == "time_s"
    assert find_time_name(["counts"]) is None


def test_rate_of_a_time_column_in_seconds_and_milliseconds():
    t = np.round(np.arange(5000) / 8000.0, 6)  # printed with 6 decimals, as a logger does
    assert timebase_from_values(t, "time_s").fs == 8000.0
    assert timebase_from_values(t * 1e3, "time_ms").fs == 8000.0
    gappy = np.round(np.delete(np.arange(3000), [10, 11, 500]) / 3000.0, 6)  # 333/334 us steps
    assert timebase_from_values(gappy, "t").fs == 3000.0
    tb = timebase_from_values(np.delete(np.arange(1000), [10, 11, 500]) / 4000.0, "t")
    assert (tb.fs, tb.gaps, tb.first_gap) == (4000.0, 2, 10)
    assert timebase_from_values(np.arange(100)[::-1], "t").problem.startswith("it does not increase")
    sb = timebase_from_values(np.arange(100), "sample")
    assert sb.fs is None and sb.unit == "samples" and sb.gaps == 0


def test_the_rule():
    tb = TimeBase("time_s", "s", 8000.0, 1.25e-4)
    # --fs wins, with a warning for each source that disagrees
    fs, notes, how = resolve_sample_rate("r.csv", 4000.0, 8000.0, tb)
    assert fs == 4000.0 and how == "--fs" and len(notes) == 2
    assert "--fs 4000 Hz differs from the file's fs 8000 Hz" in notes[0]
    assert "time column 'time_s', whose step of 0.000125 s is 8000 Hz" in notes[1]
    assert resolve_sample_rate("r.csv", 8000.0, 8000.0, tb)[1] == []
    # no --fs: the file's fs and its time column must agree
    with pytest.raises(InputError, match=r"r\.csv: the file's fs 4000 Hz and its time column "
                                         r"'time_s' .*8000 Hz\) disagree; give the right rate "
                                         r"with --fs HZ"):
        resolve_sample_rate("r.csv", None, 4000.0, tb)
    assert resolve_sample_rate("r.csv", None, 8000.0, tb)[:2] == (8000.0, [])
    assert resolve_sample_rate("r.csv", None, None, tb)[0] == 8000.0
    assert resolve_sample_rate("r.csv", None, 2000.0, None)[0] == 2000.0
    with pytest.raises(InputError, match=r"r\.csv: the file does not say its sample rate.*--fs HZ"):
        resolve_sample_rate("r.csv", None, None, TimeBase("sample", "samples", None))
    assert resolve_sample_rate("r.csv", 8000.0 * (1 + 5e-4), None, tb)[1] == []  # within 0.1 %


def test_gap_warning_names_the_flag():
    tb = timebase_from_values(np.delete(np.arange(1000), [10]), "sample_number")
    text = gap_warning("r.csv", tb, 4000.0)
    assert "skips samples 1 time(s) (first before sample 10)" in text
    assert text.endswith("give --time-column sample_number to bridge the gaps")
    assert gap_warning("r.csv", timebase_from_values(np.arange(10), "sample"), 4000.0) is None
