"""The C core's own tests (csrc/tests), built standalone with CMake and run by ctest, both builds."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

CSRC = Path(__file__).resolve().parents[2] / "csrc"


@pytest.mark.slow  # builds both libraries and every C test
@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")
def test_c_core_builds_standalone_and_passes_ctest(tmp_path):
    build = tmp_path / "build"
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    subprocess.run(["cmake", "-S", str(CSRC), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                    "-DCMAKE_C_FLAGS=-Werror", *gen], check=True, capture_output=True, text=True)
    r = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    r = subprocess.run(["ctest", "--test-dir", str(build), "--output-on-failure"],
                       capture_output=True, text=True)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "100% tests passed" in r.stdout
    # every csrc/tests/test_*.c was built and run (a file missing from CMake's list would
    # otherwise pass unseen), and both precisions ran
    sources = sorted(p.stem.removeprefix("test_") for p in (CSRC / "tests").glob("test_*.c"))
    assert len(sources) >= 10, sources
    ran = set(re.findall(r"Test +#\d+: (\S+) \.+ +Passed", r.stdout))
    missing = [s for s in sources if not any(n == s or n.startswith(s + "_") for n in ran)]
    assert missing == [], f"C tests never run by ctest: {missing}"
    assert {"pipeline_f32", "kalman_f32"} <= ran


def test_processing_code_has_no_malloc_vla_or_stdio():
    # Portability promise of the C core: caller-owned memory, nothing printed.
    for src in CSRC.glob("*.c"):
        text = src.read_text()
        for banned in ("malloc", "calloc", "realloc", "free(", "printf", "<stdio.h>", "alloca"):
            assert banned not in text, f"{src.name} uses {banned}"
        # a VLA would be an array declared with a non-constant size: none of our arrays are
        for m in re.finditer(r"\b(?:rlgd_real|double|float|int)\s+\w+\[(\w+)\]", text):
            size = m.group(1)
            assert size.isdigit() or size.isupper(), f"{src.name}: array sized by {size}"
