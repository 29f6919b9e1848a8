"""Write recording.h: a simulated gyro counter sequence as the firmware example reads it.

The counts come from rlgdemod's simulator (scenario, seconds, seed and any simulator parameter),
wrapped to the hardware counter's width (16 or 32 bits) as the registers would hold them, with the
true 64-bit count of the first sample (so that the firmware's count starts where the record does,
e.g. at 2^40). Also writes the unwrapped counts and the truth beside it (recording.npz) for the
comparison on the desktop.

    python make_recording.py --scenario turntable --seconds 10 --seed 1 --bits 32 -o build/

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> rec = write_recording(d, "static", 0.01, seed=0, bits=16)
>>> "RECORDING_NUM_SAMPLES 40" in (d / "recording.h").read_text()
True
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from rlgdemod.sim import simulate


def write_recording(out_dir, scenario: str, seconds: float, *, seed: int = 0, bits: int = 32,
                    counter_start: int = 0, print_every: int = 1, fs: float = 4000.0,
                    binary: bool = False, **overrides):
    """Simulate, write ``recording.h`` and ``recording.npz`` into ``out_dir``; return the record.

    ``binary``: the readings go to ``recording.bin`` (uint32 little-endian, sample x axis), which
    the firmware streams (``RECORDING_FILE``), and ``recording.h`` holds only the metadata: for
    records too long to compile in (an hour at 4 kHz)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    rec = simulate(scenario, seconds=seconds, fs=fs, seed=seed, counter_bits=64,
                   counter_start=counter_start, **overrides)
    z = rec.counts if rec.counts.ndim == 2 else rec.counts[:, None]
    n, axes = z.shape
    raw = (z.astype(np.uint64) & np.uint64((1 << bits) - 1)).astype(np.uint32)
    if binary:
        raw.astype("<u4").tofile(out_dir / "recording.bin")
        data = f'#define RECORDING_FILE "{(out_dir / "recording.bin").resolve()}"\n'
    else:
        rows = ",\n".join("{" + ", ".join(f"{v}u" for v in row) + "}" for row in raw)
        data = (f"/* the counter registers' readings, sample x axis */\n"
                f"static const uint32_t recording_raw[{n}][{axes}] = {{\n{rows}}};\n")
    text = (f"/* recording.h: written by make_recording.py, do not edit.\n"
            f" * rlgdemod simulator: scenario {scenario!r}, {seconds:g} s at {fs:g} Hz, seed {seed},"
            f"\n * overrides {overrides}, counter start {counter_start}, read as a {bits}-bit "
            f"counter. */\n"
            f"#ifndef RECORDING_H\n#define RECORDING_H\n#include <stdint.h>\n"
            f"#define RECORDING_NUM_SAMPLES {n}\n#define RECORDING_NUM_AXES {axes}\n"
            f"#define RECORDING_COUNTER_BITS {bits}\n#define RECORDING_FS_HZ {fs!r}\n"
            f"#define RECORDING_PRINT_EVERY {print_every}\n"
            f"/* the true count of the first sample, per axis */\n"
            f"static const int64_t recording_start_count[{axes}] = {{"
            + ", ".join(f"INT64_C({int(v)})" for v in z[0]) + "};\n"
            + data + "#endif\n")
    (out_dir / "recording.h").write_text(text)
    np.savez(out_dir / "recording.npz", counts=z, truth=rec.truth.reshape(n, axes), fs=fs,
             print_every=print_every)
    return rec


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default="turntable")
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--bits", type=int, default=32, help="hardware counter width (2..32)")
    ap.add_argument("--counter-start", type=int, default=0, help="true count of the first sample")
    ap.add_argument("--print-every", type=int, default=1, help="print every Nth sample")
    ap.add_argument("--noise-injection", type=float, default=None)
    ap.add_argument("--binary", action="store_true", help="readings to recording.bin (long runs)")
    ap.add_argument("-o", "--out", default=".")
    a = ap.parse_args(argv)
    extra = {} if a.noise_injection is None else {"noise_injection": a.noise_injection}
    write_recording(a.out, a.scenario, a.seconds, seed=a.seed, bits=a.bits,
                    counter_start=a.counter_start, print_every=a.print_every, binary=a.binary,
                    **extra)


if __name__ == "__main__":
    main()
