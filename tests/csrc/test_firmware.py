"""The C core as firmware uses it: every header from C++, the float build float throughout, the
build-info check, and (when the Arm toolchain and QEMU are installed) the core on a Cortex-M4F."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CSRC = ROOT / "csrc"


def test_cxx_test_includes_every_header_first_on_its_own():
    # csrc/tests/test_cxx.cpp is the C++ link test ctest runs (tests/csrc/test_ctests.py): a header it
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


# --------------------------------------------------------------------------------------------------
# On an emulated Cortex-M4F (QEMU's MPS2 AN386): the example firmware, float build, every method.

import os  # noqa: E402

import numpy as np  # noqa: E402

import firmware_tools as fw  # noqa: E402

_MISSING = fw.have_arm_toolchain()
needs_arm = pytest.mark.skipif(_MISSING is not None, reason=f"Cortex-M4F tests skipped: {_MISSING}")

#: The records of the accuracy test: 10 s each (QEMU runs 40 000 samples in about a second).
CASES = {
    "turntable": dict(scenario="turntable", seconds=10.0, seed=1, counter_start=0),
    "radar_scan_noisy": dict(scenario="radar_scan", seconds=10.0, seed=2, counter_start=2**40,
                             noise_injection=0.5),
}


def _m4_output_within(gen, build, z, py, method, what, settings=None):
    """The exported configuration in ``gen`` built for the Cortex-M4F and run under QEMU: its
    output within 0.01 pulse of the Python double result ``py`` and of the desktop float core."""
    fw.make(gen, build, "m4")
    out, summary = fw.run_qemu(build, 1)
    py_float = fw.python_float(z, method, settings=settings)
    assert out.shape == py.shape and summary["samples"] == z.shape[0]
    vs_double, vs_float = np.abs(out - py).max(), np.abs(out - py_float).max()
    print(f"{what}: Cortex-M4F float vs Python double max |diff| {vs_double:.2e}, vs the "
          f"desktop float core {vs_float:.2e} pulses")
    assert vs_double <= 0.01
    assert vs_float <= 0.01
    return summary


@needs_arm
@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("method", list(fw.METHODS))
def test_cortex_m4f_output_is_the_desktop_and_python_result(method, case, tmp_path):
    gen, build = tmp_path / "gen", tmp_path / "build"
    z, py, dm = fw.prepare(gen, method, binary=True, **CASES[case])
    _m4_output_within(gen, build, z, py, method, f"{method} {case}")


@needs_arm
@pytest.mark.parametrize("method", ["kalman-iq", "lms"])
def test_cortex_m4f_guard_holds_read_errors_and_follows_slips_as_python(method, tmp_path):
    # the read-error guard on the target (rlgd_guard_demod_step in the interrupt): read errors of
    # 100 to 10 000 pulses, slips of 1 to 100 that stay and a 200 deg/s shock on the turntable,
    # 6 s, seed 31; the same samples held, the same read errors and jumps found as in the package
    gen, build = tmp_path / "gen", tmp_path / "build"
    z, py, dm = fw.prepare(gen, method, "turntable", 6.0, 31, binary=True, read_errors=6,
                           read_error_pulses=[100.0, 10000.0], slips=4, slip_pulses=[1, 100],
                           shocks=1, shock_rate_deg_s=200.0, shock_rise_ms=5.0,
                           shock_hold_ms=10.0)
    rep = dm.settings[0]["read_error_guard"]
    assert rep["read_errors"] >= 5 and rep["jumps"] >= 2
    summary = _m4_output_within(gen, build, z, py, method, f"{method} behind the guard")
    assert [summary[k] for k in ("rejected", "read_errors", "jumps")] == \
        [rep[k] for k in ("rejected", "read_errors", "jumps")]


@needs_arm
def test_cortex_m4f_runs_a_vibration_mode_as_the_desktop_and_python(tmp_path):
    # kalman-iq with a mode of the body at a 150 Hz line of 30 pulses (given: the same design on
    # every side), drive noise 0.2, fast sine tracking, from 2^40: the body tone in the firmware's
    # configuration (num_body_tones) on the target's float build
    gen, build = tmp_path / "gen", tmp_path / "build"
    lines = {"iq_vibration_hz": [150.0]}
    z, py, dm = fw.prepare(gen, "kalman-iq", "static", 10.0, 20, counter_start=2**40, binary=True,
                           settings=lines, noise_injection=0.2, vibration_pulses=30.0,
                           vibration_hz=[150.0], motion="sine", amplitude_deg=5.0, freq_hz=1.0)
    s = dm.settings[0]
    assert s["iq_vibration_hz"] == [150.0] and s["agile_episodes"] == 0
    assert s["read_error_guard"]["rejected"] == 0  # (the target has neither)
    _m4_output_within(gen, build, z, py, "kalman-iq", "kalman-iq with a 150 Hz mode",
                      settings=lines)


@needs_arm
@pytest.mark.parametrize("method", list(fw.METHODS))
def test_cortex_m4f_long_run_from_2_pow_40_does_not_drift(method, tmp_path):
    # 100 deg/s from a counter at 2^40 (scenario high_rate, seed 3), read as a 32-bit counter that
    # wraps: 30 s in CI; RLGDEMOD_FIRMWARE_HOUR=1 runs the full hour (minutes per method).
    hour = os.environ.get("RLGDEMOD_FIRMWARE_HOUR") == "1"
    seconds, every = (3600.0, 400) if hour else (30.0, 40)
    gen, build = tmp_path / "gen", tmp_path / "build"
    z, py, _ = fw.prepare(gen, method, "high_rate", seconds, 3, counter_start=2**40,
                          print_every=every, binary=True)
    fw.make(gen, build, "m4")
    out, _ = fw.run_qemu(build, 1, timeout=7200 if hour else 600)
    diff = out - py[::every]
    per_s = int(4000 / every)
    first, last = diff[per_s:2 * per_s], diff[-per_s:]
    print(f"{method}: {seconds:g} s at 100 deg/s from 2^40 ({z[-1, 0] - z[0, 0]} pulses): target "
          f"vs Python double, max |diff| {np.abs(diff).max():.2e}, mean 2nd s {first.mean():.2e}, "
          f"last s {last.mean():.2e} pulses")
    assert np.abs(diff).max() <= 0.1
    assert abs(last.mean() - first.mean()) <= 0.1


@pytest.fixture(scope="module")
def three_gyro_image(tmp_path_factory):
    """The default method's firmware for three gyros (scenario three_axes, 2 s, seed 0), built
    and run once: the image, its build folder and the run's summary."""
    import measure

    work = tmp_path_factory.mktemp("m4_three_gyros")
    gen, build = work / "gen", work / "build"
    z, _, _ = fw.prepare(gen, "kalman-iq", "three_axes", 2.0, 0, binary=True)
    fw.make(gen, build, "m4")
    _, summary = fw.run_qemu(build, z.shape[1])
    return measure, build / "demo_m4.elf", build, summary


@needs_arm
def test_float_step_functions_call_no_double_routine(three_gyro_image):
    # Read from the linked image: every function the sample interrupt can reach (every method's
    # path: rlgd_demod_step switches between them), and no call through a register to hide one.
    measure, elf, build, _ = three_gyro_image
    graph, _ = measure.call_graph(elf)
    reached = measure.reachable(graph, "sample_timer_isr")
    assert {"rlgd_demod_step", "rlgd_iqkf_step_dither", "rlgd_fir_step", "rlgd_unwrap_step",
            "rlgd_kalman_step", "rlgd_notch_step", "sinf"} <= reached
    assert "<indirect>" not in reached
    assert sorted(f for f in reached if measure.DOUBLE_ROUTINE.match(f)) == []
    # and the check sees one where there is one: init converts the double settings once
    assert any(measure.DOUBLE_ROUTINE.match(f) for f in measure.reachable(graph, "rlgd_demod_init"))


#: A firmware that screens each count itself, as rlgd_guard.h's per-sample functions are for (the
#: example does not): the guard's screen and bridge, and its setup (in double on purpose).
GUARD_MAIN = r"""
#include "rlgd_guard.h"
static rlgd_guard g;
static const double signature[4] = {1.0, 0.5, 0.25, 0.125}, nuisance[4] = {0.0, 1.0, 0.0, -1.0};
int main(void)
{
    volatile rlgd_count z = 12345;
    volatile rlgd_real dz = 0.5f;
    int flags;
    rlgd_count fed;
    rlgd_guard_init(&g, &rlgd_guard_default_config);
    rlgd_guard_set_step(&g, signature, 4, 0);
    rlgd_guard_set_step_nuisance(&g, nuisance, 1);
    fed = rlgd_guard_screen(&g, z, dz, &flags);
    fed += rlgd_guard_bridge(&g, dz);
    return (int)fed + flags;
}
"""


@needs_arm
def test_float_guard_per_sample_functions_call_no_double_routine(tmp_path):
    # The guard in front of a method computes in rlgd_real: linked for the Cortex-M4F as the
    # example is (its flags), read from the image as the interrupt's path is above.
    import measure

    (tmp_path / "main.c").write_text(GUARD_MAIN)
    elf = tmp_path / "guard_m4.elf"
    cmd = ["arm-none-eabi-gcc", "-std=c99", "-O2", "-fno-math-errno", "-Wall", "-Wextra",
           "-Wdouble-promotion", "-Werror", "-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16",
           "-mfloat-abi=hard", "-ffunction-sections", "-fdata-sections", "-DRLGD_USE_FLOAT",
           f"-I{CSRC}", str(tmp_path / "main.c"), *map(str, sorted(CSRC.glob("*.c"))),
           str(fw.EXAMPLE / "startup_cm4.c"), "--specs=rdimon.specs",
           "-T", str(fw.EXAMPLE / "mps2_an386.ld"), "-Wl,--gc-sections", "-lm", "-o", str(elf)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    graph, _ = measure.call_graph(elf)
    reached = (measure.reachable(graph, "rlgd_guard_screen")
               | measure.reachable(graph, "rlgd_guard_bridge"))
    assert {"rlgd_guard_screen", "rlgd_guard_bridge", "rlgd_iqkf_predict_dz"} <= reached
    assert "<indirect>" not in reached
    assert sorted(f for f in reached if measure.DOUBLE_ROUTINE.match(f)) == []
    # and the check sees one where there is one: the nuisance's normal equations, inverted in
    # double once
    setup = measure.reachable(graph, "rlgd_guard_set_step_nuisance")
    assert any(measure.DOUBLE_ROUTINE.match(f) for f in setup)


@needs_arm
def test_default_method_fits_three_gyros_on_a_168_mhz_cortex_m4f(three_gyro_image):
    measure, _, _, summary = three_gyro_image
    per_gyro = measure.instructions_per_sample(summary) / 3
    load = 3 * 4000 * per_gyro / 168e6  # 1 instruction taken as 1 cycle
    state = int(summary["info"].split("state ")[1].split(" bytes")[0])
    print(f"kalman-iq, three gyros: {per_gyro:.0f} instructions per sample per gyro, "
          f"{100 * load:.1f} % of a 168 MHz Cortex-M4F at 4 kHz, state {state} bytes per gyro")
    assert summary["calibration_ticks_200000"] > 0
    assert load <= 0.10
    assert state <= 4096


# --------------------------------------------------------------------------------------------------
# The Python binding against the library's build info: the mirrors are checked, not trusted.

def test_binding_checks_its_mirrors_against_the_library(monkeypatch):
    import ctypes

    from rlgdemod.core import binding

    lib = binding.library("double")
    info = binding.check_build(lib, "double")
    assert info.real_size == 8 and info.sizeof_demod == lib.rlgd_sizeof_demod()
    assert binding.check_build(binding.library("float"), "float").real_size == 4
    with pytest.raises(ImportError, match="scalar is 8 bytes"):
        binding.check_build(lib, "float")  # the double library taken for the float one

    class WrongLms(ctypes.Structure):  # a mirror that drifted from the C struct
        _fields_ = [("mu", ctypes.c_double), ("hp_hz", ctypes.c_float)]

    monkeypatch.setitem(binding.MIRRORS, "rlgd_demod_lms_settings", WrongLms)
    with pytest.raises(ImportError, match=r"rlgd_demod_lms_settings.hp_hz is at offset 8, 8 bytes"):
        binding.check_build(lib, "double")

    class Extra(ctypes.Structure):  # a field C does not have
        _fields_ = [("period_s", ctypes.c_double), ("spare", ctypes.c_double)]

    monkeypatch.setitem(binding.MIRRORS, "rlgd_demod_lms_settings", binding.DemodLmsSettings)
    monkeypatch.setitem(binding.MIRRORS, "rlgd_demod_moving_average_settings", Extra)
    with pytest.raises(ImportError, match="Extra.spare is not in the library's layout table"):
        binding.check_build(lib, "double")


def test_checked_init_refuses_another_build_key_before_touching_memory():
    import ctypes

    import numpy as np

    from rlgdemod.core import binding

    lib = binding.library("double")
    size = lib.rlgd_sizeof_demod()
    buf = np.full(size, 0xAB, dtype=np.uint8)
    cfg = binding.demod_config("fir", {})
    taps = np.array([0.25, 0.5, 0.25])
    args = (ctypes.c_void_p(buf.ctypes.data), ctypes.byref(cfg),
            taps.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), 3, None, 0)
    float_key = binding.library("float").build_info.build_key
    assert lib.rlgd_demod_init_checked(float_key, size, *args) == 5  # RLGD_ERR_BUILD
    assert lib.rlgd_demod_init_checked(lib.build_info.build_key, size + 8, *args) == 5
    assert (buf == 0xAB).all()
    assert lib.rlgd_demod_init_checked(lib.build_info.build_key, size, *args) == 0
