"""Read a linked Cortex-M image of the firmware example: its call graph, the code and worst stack
of the per-sample path, the soft-float double routines it reaches, and the interrupt's cost.

Used by bench/firmware_m4.py (the figures in docs/firmware.md) and tests/csrc/test_firmware.py.
Instructions are counted by QEMU's -icount (one instruction per virtual nanosecond) through
SysTick, calibrated by a loop of a known number of instructions; a Cortex-M4 executes most
instructions in one cycle (loads, branches and divisions take more), so "1 instruction = 1 cycle"
is an estimate of the cycle count, from below.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

#: Soft-float double routines of libgcc (AEABI names and their GCC aliases) and libm's double
#: functions: none of them may be reached from the interrupt in the float build.
DOUBLE_ROUTINE = re.compile(
    r"^(__aeabi_(d\w+|[fil]2d|ui2d|ul2d|l2d|f2d|cd\w+)|__\w+df\d|__extendsfdf2|__truncdfsf2|"
    r"__float(un)?[sd]idf|__fix(uns)?df\w+|sin|cos|tan|exp|log|sqrt|pow|fmod|floor|ceil|atan2?|"
    r"acos|asin|fabs|l?l?round|l?l?rint)$")

_BRANCH = re.compile(r"\t(?:bl|blx|b(?:eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?)(?:\.[wn])?"
                     r"\s+[0-9a-f]+ <([^>+]+)(?:\+0x[0-9a-f]+)?>")


def call_graph(elf: Path) -> tuple[dict[str, set[str]], dict[str, int]]:
    """Direct calls and tail branches of every function in ``elf`` (``"<indirect>"`` for a call
    through a register), and each function's size in bytes."""
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)],
                         capture_output=True, text=True, check=True).stdout
    graph: dict[str, set[str]] = {}
    cur = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            cur = m.group(1)
            graph.setdefault(cur, set())
            continue
        if cur is None:
            continue
        m = _BRANCH.search(line)
        if m and m.group(1) != cur:
            graph[cur].add(m.group(1))
        elif re.search(r"\tblx\s+r\d+", line):
            graph[cur].add("<indirect>")
    nm = subprocess.run(["arm-none-eabi-nm", "-S", str(elf)], capture_output=True, text=True,
                        check=True).stdout
    sizes = {}
    for line in nm.splitlines():
        f = line.split()
        if len(f) == 4 and f[2] in "tTwW":
            sizes[f[3]] = int(f[1], 16)
    return graph, sizes


def reachable(graph: dict[str, set[str]], root: str, exclude: frozenset = frozenset()) -> set[str]:
    seen, stack = set(), [root]
    while stack:
        f = stack.pop()
        if f in seen or f in exclude:
            continue
        seen.add(f)
        stack.extend(graph.get(f, ()))
    return seen


def stack_usage(build: Path) -> dict[str, int]:
    """Frame size of every function compiled with -fstack-usage (the .su files in ``build``)."""
    frames = {}
    for su in build.glob("*.su"):
        for line in su.read_text().splitlines():
            where, size, _kind = line.rsplit("\t", 2)
            frames[where.rsplit(":", 1)[-1]] = int(size)
    return frames


def frames_from_disassembly(elf: Path) -> dict[str, int]:
    """Frame sizes read from the prologues (push, vpush, sub sp) of every function: for the
    library functions that have no .su file (libgcc, newlib)."""
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", str(elf)],
                         capture_output=True, text=True, check=True).stdout
    frames: dict[str, int] = {}
    cur = None
    for line in dis.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.+)>:$", line)
        if m:
            cur = m.group(1)
            frames[cur] = 0
            continue
        if cur is None:
            continue
        m = re.search(r"	(v?push)(?:\.w)?\s+\{([^}]*)\}", line)
        if m:
            regs = [r.strip() for r in m.group(2).split(",")]
            n = 0
            for r in regs:
                lo_hi = re.match(r"[a-z]+(\d+)-[a-z]+(\d+)", r)
                n += int(lo_hi.group(2)) - int(lo_hi.group(1)) + 1 if lo_hi else 1
            width = 8 if m.group(1) == "vpush" and regs[0].startswith("d") else 4
            frames[cur] += n * width
        m = re.search(r"\tsub(?:\.w)?\s+sp, (?:sp, )?#(\d+)", line)
        if m:
            frames[cur] += int(m.group(1))
    return frames


def worst_stack(graph, frames, root: str, exclude: frozenset = frozenset(),
                fallback: dict | None = None) -> tuple[int, list]:
    """The deepest sum of frames on any call path from ``root``: -fstack-usage's where the
    function was compiled with it, else the ``fallback`` (read from the disassembly; listed)."""
    unknown: set[str] = set()
    fallback = fallback or {}

    def depth(f, path):
        if f in path or f in exclude:
            return 0
        if f not in frames:
            unknown.add(f)
        own = frames.get(f, fallback.get(f, 0))
        return own + max([depth(g, path | {f}) for g in graph.get(f, ())] or [0])

    return depth(root, frozenset()), sorted(unknown)


#: What each method's per-sample path does not use, so that the per-method figures count only its
#: own code (the image holds every method: rlgd_demod_step switches between them).
_PART_STEPS = {"kalman-iq": "rlgd_iqkf_step_dither", "kalman": "rlgd_kalman_step",
               "lms": "rlgd_lms_step", "rls": "rlgd_rls_step", "notch": "rlgd_notch_step",
               "integer-period": "rlgd_moving_average_step", "fir": None}
_USES = {"kalman-iq": {"rlgd_iqkf_step", "rlgd_iqkf_step_dither", "rlgd_iqkf_dither"},
         "kalman": {"rlgd_kalman_step", "rlgd_bandpass_step_increment", "fir"},
         "lms": {"rlgd_lms_step", "rlgd_bandpass_step_increment", "fir"},
         "rls": {"rlgd_rls_step", "rlgd_bandpass_step_increment", "fir"},
         "notch": {"rlgd_notch_step", "fir"}, "integer-period": {"rlgd_moving_average_step"},
         "fir": {"fir"}}
_ALL_PARTS = {"rlgd_iqkf_step", "rlgd_iqkf_step_dither", "rlgd_iqkf_dither", "rlgd_kalman_step",
              "rlgd_lms_step", "rlgd_rls_step", "rlgd_notch_step", "rlgd_moving_average_step",
              "rlgd_bandpass_step_increment", "rlgd_fir_step", "rlgd_fir_centre_minus_newest"}


def excluded_for(method: str) -> frozenset:
    uses = set(_USES[method])
    if "fir" in uses:
        uses |= {"rlgd_fir_step", "rlgd_fir_centre_minus_newest"}
    return frozenset(_ALL_PARTS - uses)


def analyse(elf: Path, build: Path, method: str, root: str = "sample_timer_isr") -> dict:
    """Per-sample code bytes, worst stack and double routines reached, for ``method``."""
    graph, sizes = call_graph(elf)
    ex = excluded_for(method)
    path = reachable(graph, root, ex)
    every = reachable(graph, root)  # every method's path: the float-only check covers it all
    stack, unknown = worst_stack(graph, stack_usage(build), root, ex,
                                 fallback=frames_from_disassembly(elf))
    return {"path_functions": sorted(path), "path_code_bytes": sum(sizes.get(f, 0) for f in path),
            "stack_bytes": stack, "stack_from_disassembly": unknown,
            "double_routines": sorted(f for f in every if DOUBLE_ROUTINE.match(f)),
            "indirect_calls": "<indirect>" in every}


def image_size(elf: Path) -> dict:
    out = subprocess.run(["arm-none-eabi-size", str(elf)], capture_output=True, text=True,
                         check=True).stdout.splitlines()[1].split()
    return {"text": int(out[0]), "data": int(out[1]), "bss": int(out[2])}


def instructions_per_sample(summary: dict) -> float:
    """Instructions in the interrupt per sample, all axes (SysTick ticks x calibration)."""
    per_tick = 200000.0 / summary["calibration_ticks_200000"]
    return summary["ticks"] * per_tick / summary["samples"]
