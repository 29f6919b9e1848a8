"""Nothing a file can do reaches "internal error" (issue 16).

The readers (``rlgdemod.io.open_counts`` and its chunks) and ``rlgdemod demod`` are given malformed
files: a corpus of the cases the review found (kept here as regression cases, generated in the test),
and hypothesis's random ones (CSV text with odd comments, fields and numbers; .npy and .npz files
with mutated headers, members, dtypes and metadata; raw dumps; odd --fs, --format, --counter-bits,
--column). For every input: the reader raises only InputError (or reads), the command exits 0 or 2
(never 3, "internal error"), prints no traceback and no Python warning, and a refusal is one line (after the command's own
one-line warnings, if any).

A few hundred random cases (300, the same ones every run) run in CI;
``RLGD_HYPOTHESIS_EXAMPLES=10000 pytest tests/io/test_malformed_inputs.py`` is the long run
(6 to 17 min on a shared 2-core machine, by its load; random cases, new ones every run).
"""

from __future__ import annotations

import io
import os
import tempfile
import threading
import warnings
import zipfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rlgdemod.cli import main
from rlgdemod.errors import InputError
from rlgdemod.io.csvfile import csv_comment_values
from rlgdemod.io.readers import open_counts

EXAMPLES = int(os.environ.get("RLGD_HYPOTHESIS_EXAMPLES", "300"))  # CI: a few hundred


def _counts(n=8000):
    k = np.arange(n)
    return np.round(0.8 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)


def run_cli(argv) -> tuple[int, str, list]:
    """Exit status, stderr and the warnings raised, of ``rlgdemod`` in this process."""
    err, out = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with redirect_stderr(err), redirect_stdout(out):
            try:
                code = main([str(a) for a in argv])
            except SystemExit as e:  # argparse's own refusals
                code = e.code if isinstance(e.code, int) else 2
    return code, err.getvalue(), [str(w.message) for w in caught]


def check_refusal_or_success(code, stderr, caught, what=""):
    assert code in (0, 2), f"{what}: exit {code}: {stderr}"
    assert "internal error" not in stderr and "Traceback" not in stderr, f"{what}: {stderr}"
    assert not caught, f"{what}: warnings {caught}"
    if code == 2:
        lines = [line for line in stderr.splitlines() if line.strip()]
        # argparse prints its usage line before the error; everything else is one line
        lines = [line for line in lines if not line.startswith(("usage:", "  "))]
        # a plausibility warning (issue 12: "rlgdemod: warning: ...", one line each) may come
        # before the refusal, which is one line
        errors = [line for line in lines if not line.startswith("rlgdemod: warning: ")]
        assert len(errors) == 1, f"{what}: {stderr!r}"


def read_all(path, **kw):
    """open_counts + every chunk: an InputError or the counts, nothing else."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            src = open_counts(path, **kw)
            for _ in src.chunks(4096):
                pass
        except InputError as e:
            assert "\n" not in str(e), str(e)
            return str(e)
    return None


# --------------------------------------------------------------------------------------------
# The review's cases, kept as regression files (built here).

def _write_cases(d: Path) -> dict:
    c = _counts()
    cases = {}

    def case(name, argv, expect=2, says=None):
        cases[name] = (argv, expect, says)

    np.save(d / "empty.npy", np.zeros(0, np.int64))
    case("empty .npy", [d / "empty.npy"], 2, "empty")
    np.savez(d / "empty.npz")
    case("empty .npz", [d / "empty.npz"], 2, None)
    with open(d / "npz_as.npy", "wb") as fh:
        np.savez(fh, counts=c)
    case(".npz saved as .npy", [d / "npz_as.npy"], 2, ".npz")
    np.savez(d / "rec.npz", counts=c)
    case(".npz given --format npy", [d / "rec.npz", "--format", "npy"], 2, ".npz")
    (d / "pk.npy").write_bytes(b"PK\x03\x04" + b"garbage" * 20)
    case(".npy starting with PK", [d / "pk.npy"], 2, None)
    buf = io.BytesIO()
    np.save(buf, c)
    (d / "negshape.npy").write_bytes(buf.getvalue().replace(b"'shape': (8000,)", b"'shape': (-8000,)"))
    case("negative shape in a .npy header", [d / "negshape.npy"], 2, None)
    raw = bytearray((d / "rec.npz").read_bytes())
    i = raw.find(b"\x93NUMPY")
    raw[i + 2:i + 6] = b"XXXX"
    (d / "corrupt.npz").write_bytes(bytes(raw))
    case(".npz with a corrupt member", [d / "corrupt.npz"], 2, "counts")
    with zipfile.ZipFile(d / "notarray.npz", "w") as z:
        z.writestr("counts.npy", b"hello, not an array")
    case(".npz member that is not an array", [d / "notarray.npz"], 2, "counts")
    np.savez(d / "bits35.npz", counts=c, counter_bits=np.float64(3.5))
    case("counter_bits=3.5 in an .npz", [d / "bits35.npz"], 2, "counter_bits")
    np.savez(d / "bitsinf.npz", counts=c, counter_bits=np.float64(np.inf))
    case("counter_bits=inf in an .npz", [d / "bitsinf.npz"], 2, "counter_bits")
    np.savez(d / "bits65.npz", counts=c, counter_bits=np.int64(65))
    case("counter_bits=65 in an .npz", [d / "bits65.npz"], 2, "counter_bits")
    np.savez(d / "fs1e308.npz", counts=c, fs=np.float64(1e308))
    case("fs=1e308 in an .npz", [d / "fs1e308.npz"], 2, "fs")
    case("--fs 1e308", [d / "rec.npz", "--fs", "1e308"], 2, "fs")
    text = "\n".join(map(str, c)) + "\n"
    (d / "bits99.csv").write_text("# counter_bits=99\ncounts\n" + text)
    case("# counter_bits=99 in a CSV", [d / "bits99.csv"], 2, "counter_bits")
    (d / "bits35.csv").write_text("# counter_bits=3.5\ncounts\n" + text)
    case("# counter_bits=3.5 in a CSV", [d / "bits35.csv"], 2, "counter_bits")
    (d / "bitsinf.csv").write_text("# counter_bits=inf\ncounts\n" + text)
    case("# counter_bits=inf in a CSV", [d / "bitsinf.csv"], 2, "counter_bits")
    (d / "fs1e308.csv").write_text("# fs=1e308\ncounts\n" + text)
    case("# fs=1e308 in a CSV", [d / "fs1e308.csv"], 2, "fs")
    (d / "longfield.csv").write_text("counts\n" + "1" * 140_000 + "\n" + text)
    case("a CSV field over 131072 characters", [d / "longfield.csv"], 2, "line 2")
    (d / "longcomment.csv").write_text("#" + "a" * 500_000 + "\n# fs=4000\ncounts\n" + text)
    case("a 500 kB comment line", [d / "longcomment.csv", "--dither-hz", "343"], 0, None)
    np.save(d / "f16.npy", (c % 1000).astype(np.float16))  # float16 holds these exactly: read them
    case("float16 .npy", [d / "f16.npy", "--dither-hz", "343"], 0, None)
    np.save(d / "f16big.npy", c.astype(np.float16))        # from 2048 on it rounds: refused
    case("float16 .npy beyond 2048", [d / "f16big.npy"], 2, "float16")
    return cases


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    d = tmp_path_factory.mktemp("corpus")
    return d, _write_cases(d)


CASE_NAMES = [
    "empty .npy", "empty .npz", ".npz saved as .npy", ".npz given --format npy",
    ".npy starting with PK", "negative shape in a .npy header", ".npz with a corrupt member",
    ".npz member that is not an array", "counter_bits=3.5 in an .npz", "counter_bits=inf in an .npz",
    "counter_bits=65 in an .npz", "fs=1e308 in an .npz", "--fs 1e308", "# counter_bits=99 in a CSV",
    "# counter_bits=3.5 in a CSV", "# counter_bits=inf in a CSV", "# fs=1e308 in a CSV",
    "a CSV field over 131072 characters", "a 500 kB comment line", "float16 .npy",
    "float16 .npy beyond 2048",
]


@pytest.mark.parametrize("name", CASE_NAMES)
def test_review_cases_are_one_line_user_errors(corpus, name, tmp_path):
    d, cases = corpus
    argv, expect, says = cases[name]
    out = tmp_path / "out.npz"
    # demod asks for the rate (issue 10) unless the file gives it: the fs cases keep their own
    fs = [] if ("--fs" in map(str, argv) or "fs=" in name) else ["--fs", "4000"]
    code, stderr, caught = run_cli(["demod", *argv, "-o", out, *fs])
    check_refusal_or_success(code, stderr, caught, name)
    assert code == expect, f"{name}: exit {code}, expected {expect}: {stderr}"
    if expect == 2:
        assert stderr.startswith("rlgdemod: error: "), stderr
        assert says is None or says in stderr, f"{name}: {stderr!r} does not say {says!r}"
        assert not out.exists()


@pytest.mark.parametrize("brk", ["\n", "\r", "\x85", "\u2028", "\x0b"])
def test_an_error_quoting_a_line_break_of_any_kind_is_one_line(tmp_path, brk):
    """A header name with a NEL or a line separator in it (hypothesis found U+0085) is quoted
    escaped: str.splitlines, and so any log reader, sees one line."""
    path = tmp_path / "rec.csv"
    path.write_bytes(f"a{brk}b\n1\n2\n".encode("utf-8"))
    code, stderr, caught = run_cli(["demod", str(path), "--column", "7", "--fs", "4000",
                                    "-o", tmp_path / "o.npz"])
    assert code == 2
    check_refusal_or_success(code, stderr, caught, repr(brk))


def test_counter_bits_rule_is_the_same_everywhere(tmp_path):
    """One rule for a stored counter width: a whole number from 2 to 64, in an .npz and a CSV
    comment alike (3.5 was truncated to 3, 99 in a CSV read as "never wraps")."""
    c = _counts(100)
    for value, ok in (("16", True), ("64", True), ("2", True), ("1", False), ("65", False),
                      ("99", False), ("3.5", False), ("inf", False), ("nan", False), ("-4", False),
                      ("16.0", True)):
        (tmp_path / "r.csv").write_text(f"# counter_bits={value}\ncounts\n" +
                                        "\n".join(map(str, c % 4)) + "\n")
        np.savez(tmp_path / "r.npz", counts=c % 4, counter_bits=np.float64(value))
        for f in ("r.csv", "r.npz"):
            msg = read_all(tmp_path / f)
            assert (msg is None) == ok, f"{f} counter_bits={value}: {msg}"
            if not ok:
                assert "counter_bits" in msg and "2 to 64" in msg, msg


def test_a_long_comment_line_parses_in_linear_time():
    # quadratic in the line's length before: 40 000 characters took 40 s, 500 kB never ended
    line = "# " + "a" * 500_000 + " fs=8000 " + "b" * 100_000 + " counter_bits = 16"
    result = {}
    t = threading.Thread(target=lambda: result.update(csv_comment_values([line])), daemon=True)
    t.start()
    t.join(30)  # a hang, not a speed: linear time takes milliseconds
    assert not t.is_alive(), "csv_comment_values did not finish on a 600 kB comment line"
    assert result["fs"] == "8000" and result["counter_bits"] == "16"


# --------------------------------------------------------------------------------------------
# Random malformed files.

_numbers = st.one_of(
    st.integers(-2**70, 2**70).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "0x10", "1_000", "", " ",
                     "3.5", "1e19", "9223372036854775808", "-9223372036854775809", "٣", "+7"]),
)
_comment = st.builds(
    lambda k, v, pre: f"#{pre} {k}={v}",
    st.sampled_from(["fs", "counter_bits", "FS", "delay", "x"]),
    _numbers, st.text(alphabet="ab =,;#\t", max_size=30))
_csv_line = st.one_of(
    st.lists(_numbers, min_size=1, max_size=3).map(",".join),
    _comment,
    st.sampled_from(["counts", "counts,pickoff", "counts_0,counts_1", '"a,b"', '"unclosed', "",
                     ",,,", "\ufeffcounts", "#", "   # indented"]),
    st.text(max_size=40),
)


@st.composite
def csv_files(draw):
    lines = draw(st.lists(_csv_line, max_size=40))
    if draw(st.booleans()):  # a plausible body, so that some files get far
        lines += [str(v) for v in _counts(draw(st.integers(1, 300)))]
    if draw(st.integers(0, 20)) == 0:
        lines.insert(draw(st.integers(0, len(lines))), "7" * 140_000)
    return ("\n".join(lines) + draw(st.sampled_from(["", "\n", "\r\n"]))).encode(
        "utf-8", errors="surrogatepass")


_dtypes = st.sampled_from(["<i8", "<i4", "<i2", "|i1", "<u8", "<u4", "|u1", "<f8", "<f4", "<f2",
                           "|b1", "<c8", "<U3", ">i4", ">f8"])


@st.composite
def arrays(draw):
    dtype = draw(_dtypes)
    shape = draw(st.sampled_from([(0,), (1,), (5,), (300,), (300, 1), (300, 3), (3, 300), (0, 2),
                                  (300, 0), (2, 2, 2), ()]))
    base = np.resize(_counts(300).astype(np.float64), int(np.prod(shape)) or 0).reshape(shape)
    if draw(st.booleans()):
        base = base + draw(st.sampled_from([0.5, 1e300, -2.0**62, np.inf, np.nan, 2.0**53]))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return base.astype(dtype) if np.dtype(dtype).kind != "U" else base.astype(str).astype(dtype)


def _npy_bytes(a) -> bytes:
    buf = io.BytesIO()
    np.save(buf, a)
    return buf.getvalue()


@st.composite
def npy_files(draw):
    data = bytearray(_npy_bytes(draw(arrays())))
    for _ in range(draw(st.integers(0, 3))):  # mutations: byte flips, header edits, truncation
        kind = draw(st.integers(0, 3))
        if kind == 0 and data:
            data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
        elif kind == 1:
            old = draw(st.sampled_from([b"'shape': (", b"'descr': '", b"False", b"'fortran_order'"]))
            new = draw(st.sampled_from([b"'shape': (-", b"'descr': '|O", b"True", b"'x'", b""]))
            data = bytearray(bytes(data).replace(old, new, 1))
        elif kind == 2:
            data = data[:draw(st.integers(0, len(data)))]
        else:
            data = bytearray(draw(st.sampled_from([b"PK\x03\x04", b"\x93NUMPY\x03\x00", b""]))) + data
    return bytes(data)


@st.composite
def npz_files(draw):
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", draw(st.sampled_from([zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED]))) as z:
        members = draw(st.lists(st.sampled_from(["counts", "fs", "counter_bits", "truth", "other"]),
                                unique=True, max_size=4))
        for name in members:
            if name in ("fs", "counter_bits"):
                value = draw(st.one_of(
                    st.sampled_from([4000.0, 3.5, np.inf, np.nan, -1.0, 0.0, 1e308, 65.0, 99.0, 16.0,
                                     2.0**70]),
                    st.integers(-2**40, 2**40)))
                dtype = draw(st.sampled_from(["<f8", "<i8", "<f2", "<U5"]))
                one = draw(st.booleans())
                with np.errstate(all="ignore"), warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    try:
                        a = np.array(value if one else [value, value], dtype=dtype)
                    except (OverflowError, ValueError):  # 2^70 as int64, nan as int64
                        a = np.array(value if one else [value, value], dtype="<f8")
                payload = _npy_bytes(a)
            elif draw(st.integers(0, 4)) == 0:
                payload = draw(st.binary(max_size=64))
            else:
                payload = draw(npy_files())
            z.writestr(name + ".npy", payload)
    data = bytearray(buf.getvalue())
    if draw(st.integers(0, 4)) == 0 and data:  # a corrupted archive
        data[draw(st.integers(0, len(data) - 1))] ^= 0xFF
    return bytes(data)


_file = st.one_of(
    st.tuples(st.just(".csv"), csv_files()),
    st.tuples(st.just(".npy"), npy_files()),
    st.tuples(st.just(".npz"), npz_files()),
    st.tuples(st.sampled_from([".i16", ".i32", ".i64"]), st.binary(max_size=600)),
    st.tuples(st.sampled_from([".npy", ".npz", ".csv", ".i16"]),
              st.one_of(npz_files(), npy_files(), csv_files(), st.binary(max_size=100))),
)
_flags = st.lists(st.one_of(
    st.tuples(st.just("--fs"), st.sampled_from(["1e308", "nan", "0", "-1", "1e-300", "4000", "inf",
                                                 "1e6", "8000"])),
    st.tuples(st.just("--format"), st.sampled_from(["npy", "npz", "csv", "int16", "int64", "x"])),
    st.tuples(st.just("--counter-bits"), st.sampled_from(["16", "3.5", "1", "64", "65", "inf", "x"])),
    st.tuples(st.just("--column"), st.sampled_from(["0", "1", "counts", "-1", "0,1", "9", "x"])),
    st.tuples(st.just("--dither-hz"), st.sampled_from(["343", "0", "nan", "1e308", "343,379"])),
    st.tuples(st.just("--method"), st.sampled_from(["lms", "fir", "notch", "kalman-paper"])),
), max_size=3, unique_by=lambda f: f[0])


@settings(max_examples=EXAMPLES, deadline=None, derandomize=EXAMPLES <= 1000,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                 HealthCheck.filter_too_much])
@given(_file, _flags)
def test_random_malformed_files_never_reach_internal_error(file, flags):
    ext, data = file
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"rec{ext}"
        path.write_bytes(data)
        read_all(path)                      # the reader alone: InputError or counts
        out = Path(tmp) / "out.npz"
        argv = ["demod", path, "--fs", "4000", "-o", out, *[x for f in flags for x in f]]
        code, stderr, caught = run_cli(argv)
        check_refusal_or_success(code, stderr, caught, f"{ext} {flags}")
        if code != 0:
            assert not out.exists()
        assert not [p.name for p in Path(tmp).iterdir() if p.name not in (path.name, out.name)], \
            "a refused run left something beside its output"
