"""What kind of CSV a file is: its field separator and decimal mark, found from the file itself.

The separator is Python's :class:`csv.Sniffer`'s on the first data lines (comments dropped); a
European spreadsheet's export (``;`` between fields, a decimal comma: ``0,000125;1234``) has a
decimal comma where a field is digits, a comma and digits. The sniffer prefers ``,`` when several
separators are equally consistent (a headerless ``0,5;12`` has one of each on every line): when
the fields it gives are not all numbers, the other separators it knows are tried in its order and
the first under which every field is a number is taken. A file of one column (no separator) reads
as ``,``-separated, as before.

Examples
--------
>>> sniff_text("time_s;counts\\n0,000125;12\\n0,00025;15\\n")
CsvDialect(delimiter=';', decimal=',')
>>> sniff_text("counts\\n12\\n15\\n")
CsvDialect(delimiter=',', decimal='.')
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass

__all__ = ["CsvDialect", "COMMA", "sniff_text", "sniff_file", "SNIFF_LINES", "DECIMAL_COMMA"]

#: Data lines (comments and blank lines dropped) the sniffer reads from the start of a file.
SNIFF_LINES = 64
#: The separators looked for, in the order the sniffer prefers them on a tie.
SEPARATORS = ",\t;| "

#: A number written with a decimal comma: digits, a comma, digits (an exponent allowed).
DECIMAL_COMMA = re.compile(r"^\s*[-+]?\d*,\d+([eE][-+]?\d+)?\s*$")


@dataclass(frozen=True)
class CsvDialect:
    """A CSV file's field separator and decimal mark (``.`` or ``,``)."""

    delimiter: str = ","
    decimal: str = "."

    def describe(self) -> str:
        """For messages: ``"';'-separated, decimal comma"``."""
        names = {"\t": "tab", " ": "space"}
        sep = names.get(self.delimiter, repr(self.delimiter))
        return f"{sep}-separated" + (", decimal comma" if self.decimal == "," else "")


#: The default: comma-separated, decimal point.
COMMA = CsvDialect()


def _is_number(text: str, decimal: str) -> bool:
    text = text.strip()
    if not text:
        return True  # an empty field says nothing
    if decimal == ",":
        text = text.replace(",", ".")
    try:
        float(text)
    except ValueError:
        return False
    return True


def _fields(lines: list, delimiter: str) -> list:
    return list(csv.reader(lines, delimiter=delimiter, skipinitialspace=delimiter == " "))


def _decimal(rows: list) -> str:
    """``,`` when some field of the data rows (a header skipped) is digits, a comma, digits."""
    body = rows[1:] if rows and not all(_is_number(c, ",") for c in rows[0]) else rows
    return "," if any(DECIMAL_COMMA.match(c) for r in body for c in r) else "."


def _all_numbers(rows: list, decimal: str) -> bool:
    body = rows[1:] if rows and not all(_is_number(c, decimal) for c in rows[0]) else rows
    return bool(body) and all(_is_number(c, decimal) for r in body for c in r)


def sniff_text(sample: str) -> CsvDialect:
    """The dialect of the data lines in ``sample`` (``#`` comment lines are dropped first)."""
    lines = [t for t in sample.splitlines(keepends=True)
             if t.strip() and not t.lstrip().startswith("#")][:SNIFF_LINES]
    if not lines:
        return COMMA
    try:
        sniffed = csv.Sniffer().sniff("".join(lines), delimiters=SEPARATORS).delimiter
    except csv.Error:  # one column: nothing separates fields
        return COMMA
    candidates = [sniffed] + [d for d in SEPARATORS if d != sniffed and d != " "]
    for d in candidates:
        rows = _fields(lines, d)
        if d == "," or any(len(r) > 1 for r in rows):
            dec = "." if d == "," else _decimal(rows)
            if _all_numbers(rows, dec):
                return CsvDialect(d, dec)
    rows = _fields(lines, sniffed)  # text fields: the sniffer's choice, the reader names them
    return CsvDialect(sniffed, "." if sniffed == "," else _decimal(rows))


def sniff_file(fh) -> CsvDialect:
    """The dialect of an open text file, read from its current position, which is restored
    (a file that cannot seek back is taken as ``,``-separated)."""
    try:
        pos = fh.tell()
    except (OSError, AttributeError, ValueError):
        return COMMA
    lines, kept = [], 0
    for _ in range(16 * SNIFF_LINES):  # comments may come first: look a little further
        text = fh.readline()
        if not text:
            break
        lines.append(text)
        if text.strip() and not text.lstrip().startswith("#"):
            kept += 1
            if kept >= SNIFF_LINES:
                break
    fh.seek(pos)
    return sniff_text("".join(lines))
