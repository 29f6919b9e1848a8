"""Shared by the firmware tests: a recording and an exported configuration written for the
example firmware (examples/firmware), its builds run, their outputs read back."""

from __future__ import annotations

import shutil
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "firmware"
sys.path.insert(0, str(EXAMPLE))
from make_recording import write_recording  # noqa: E402

import rlgdemod  # noqa: E402
from rlgdemod.export import export_c_from_demodulator  # noqa: E402

#: Every method the C core runs, with the settings the firmware tests give it (no kalman-iq tuning:
#: it is the same on both sides either way, and the untuned default keeps the test short).
METHODS = {"kalman-iq": {}, "kalman": {}, "fir": {}, "integer-period": {}, "lms": {},
           "rls": {}, "notch": {}}


def have_arm_toolchain() -> str | None:
    """None when arm-none-eabi-gcc (with newlib) and qemu-system-arm (with mps2-an386) are here,
    else what is missing."""
    for tool in ("arm-none-eabi-gcc", "qemu-system-arm", "make"):
        if shutil.which(tool) is None:
            return f"{tool} is not installed (Debian: gcc-arm-none-eabi, libnewlib-arm-none-eabi, " \
                   f"qemu-system-arm)"
    r = subprocess.run(["arm-none-eabi-gcc", "-print-file-name=rdimon.specs"],
                       capture_output=True, text=True)
    if r.returncode != 0 or not Path(r.stdout.strip()).is_file():
        return "newlib's rdimon.specs is missing (Debian: libnewlib-arm-none-eabi)"
    r = subprocess.run(["qemu-system-arm", "-M", "help"], capture_output=True, text=True)
    if "mps2-an386" not in r.stdout:
        return "this qemu-system-arm has no mps2-an386 (Cortex-M4) board model"
    return None


def prepare(gen: Path, method: str, scenario: str, seconds: float, seed: int, *,
            counter_start: int = 0, bits: int = 32, print_every: int = 1, binary: bool = False,
            settings: dict | None = None, **overrides):
    """Write recording.h and gyros.{h,c} into ``gen``; return (record counts, Python double
    zero-lag output of the same configured demodulator, the Demodulator)."""
    rec = write_recording(gen, scenario, seconds, seed=seed, bits=bits,
                          counter_start=counter_start, print_every=print_every, binary=binary,
                          **overrides)
    z = rec.counts if rec.counts.ndim == 2 else rec.counts[:, None]
    kw = dict(METHODS[method])
    kw.update(settings or {})
    if method == "kalman-iq":
        kw.setdefault("tune", False)
    dm = rlgdemod.Demodulator(fs=rec.fs, method=method, n_gyros=z.shape[1], whole_record=True, **kw)
    dm.configure(z)
    export_c_from_demodulator(dm, name="gyros").write(gen)
    py = dm.process(z).zero_lag
    return z, py.reshape(z.shape), dm


def python_float(z: np.ndarray, method: str, fs: float = 4000.0, settings: dict | None = None):
    """The package's own float build (the desktop float core) on the same record and settings."""
    kw = dict(METHODS[method])
    kw.update(settings or {})
    if method == "kalman-iq":
        kw.setdefault("tune", False)
    dm = rlgdemod.Demodulator(fs=fs, method=method, n_gyros=z.shape[1], whole_record=True,
                              precision="float", **kw)
    dm.configure(z)
    return dm.process(z).zero_lag.reshape(z.shape)


def make(gen: Path, build: Path, *targets: str, capacity: bool = True, guard: bool = True) -> None:
    r = subprocess.run(["make", "-s", "-j2", "-C", str(EXAMPLE), f"GEN={gen}", f"BUILD={build}",
                        f"CAPACITY={int(capacity)}", f"GUARD={int(guard)}", *targets],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def parse_output(text: str, axes: int, real_size: int) -> tuple[np.ndarray, dict]:
    """The firmware's lines -> absolute zero-lag angles (n, axes) as float64, and the summary."""
    fmt = "<f" if real_size == 4 else "<d"
    rows, summary, info = [], {}, ""
    for line in text.splitlines():
        if line.startswith("# samples"):
            parts = line[2:].split()
            summary = {parts[i]: int(parts[i + 1]) for i in range(0, len(parts), 2)}
        elif line.startswith("# error"):
            raise AssertionError(line)
        elif line.startswith("#"):
            info += line
        elif line:
            f = line.split()
            rows.append([int(f[2 * a]) + struct.unpack(fmt, bytes.fromhex(f[2 * a + 1])[::-1])[0]
                         for a in range(axes)])
    summary["info"] = info
    return np.array(rows, dtype=np.float64).reshape(-1, axes), summary


def run_desktop(build: Path, precision: str, axes: int):
    exe = build / ("demo_desktop" if precision == "double" else "demo_desktop_f32")
    r = subprocess.run([str(exe)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr
    return parse_output(r.stdout, axes, 8 if precision == "double" else 4)


def run_qemu(build: Path, axes: int, timeout: float = 600):
    # The target's stdout goes to a file, never a pipe: QEMU's semihosting writes to a non-blocking
    # stdout and drops what a full pipe refuses (a slow reader under load lost 35000 of 40000 lines
    # with exit status 0), where a regular file takes every write.
    out_path = build / "qemu_stdout.txt"
    with open(out_path, "wb") as out:
        r = subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-nographic",
                            "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
                            "-kernel", str(build / "demo_m4.elf")], stdin=subprocess.DEVNULL,
                           stdout=out, stderr=subprocess.PIPE, text=True, timeout=timeout)
    text = out_path.read_text()
    assert r.returncode == 0, text[-2000:] + r.stderr
    return parse_output(text, axes, 4)
