"""rlgdemod.io.dialect: the separator and decimal mark, found from the file."""

import io

import numpy as np
import pandas as pd
import pytest

from rlgdemod.io.dialect import COMMA, CsvDialect, sniff_file, sniff_text


@pytest.mark.parametrize("text, want", [
    ("time_s;counts\n0,000125;12\n0,00025;15\n", CsvDialect(";", ",")),
    # headerless: the sniffer ties ',' and ';' and prefers ','; its fields are not numbers
    ("0,000125;12\n0,00025;15\n0,000375;-3\n", CsvDialect(";", ",")),
    ("counts_x;counts_y\n12;5\n13;7\n", CsvDialect(";", ".")),
    ("a\tb\n1.5\t2\n3\t4\n", CsvDialect("\t", ".")),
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
    from rlgdemod.io import open_counts

    p = tmp_path / "names.csv"
    p.write_text('Zeit [s];"Zähler, X"\n0,000125;12\n0,00025;-15\n0,000375;7\n', encoding="utf-8")
    src = open_counts(p)  # the first column that is not a time; its name keeps its comma
    assert src.columns == ["Zähler, X"] and src.timebase.fs == 8000.0
    assert src.read().tolist() == [12, -15, 7]
    p.write_text("counts;t\n1,5;0\n", encoding="utf-8")
    with pytest.raises(Exception, match="not a whole number of pulses"):
        open_counts(p).read()
