"""rlgdemod.io.dialect: the separator and decimal mark, found from the file."""

import io

import hypothesis.extra.numpy as hnp
import hypothesis.strategies as st
import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings

from rlgdemod.errors import InputError
from rlgdemod.io import open_counts
from rlgdemod.io.dialect import COMMA, CsvDialect, sniff_file, sniff_text


@pytest.mark.parametrize("text, want", [
    ("time_s;counts\n0,000125;12\n0,00025;15\n", CsvDialect(";", ",")),
    # headerless: the sniffer ties ',' and ';' and prefers ','; its fields are not numbers
    ("0,000125;12\n0,00025;15\n0,000375;-3\n", CsvDialect(";", ",")),
    ("counts_x;counts_y\n12;5\n13;7\n", CsvDialect(";", ".")),
    ("a\tb\n1.5\t2\n3\t4\n", CsvDialect("\t", ".")),
    ("t counts\n0.5 12\n1.0 -15\n", CsvDialect(" ", ".")),
    ("time,counts\n0.5,12\n1.0,15\n", COMMA),
    ("counts\n12\n15\n", COMMA),            # one column: nothing to separate
    ("# fs=4000; counter_bits=16\ncounts\n1\n2\n", COMMA),  # comments are not sniffed
    ("", COMMA),
])
def test_sniff_text(text, want):
    assert sniff_text(text) == want


def test_sniff_file_restores_the_position():
    fh = io.StringIO("# note\nx;y\n1,5;2\n2,5;3\n")
    assert sniff_file(fh) == CsvDialect(";", ",") and fh.tell() == 0


def test_a_pandas_european_export_is_sniffed(tmp_path):
    p = tmp_path / "eu.csv"
    pd.DataFrame({"time_s": np.arange(50) / 8000, "counts": np.arange(50) * 3}).to_csv(
        p, sep=";", decimal=",", index=False)
    with open(p, newline="") as fh:
        d = sniff_file(fh)
    assert d == CsvDialect(";", ",") and d.describe() == "';'-separated, decimal comma"


def test_decimal_commas_become_points_in_numbers_only(tmp_path):
    p = tmp_path / "names.csv"
    p.write_text('Zeit [s];"Zähler, X"\n0,000125;12\n0,00025;-15\n0,000375;7\n', encoding="utf-8")
    src = open_counts(p)  # the first column that is not a time; its name keeps its comma
    assert src.columns == ["Zähler, X"] and src.timebase.fs == 8000.0
    assert src.read().tolist() == [12, -15, 7]
    p.write_text("counts;t\n1,5;0\n", encoding="utf-8")
    with pytest.raises(InputError, match="not a whole number of pulses"):
        open_counts(p).read()


@settings(max_examples=20, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(steps=hnp.arrays(np.int64, st.tuples(st.integers(2, 40), st.integers(1, 4)),
                        elements=st.integers(-5000, 5000)),
       start=st.integers(-10**9, 10**9),
       style=st.sampled_from([(",", "."), (";", ","), (";", "."), ("\t", "."), ("\t", ",")]),
       with_time=st.booleans())
def test_pandas_tables_in_any_dialect_read_back_exactly(tmp_path, steps, start, style, with_time):
    counts = start + np.cumsum(steps, axis=0)  # a counter's readings: steps a gyro could make
    sep, decimal = style
    names = [f"counts_{j}" for j in range(counts.shape[1])]
    frame = pd.DataFrame(counts, columns=names)
    if with_time:
        frame.insert(0, "time_s", np.arange(len(counts)) / 4000.0)
    p = tmp_path / "t.csv"
    frame.to_csv(p, sep=sep, decimal=decimal, index=False)
    src = open_counts(p, column=",".join(names), counter_bits=64)
    got = src.read()
    np.testing.assert_array_equal(got.reshape(counts.shape), counts)
    if with_time:
        assert src.timebase.fs == 4000.0



def test_space_separated_columns_read(tmp_path):
    p = tmp_path / "spaced.txt"
    p.write_text("time_s counts\n" + "".join(f"{i / 4000} {c}\n"
                                             for i, c in enumerate([5, -12, 300, 7])))
    src = open_counts(p, fmt="csv")
    assert src.columns == ["counts"] and src.read().tolist() == [5, -12, 300, 7]
