"""The C core on a Cortex-M4F, per method: code, stack, state, instructions per sample, CPU load.

    python bench/firmware_m4.py [--seconds 2] [--seed 0] [--json out.json]

For each method: a three-gyro record (simulator scenario three_axes: 343, 379, 411 Hz, seed
--seed, --seconds long) is exported with `rlgdemod export-c` (configured from the record as demod
does; kalman-iq untuned), the example firmware (examples/firmware) is cross-compiled for
-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard (float build, the exported capacities, -O2) and
run under qemu-system-arm -M mps2-an386 -icount shift=0, where SysTick counts instructions
(calibrated on a loop of 200 000 instructions). Columns:

* image text/data/bss: arm-none-eabi-size of the whole firmware (every method's code is linked:
  rlgd_demod switches between them; the tables, recording excluded, streamed from a file);
* path code: bytes of the functions on the method's per-sample path (the interrupt, the unwrapper,
  rlgd_demod_step and the method's own parts, from the image's call graph and nm sizes);
* stack: the deepest sum of frames on that path: -fstack-usage's for the core and the example,
  read from the prologues (push, vpush, sub sp) for libgcc's and newlib's functions (listed);
* state: sizeof(rlgd_demod) + sizeof(rlgd_unwrap) per gyro, float, exported capacities;
* guard: sizeof(rlgd_guard) per gyro, the read-error guard's state (its predictor, the step
  detector's quiet twin, the spare copy of the method for provisional samples);
* instr/sample: instructions in the sample interrupt per sample, per gyro (1 instruction taken as
  1 cycle: an estimate; loads, taken branches, divisions and sqrt take more on a real M4), with
  the guard in front of the method (the example's default, rlgd_guard_demod_step) and, built
  with GUARD=0 in the same run, the method alone (rlgd_demod_step);
* load: three gyros at 4 kHz on a 168 MHz Cortex-M4F, 3 x 4000 x instr / 168e6, with the guard.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "csrc"))
sys.path.insert(0, str(ROOT / "examples" / "firmware"))

import firmware_tools as fw  # noqa: E402
import measure  # noqa: E402


def measure_method(method: str, seconds: float, seed: int, work: Path) -> dict:
    gen, build = work / method / "gen", work / method / "build"
    z, _, _ = fw.prepare(gen, method, "three_axes", seconds, seed, binary=True)
    fw.make(gen, build, "m4")
    elf = build / "demo_m4.elf"
    _, summary = fw.run_qemu(build, z.shape[1])
    axes = z.shape[1]
    per_gyro = measure.instructions_per_sample(summary) / axes
    state = int(summary["info"].split("state ")[1].split(" bytes")[0])
    guard_state = int(summary["info"].split("guard ")[1].split(" bytes")[0])
    bare = work / method / "build_no_guard"  # the baseline: the same tables, no guard
    fw.make(gen, bare, "m4", guard=False)
    _, bare_summary = fw.run_qemu(bare, axes)
    out = {"method": method, **measure.image_size(elf), **measure.analyse(elf, build, method),
           "state_bytes_per_gyro": state, "guard_bytes_per_gyro": guard_state,
           "instructions_per_sample_per_gyro": per_gyro,
           "instructions_per_sample_per_gyro_without_guard":
               measure.instructions_per_sample(bare_summary) / axes,
           "cpu_load_3_gyros_4khz_168mhz": 3 * 4000 * per_gyro / 168e6}
    out.pop("path_functions")
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    missing = fw.have_arm_toolchain()
    if missing:
        raise SystemExit(f"firmware_m4: {missing}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for method in fw.METHODS:
            rows.append(measure_method(method, a.seconds, a.seed, Path(tmp)))
    print(f"three_axes, {a.seconds:g} s, seed {a.seed}; float build on qemu-system-arm -M mps2-an386")
    print("| method | image text / data / bss (B) | path code (B) | stack (B) | state per gyro (B) "
          "| guard per gyro (B) | instr/sample per gyro: guarded / alone (ratio) "
          "| load, 3 gyros at 4 kHz, 168 MHz |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        guarded = r["instructions_per_sample_per_gyro"]
        alone = r["instructions_per_sample_per_gyro_without_guard"]
        print(f"| {r['method']} | {r['text']} / {r['data']} / {r['bss']} | {r['path_code_bytes']} "
              f"| {r['stack_bytes']} | {r['state_bytes_per_gyro']} | {r['guard_bytes_per_gyro']} "
              f"| {guarded:.0f} / {alone:.0f} ({guarded / alone:.2f}) "
              f"| {100 * r['cpu_load_3_gyros_4khz_168mhz']:.2f} % |")
    doubles = {r["method"]: r["double_routines"] for r in rows if r["double_routines"]}
    print("double-precision routines reached from the interrupt:", doubles or "none")
    print("stack frames read from the disassembly (library code, no -fstack-usage):",
          sorted({f for r in rows for f in r["stack_from_disassembly"]}))
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
