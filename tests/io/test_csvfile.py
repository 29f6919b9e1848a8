"""rlgdemod.io.csvfile: csv_block's fast path (numpy.loadtxt on sub-blocks of lines) gives the blocks
and the messages of the row-by-row parser."""

import re

import numpy as np
import pytest

from rlgdemod.errors import InputError



def _both_ways(path, n, cols, labels, monkeypatch, **kw):
    """Blocks of n rows through csv_block's fast path (sub-blocks of 7 lines) and row by row."""
    from rlgdemod.io import csvfile

    monkeypatch.setattr(csvfile, "FAST_ROWS", 7)
    out = []
    for fast in (True, False):
        with open(path, newline="", encoding="utf-8-sig") as fh:
            rows = csvfile.csv_data_rows(fh, skip_header=True)
            src = rows if fast else iter(list(rows))  # a plain iterator: the row parser
            blocks = []
            while True:
                b = csvfile.csv_block(path, src, n, cols, labels, **kw)
                blocks.append(b)
                if b.shape[0] < n:
                    break
            out.append(blocks)
    return out


def test_fast_csv_blocks_equal_the_row_parser(tmp_path, monkeypatch):
    lines = ["# fs=4000", "a,counts,b", "1, 4611686018427387904 ,x", "", "2,-4611686018427387905,y",
             "# a comment inside", "  # another", ",,", "3,9007199254740993,z", '"4","5",w', "\r",
             "5,6,v\r"] + [f"{i},{i * 3 - 7},q" for i in range(40)] + ["# end"]
    path = tmp_path / "mixed.csv"
    path.write_text("\n".join(lines) + "\n", newline="")
    for n in (1, 5, 8, 13, 1000):
        fast, slow = _both_ways(path, n, [1], ["column 'counts'"], monkeypatch)
        assert len(fast) == len(slow)
        for f, s in zip(fast, slow):
            assert f.dtype == s.dtype == np.int64
            np.testing.assert_array_equal(f, s)
    assert fast[0][0, 0] == 4611686018427387904 and 9007199254740993 in np.concatenate(fast)


def test_fast_csv_blocks_turn_float_and_floats_stay_finite_as_before(tmp_path, monkeypatch):
    path = tmp_path / "frac.csv"
    path.write_text("counts\n" + "\n".join(str(i) for i in range(20)) + "\n20.5\n21\n")
    fast, slow = _both_ways(path, 100, [0], ["column 'counts'"], monkeypatch)
    assert fast[0].dtype == slow[0].dtype == np.float64
    np.testing.assert_array_equal(fast[0], slow[0])
    fast, slow = _both_ways(path, 6, [0], ["column 'counts'"], monkeypatch,
                            finite_floats="the pickoff")
    for f, s in zip(fast, slow):
        np.testing.assert_array_equal(f, s)


@pytest.mark.parametrize("bad, message", [
    ("12x", "line 31, column 'counts': '12x' is not a number"),
    ("99999999999999999999", "line 31, column 'counts': 99999999999999999999 is beyond the int64"),
])
def test_fast_csv_errors_name_the_line_and_field_deep_in_the_file(tmp_path, monkeypatch, bad,
                                                                   message):
    rows = [str(i) for i in range(27)] + ["# note", "", bad, "5"]
    path = tmp_path / "bad.csv"
    path.write_text("counts\n" + "\n".join(rows) + "\n")
    with pytest.raises(InputError, match=re.escape(message)):  # the fast way is tried first
        _both_ways(path, 10, [0], ["column 'counts'"], monkeypatch)


def test_fast_csv_missing_field_and_non_finite_pickoff_are_named(tmp_path, monkeypatch):
    path = tmp_path / "two.csv"
    path.write_text("counts,pickoff\n" + "".join(f"{i},{i}.5\n" for i in range(15)) + "16\n")
    with pytest.raises(InputError, match=re.escape("line 17 has no column 'pickoff' (1 fields)")):
        _both_ways(path, 100, [1], ["column 'pickoff'"], monkeypatch, finite_floats="the pickoff")
    path.write_text("counts,pickoff\n" + "".join(f"{i},{i}.5\n" for i in range(15)) + "16,nan\n")
    with pytest.raises(InputError, match=re.escape("line 17, column 'pickoff', sample 15 is nan")):
        _both_ways(path, 100, [1], ["column 'pickoff'"], monkeypatch, finite_floats="the pickoff")
