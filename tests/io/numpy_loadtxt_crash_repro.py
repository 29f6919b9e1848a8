"""numpy.loadtxt crashes on a code point above U+00FF in an integer field: a standalone reproducer.

Run it (``python tests/io/numpy_loadtxt_crash_repro.py``); it needs numpy only, not rlgdemod, and
pytest does not collect it. What it shows, on glibc (seen with numpy 2.4.6, glibc 2.36, x86-64):

numpy's integer converters of loadtxt's C parser (``str_to_int64`` / ``str_to_uint64`` in
``numpy/_core/src/multiarray/textreading/str_to_int.h``) test each character of a field with the C
library's ``isdigit(d)``, ``d`` being a ``Py_UCS4`` code point. ``isdigit`` is defined only for an
``unsigned char`` value or EOF; glibc implements it as ``(*__ctype_b_loc())[d] & _ISdigit``, a
lookup in a table of 384 ``unsigned short`` (-128..255). A code point above 255 reads ``2*d``
bytes past the table's start, up to 2.2 MB away: whether that address is mapped depends on where
the process's libraries and locale data landed (address-space layout randomisation), so the same
call crashes in one process and returns quietly in another. That is the "now and then, depends on
state" segfault that hypothesis's random CSV text met in ``rlgdemod.io.csvfile._fast_parse`` (gdb:
SIGSEGV at ``npy_to_int64``, instruction ``testb $0x8,0x1(%rdx,%rcx,2)``, the table lookup, with
``rcx`` = 0xF2578, a plane-15 code point of the field being parsed).

The script makes the crash certain instead of random: in a child process,
:func:`unmapped_code_point` finds, from ``__ctype_b_loc()`` and ``/proc/self/maps``, a code point
whose table entry lies in unmapped memory, and the child calls ``np.loadtxt(["1" + chr(cp)],
dtype=np.int64, delimiter=",")``: SIGSEGV. Controls, each in its own child: the same field with
dtype float64 (``double_from_ucs4`` stops at any character >= 128 before anything indexes a
table): a ValueError, no crash; and U+00E9 (inside the table): a ValueError, no crash. Then a few
fresh children on one fixed code point, U+10FFFF, show the random part: some crash, some do not,
by layout alone (seen: 4 to 6 of 8 crash). A child that finds the whole window mapped (about 4 in
10 here) is retried. ``tests/io/test_csvfile.py`` uses :func:`unmapped_code_point` to check that
rlgdemod's reader never hands such a field to loadtxt.

numpy: the same defect is described in numpy/numpy PR #31586 ("guard isdigit calls against
non-ascii in str_to_int parsers", closed unmerged in June 2026); no fix is in numpy 2.4.6.
rlgdemod's guard: ``_fast_parse`` sends an integer block holding any character above U+00FF to
its own row parser, never to loadtxt.
"""

from __future__ import annotations

import ctypes
import signal
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def unmapped_code_point() -> int | None:
    """A code point above U+00FF whose entry in glibc's ``isdigit`` table (``table[cp]``, two
    bytes each, from ``__ctype_b_loc()``) lies in memory this process has not mapped (from
    ``/proc/self/maps``); None when all of them up to U+10FFFF happen to be mapped. Reading it
    faults, as long as nothing is mapped there in between: call it just before the read."""
    libc = ctypes.CDLL(None)
    libc.__ctype_b_loc.restype = ctypes.POINTER(ctypes.c_void_p)
    table = libc.__ctype_b_loc().contents.value  # &table[0]; isdigit(d) reads table[d]
    with open("/proc/self/maps") as fh:
        mapped = [tuple(int(x, 16) for x in line.split()[0].split("-")) for line in fh]
    addr = table + 2 * 0x100 + 1  # the high byte of table[0x100], where _ISdigit is
    while addr < table + 2 * 0x110000:
        hit = next((hi for lo, hi in mapped if lo <= addr < hi), None)
        if hit is None:
            return (addr - table) // 2
        addr = hit + 1
    return None


def child(dtype_name: str, which: str) -> int:
    """One loadtxt call in this process: exit 7 when no unmapped entry was found."""
    import numpy as np

    cp = 0xE9 if which == "latin1" else unmapped_code_point()
    if cp is None:
        print("every table entry up to U+10FFFF is mapped in this process: no certain crash")
        return 7
    dtype = {"int": np.int64, "float": np.float64}[dtype_name]
    print(f"np.loadtxt(['1' + chr({cp:#x})], dtype={dtype.__name__}, delimiter=',')", flush=True)
    try:
        np.loadtxt(["1" + chr(cp)], dtype=dtype, delimiter=",")
    except ValueError as e:
        print("ValueError:", e)
    return 0


CHILD = f"import sys; sys.path.insert(0, {str(HERE)!r}); import {Path(__file__).stem} as r; " \
        "sys.exit(r.child(*sys.argv[1:]))"
CHILD_FIXED = """
import numpy as np
try:
    np.loadtxt(["1" + chr(0x10FFFF)], dtype=np.int64, delimiter=",")
except ValueError:
    pass
"""


def run(code: str, *args: str, quiet: bool = False) -> int:
    """The child's exit status (retried while its layout maps the whole window: exit 7)."""
    for _ in range(10):
        proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True,
                              text=True)
        out = (proc.stdout + proc.stderr).strip()
        if out and not quiet:
            print("   ", out.replace("\n", "\n    "))
        if proc.returncode != 7:
            break
    return proc.returncode


def describe(rc: int) -> str:
    return "SIGSEGV" if rc == -signal.SIGSEGV else f"exit {rc}"


def main() -> int:
    import numpy as np

    print(f"numpy {np.__version__}, Python {sys.version.split()[0]}")
    results = {}
    for dtype, which in (("int", "unmapped"), ("float", "unmapped"), ("int", "latin1")):
        print(f"- dtype {dtype}, " + ("a code point whose table entry is unmapped:"
                                       if which == "unmapped" else "U+00E9 (inside the table):"))
        results[dtype, which] = rc = run(CHILD, dtype, which)
        print(f"    -> {describe(rc)}")
    fixed = [run(CHILD_FIXED, quiet=True) for _ in range(8)]
    n_crash = sum(rc == -signal.SIGSEGV for rc in fixed)
    print(f"- U+10FFFF in an int64 field, 8 fresh processes: {n_crash} SIGSEGV, "
          f"{len(fixed) - n_crash} returned")
    shown = (results["int", "unmapped"] == -signal.SIGSEGV
             and results["float", "unmapped"] == 0 and results["int", "latin1"] == 0)
    print("shown: numpy's integer loadtxt reads out of bounds on a code point above U+00FF"
          if shown else "not shown on this machine (see the output above)")
    return 0 if shown else 1


if __name__ == "__main__":
    sys.exit(main())
