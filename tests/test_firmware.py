"""The C core as firmware uses it: every header from C++, the float build float throughout, the
build-info check, and (when the Arm toolchain and QEMU are installed) the core on a Cortex-M4F."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CSRC = ROOT / "csrc"


def test_cxx_test_includes_every_header_first_on_its_own():
    # csrc/tests/test_cxx.cpp is the C++ link test ctest runs (tests/test_ctests.py): a header it
    # forgot would go unchecked.
    text = (CSRC / "tests" / "test_cxx.cpp").read_text()
    included = re.findall(r'^#include "(\w+\.h)"', text, re.M)
    headers = sorted(p.name for p in CSRC.glob("*.h"))
    assert sorted(set(included)) == headers
    assert included[-1] == "rlgdemod.h"  # the umbrella last, so every other one stands alone


def test_every_header_has_its_own_extern_c_guard():
    for h in CSRC.glob("*.h"):
        text = h.read_text()
        assert re.search(r'#ifdef __cplusplus\s*\nextern "C" \{\s*\n#endif', text), h.name
        assert re.search(r"#ifdef __cplusplus\s*\n\}\s*\n#endif", text), h.name


@pytest.mark.skipif(shutil.which("c++") is None, reason="no C++ compiler (c++) on this machine")
@pytest.mark.parametrize("header", sorted(p.name for p in CSRC.glob("*.h")))
def test_each_header_compiles_alone_as_cxx(header, tmp_path):
    src = tmp_path / "one.cpp"
    src.write_text(f'#include "{header}"\nint main() {{ return 0; }}\n')
    for flags in ([], ["-DRLGD_USE_FLOAT"]):
        r = subprocess.run(["c++", "-std=c++11", "-Wall", "-Wextra", "-pedantic", "-Werror",
                            "-fsyntax-only", f"-I{CSRC}", *flags, str(src)],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr


def _c_compilers():
    return [cc for cc in ("gcc", "clang") if shutil.which(cc)]


@pytest.mark.skipif(not _c_compilers(), reason="neither gcc nor clang is installed")
@pytest.mark.parametrize("source", sorted(p.name for p in CSRC.glob("*.c")))
def test_float_build_has_no_double_promotion(source):
    # On a single-precision FPU (Cortex-M4F) every float widened to double is a software-float
    # library call; the float build must not do it anywhere (the per-sample path is also checked
    # on the linked Arm image, test_float_step_functions_call_no_double_routine).
    for cc in _c_compilers():
        r = subprocess.run([cc, "-std=c99", "-DRLGD_USE_FLOAT", "-Wall", "-Wextra",
                            "-Wdouble-promotion", "-Werror", "-fsyntax-only", f"-I{CSRC}",
                            str(CSRC / source)], capture_output=True, text=True)
        assert r.returncode == 0, f"{cc}: {r.stderr}"
