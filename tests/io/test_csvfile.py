"""rlgdemod.io.csvfile: csv_block's fast path (numpy.loadtxt on sub-blocks of lines) gives the blocks
and the messages of the row-by-row parser."""

import io
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from rlgdemod.errors import InputError
from rlgdemod.io import csvfile
from rlgdemod.io.dialect import CsvDialect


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


# --------------------------------------------------------------------------------------------
# Where numpy.loadtxt and the row parser part ways, the row parser decides (issue 16).

def _fast_and_slow(text: str, dialect, cols: list, finite_floats):
    """csv_block over the text's rows, fast path and row by row: an array or the error's text."""
    out = []
    for fast in (True, False):
        rows = csvfile.csv_data_rows(io.StringIO(text, newline=""), dialect=dialect)
        try:
            out.append(csvfile.csv_block("f.csv", rows if fast else iter(list(rows)), 1000, cols,
                                         [f"column {c}" for c in cols],
                                         finite_floats=finite_floats))
        except InputError as e:
            out.append(str(e))
    return out


_BLANKS = ["\t", "\x0b", "\x1f", "\xa0", "\x85", "\u2003", "\u3000"]
_line = st.lists(st.one_of(st.integers(-99, 99).map(str), st.sampled_from(
    ["", " ", ",", "5,", ",5", "1,5", "\u0663", "\xe9", "\U0001F600", "\u0100", *_BLANKS])),
    max_size=6).map("".join)


@settings(max_examples=int(os.environ.get("RLGD_HYPOTHESIS_EXAMPLES", "150")), deadline=None,
          derandomize=True)
@given(st.lists(_line, min_size=1, max_size=5).map(lambda ls: "\n".join(ls) + "\n"),
       st.sampled_from([CsvDialect(" ", "."), CsvDialect(",", "."), CsvDialect(";", ","),
                        CsvDialect("\t", ".")]),
       st.sampled_from([[0], [0, 1]]), st.sampled_from([None, "the pickoff"]))
@example("-38\t,-39\n", CsvDialect(" ", "."), [0], None)       # loadtxt split at the tab
@example("1\xa02\n", CsvDialect(" ", "."), [0, 1], None)      # ... and at a no-break space
@example("65,\n", CsvDialect(";", ","), [0], "the pickoff")   # "65." to loadtxt, not a number
def test_the_fast_path_reads_what_the_row_parser_reads(text, dialect, cols, finite_floats):
    fast, slow = _fast_and_slow(text, dialect, cols, finite_floats)
    if isinstance(slow, str):
        assert isinstance(fast, str) and fast == slow, fast
    else:
        assert not isinstance(fast, str), fast
        assert fast.dtype == slow.dtype
        np.testing.assert_array_equal(fast, slow)


_CRASH_IF_PARSED = """
import sys
sys.path.insert(0, {here!r})
from numpy_loadtxt_crash_repro import unmapped_code_point
from rlgdemod.errors import InputError
from rlgdemod.io.readers import open_counts
path = {path!r}
with open(path, "w", encoding="utf-8") as fh:
    fh.write("counts\\n" + "".join(f"{{k}}\\n" for k in range(100)))
for _ in open_counts(path).chunks(4096):  # everything the read needs imported and mapped first
    pass
cp = unmapped_code_point()  # then the code point, so that nothing gets mapped in between
if cp is None:  # this layout maps the whole window: no crash to provoke, the error still checked
    if {need_unmapped!r}:
        sys.exit(7)
    cp = 0x10FFFF
with open(path, "w", encoding="utf-8") as fh:
    fh.write("counts\\n" + "".join(f"{{k}}\\n" for k in range(100)) + "1" + chr(cp) + "\\n")
try:
    for _ in open_counts(path).chunks(4096):
        pass
except InputError as e:
    print(e)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's ctype table, /proc")
def test_an_integer_block_beyond_latin1_never_reaches_numpy_loadtxt(tmp_path):
    """numpy's integer parser reads glibc's isdigit table out of bounds on a code point above
    U+00FF (tests/io/numpy_loadtxt_crash_repro.py): with one whose entry is unmapped in the
    process, loadtxt segfaults for certain; the reader gives the row parser's one-line error."""
    def run(need_unmapped):
        code = _CRASH_IF_PARSED.format(here=str(Path(__file__).parent), path=str(tmp_path / "r.csv"),
                                       need_unmapped=need_unmapped)
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)

    for _ in range(10):  # exit 7: this layout maps the whole window, try another process
        proc = run(True)
        if proc.returncode != 7:
            break
    else:  # no process here had an unmapped entry (seen in CI's venv): the error alone is checked
        proc = run(False)
    assert proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr[-500:]}"
    assert "line 102, column 'counts'" in proc.stdout and "is not a number" in proc.stdout
