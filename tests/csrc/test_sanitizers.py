"""The C core under AddressSanitizer + UndefinedBehaviorSanitizer, and fuzzed (issue 16).

- the C tests (csrc/tests, double and float) built with -DRLGD_SANITIZE=ON (-fsanitize=address,
  undefined -fno-sanitize-recover=all) by the default compiler (gcc has both sanitizers without
  extra packages) and run by ctest: any report fails the run;
- the fuzz harness of the C API (csrc/fuzz/fuzz_api.c: every *_init with random settings, every
  *_step/*_process on random records), through its seeded random driver (any compiler), and through
  libFuzzer when clang and its libFuzzer runtime are installed (otherwise that test skips and says
  why). Each fuzz target runs RLGD_FUZZ_SECONDS seconds (default 8: about 30 s in all for CI);
  `RLGD_FUZZ_SECONDS=600 pytest tests/csrc/test_sanitizers.py` fuzzes ten minutes a target.
  RLGD_FUZZ_SEED picks the random driver's seed (default 1).
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

CSRC = Path(__file__).resolve().parents[2] / "csrc"
FUZZ_SECONDS = float(os.environ.get("RLGD_FUZZ_SECONDS", "8"))
FUZZ_SEED = int(os.environ.get("RLGD_FUZZ_SEED", "1"))

# Stop at the first report, and say where (abort so that the random driver writes the input).
SAN_ENV = {
    "ASAN_OPTIONS": "abort_on_error=1:detect_leaks=1:strict_string_checks=1",
    "UBSAN_OPTIONS": "abort_on_error=1:print_stacktrace=1:halt_on_error=1",
}

needs_cmake = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")


def _configure_and_build(build: Path, cc: str | None = None, tests: bool = True) -> str:
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    env = dict(os.environ, **({"CC": cc} if cc else {}))
    r = subprocess.run(["cmake", "-S", str(CSRC), "-B", str(build), "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                        "-DRLGD_SANITIZE=ON", "-DRLGD_FUZZ=ON",
                        f"-DRLGD_BUILD_TESTS={'ON' if tests else 'OFF'}", *gen],
                       capture_output=True, text=True, env=env)
    if r.returncode != 0:
        return "configure failed: " + r.stdout[-2000:] + r.stderr[-2000:]
    r = subprocess.run(["cmake", "--build", str(build)], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        return "build failed: " + r.stdout[-4000:] + r.stderr[-4000:]
    return r.stdout


def _sanitizers_work(cc: str) -> str | None:
    """Why the compiler cannot build and run a sanitized program, or None when it can."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "t.c"
        src.write_text("int main(void) { return 0; }\n")
        r = subprocess.run([cc, "-fsanitize=address,undefined", str(src), "-o", str(Path(tmp) / "t")],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return f"{cc} cannot link -fsanitize=address,undefined: {r.stderr.strip()[:200]}"
        r = subprocess.run([str(Path(tmp) / "t")], capture_output=True, text=True,
                           env=dict(os.environ, **SAN_ENV))
        if r.returncode != 0:
            return f"a sanitized program does not run here: {r.stderr.strip()[:200]}"
    return None


@pytest.fixture(scope="module")
def sanitized_build(tmp_path_factory):
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if shutil.which("cmake") is None or cc is None:
        pytest.skip("cmake or a C compiler is not installed")
    why = _sanitizers_work(cc)
    if why:
        pytest.skip(why)
    build = tmp_path_factory.mktemp("sanitized")
    out = _configure_and_build(build)
    assert not out.startswith(("configure failed", "build failed")), out
    return build


def _run(cmd, timeout, cwd):
    r = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, **SAN_ENV),
                       timeout=timeout, cwd=cwd)
    text = r.stdout + r.stderr
    return r.returncode, text


@needs_cmake
def test_c_tests_pass_under_asan_and_ubsan(sanitized_build):
    code, text = _run(["ctest", "--test-dir", str(sanitized_build), "--output-on-failure"], 600,
                      sanitized_build)
    print(text[-3000:])
    assert code == 0, text[-6000:]
    assert "100% tests passed" in text
    assert "robustness_f32" in text and "kalman_f32" in text and "robustness" in text
    for report in ("runtime error", "AddressSanitizer", "LeakSanitizer"):
        assert report not in text, text[-6000:]


@needs_cmake
@pytest.mark.parametrize("target", ["fuzz_random", "fuzz_random_f32"])
def test_fuzz_random_driver_finds_nothing(sanitized_build, target, tmp_path):
    exe = sanitized_build / "fuzz" / target
    code, text = _run([str(exe), "--seed", str(FUZZ_SEED), "--seconds", str(FUZZ_SECONDS)],
                      FUZZ_SECONDS + 300, tmp_path)
    print(text[-2000:])
    assert code == 0, text[-6000:]
    assert "no failure" in text
    assert "runtime error" not in text and "Sanitizer" not in text, text[-6000:]


@pytest.fixture(scope="module")
def libfuzzer_build(tmp_path_factory):
    clang = shutil.which("clang")
    if shutil.which("cmake") is None or clang is None:
        pytest.skip("clang is not installed (.ci/run installs clang and libclang-rt-14-dev); "
                    "the seeded random driver fuzzes instead")
    build = tmp_path_factory.mktemp("libfuzzer")
    out = _configure_and_build(build, cc=clang, tests=False)
    if out.startswith("configure failed"):
        pytest.skip(f"clang cannot configure the sanitized build: {out[:300]}")
    assert not out.startswith("build failed"), out
    if not (build / "fuzz" / "fuzz_api").exists():
        pytest.skip("clang has no libFuzzer runtime (Debian: libclang-rt-14-dev); the seeded random "
                    "driver fuzzes instead")
    return build


@pytest.mark.parametrize("target", ["fuzz_api", "fuzz_api_f32"])
def test_libfuzzer_finds_nothing(libfuzzer_build, target, tmp_path):
    exe = libfuzzer_build / "fuzz" / target
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    code, text = _run([str(exe), f"-max_total_time={int(max(FUZZ_SECONDS, 1))}", "-max_len=4096",
                       "-timeout=20", "-print_final_stats=1", str(corpus)],
                      FUZZ_SECONDS + 300, tmp_path)
    print(text[-2000:])
    assert code == 0, text[-6000:]
    assert "Done" in text
    assert "runtime error" not in text and "ERROR:" not in text, text[-6000:]
