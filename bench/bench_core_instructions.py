"""Instructions per sample of the C core, per method, double and float: exact counts (callgrind).

    python bench/bench_core_instructions.py [--samples 100000] [--methods kalman-iq,fir] [--lfilter]
                                            [--breakdown]

Wall-clock timings on a shared machine are noisy; instruction counts are not. For each row of
bench/bench_pipeline.py's "C core alone" (the configuration rlgdemod.metrics.comparison times:
dither_hz 343 given, kalman-iq untuned, without the yardstick FIR a method does not need), the
core object is configured by Python, its bytes (the whole C object: no pointers inside) are written
to a file, and bench/core_driver.c runs the same shared library's block function over the record
under ``valgrind --tool=callgrind --toggle-collect=rlgd_*_process``: the instructions of the block
function and everything it calls, divided by the samples: the method's own block function
(rlgd_*_process) and, in the "guarded" columns, the read-error guard's block function in front of
it (rlgd_guard_*_process, what rlgdemod runs and bench_pipeline.py times), the guard's bytes from
the same Python object. The row ``kalman-iq/modes`` is the guarded core demodulate configures on a
record with a vibration line (GUARDED_IQ_MODES: tuning models it as a mode of the body, one more
tone that is angle), its own record, not the synthetic one; ``kalman-iq/3 modes`` the same on a
record of three lines (GUARDED_IQ_3MODES: three modes, the step's generic loops). ``--breakdown``
prints, for each guarded run, the instructions per sample of each C function (inclusive: with its
callees; callgrind_annotate), to see where they go.
``--lfilter`` also counts
scipy.signal.lfilter on the 81 taps (Python under valgrind: minutes), collected in
``_pyarray_correlate`` (lfilter with a = [1] is numpy.convolve), and np.convolve's share of it.

Instructions are not time (a vector instruction does 2 or 4 multiplies, a division or a cos costs
many cycles): this is the deterministic companion of bench_pipeline.py's same-run ratios.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from bench_common import synthetic_record
from bench_pipeline import guarded_iq_core

ROOT = Path(__file__).resolve().parent
#: the last row: kalman-iq's core as demodulate runs it (estimator + yardstick FIR + guard), whose
#: "alone" column is rlgd_iqpipe_process and "guarded" column rlgd_guard_iqpipe_process
GUARDED_IQ = "kalman-iq/pipeline"
#: the same, configured by demodulate on a record with a vibration line (noise_mild gyro, 30 pulses
#: at 150 Hz on fast tracking, seed 20: bench/field_sweep.py's hardest tone cell), where tuning
#: models the line as a mode of the body: the cost of a design with modes
GUARDED_IQ_MODES = "kalman-iq/modes"
#: the same on three lines (default gyro, 20 pulses at 40, 90 and 140 Hz on fast tracking, seed
#: 20): three modes beside the two harmonics, 5 tones, beyond the step's unrolled shapes
GUARDED_IQ_3MODES = "kalman-iq/3 modes"
#: row label -> (gyro of bench/field_sweep.py, tones Hz, pulses) of its vibration record
MODE_RECORDS = {GUARDED_IQ_MODES: ("noise_mild", [150.0], 30.0),
                GUARDED_IQ_3MODES: ("default", [40.0, 90.0, 140.0], 20.0)}
KINDS = {"Demod": ("demod", "rlgd_demod_process"), "IQPipeline": ("iqpipe", "rlgd_iqpipe_process"),
         "Pipeline": ("pipeline", "rlgd_pipeline_process")}


def callgrind(cmd: list[str], toggle: str, work: Path, breakdown: int = 0) -> int:
    """Instructions collected inside ``toggle``; with ``breakdown`` (the samples) also prints each
    function's inclusive instructions per sample."""
    out = work / "cg.out"
    # toggle*: also the function's clones (rlgd_*_process.avx2, RLGD_X86_CLONES in rlgd_types.h)
    r = subprocess.run(["valgrind", "--tool=callgrind", "--collect-atstart=no",
                        f"--toggle-collect={toggle}*", f"--callgrind-out-file={out}", *cmd],
                       capture_output=True, text=True, check=True)
    m = re.search(r"Collected : (\d+)", r.stderr)
    if not m:
        raise RuntimeError(r.stderr[-2000:])
    if breakdown:
        ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(out)],
                             capture_output=True, text=True, check=True).stdout
        for line in ann.splitlines():
            f = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+\S*:(rlgd_[\w.]+|[\w.]+)", line)
            if f and f.group(2).startswith(("rlgd_", "guarded", "iqpipe", "learn", "age_",
                                             "track", "refresh", "pipeline_", "demod_")):
                print(f"    {f.group(2):<34} {int(f.group(1).replace(',', '')) / breakdown:8.1f}")
    return int(m.group(1))


def driver(work: Path) -> Path:
    exe = work / "core_driver"
    cc = os.environ.get("CC", "cc")
    subprocess.run([cc, "-O2", "-std=c11", str(ROOT / "core_driver.c"), "-ldl", "-o", str(exe)],
                   check=True)
    return exe


def core_rows(labels, n: int, work: Path, exe: Path, breakdown: bool = False):
    import rlgdemod
    import rlgdemod.methods.registry as reg
    from rlgdemod.metrics import comparison as cmp

    fs = 4000.0
    counts, pickoff = synthetic_record(max(n, cmp.COST_SAMPLES))
    zfile, pfile = work / "counts.bin", work / "pickoff.bin"
    counts[:n].tofile(zfile)
    pickoff[:n].tofile(pfile)
    for label in labels:
        if label in MODE_RECORDS:
            yield label, modes_row(n, work, exe, breakdown, label)
            continue
        method, zero_lag, with_pickoff = cmp.parse_label(label.replace("/pipeline", ""))
        spec = reg.get(method)
        zl = spec.fir_combination_default if zero_lag is None else zero_lag
        pk = pickoff if with_pickoff else None
        per = {}
        for prec in ("double", "float"):
            used = rlgdemod.demodulate(counts[:cmp.COST_SAMPLES], fs=fs, method=method, fir_combination=zl,
                                       pickoff=None if pk is None else pk[:cmp.COST_SAMPLES],
                                       dither_hz=343.0, precision=prec).settings[0]
            core = (guarded_iq_core(used, fs, counts[:cmp.COST_SAMPLES]) if label == GUARDED_IQ
                    else cmp.cost_core(method, used, fs, pk, counts))
            per.update(count_core(core, prec, zfile, pfile if with_pickoff else None, n, work,
                                  exe, f"{label}, {prec}" if breakdown else None))
        yield label, per


def count_core(core, prec: str, zfile: Path, pfile: Path | None, n: int, work: Path, exe: Path,
               breakdown_label: str | None) -> dict:
    """Instructions per sample of ``core``'s block function over the ``n`` counts in ``zfile``
    (``{prec: ...}``) and, when it has a read-error guard, behind it (``{"guarded " + prec:
    ...}``); with ``breakdown_label``, the guarded run's functions printed under it."""
    from rlgdemod.core.binding import library

    obj = getattr(core, "_p", core)
    kind, fn = KINDS[type(obj).__name__]
    sfile, gfile = work / "state.bin", work / "guard.bin"
    sfile.write_bytes(obj._state.tobytes()[:obj.state_bytes()])
    cmd = [str(exe), library(prec)._name, kind, str(sfile), str(zfile),
           str(pfile) if pfile is not None else "-"]
    per = {prec: callgrind(cmd, fn, work) / n}
    if obj.guard is not None:
        g = obj.guard
        gfile.write_bytes(g._state.tobytes()[:g.state_bytes()])
        if breakdown_label:
            print(f"  {breakdown_label}, guarded: instructions per sample, inclusive")
        per["guarded " + prec] = callgrind(cmd + [str(gfile)], fn.replace("rlgd_", "rlgd_guard_"),
                                           work, n if breakdown_label else 0) / n
    return per


def vibration_core(n: int, prec: str, label: str = GUARDED_IQ_MODES):
    """The record of a row of MODE_RECORDS (``n`` samples) and the guarded kalman-iq core
    demodulate configures on it (reset), whose design has modes of the body."""
    import rlgdemod
    from field_sweep import GYROS, _tone
    from rlgdemod.sim import simulate

    gyro, tones, pulses = MODE_RECORDS[label]
    rec = simulate("static", seconds=n / 4000.0 + 1.0, seed=20, **GYROS[gyro],
                   **{**_tone(tones[0], pulses), "vibration_hz": tones})
    d = rlgdemod.Demodulator(fs=rec.fs, precision=prec)
    d.process(rec.counts[:20000])
    core = d._channels[0].core  # the configured method object (its IQPipeline in ._p)
    if len(core.design.body_tones_hz) != len(tones):
        raise RuntimeError(f"tuning modelled {len(core.design.body_tones_hz)} vibration modes on "
                           f"the record of {len(tones)} lines")
    core.reset()
    return rec.counts[:n], core


def modes_row(n: int, work: Path, exe: Path, breakdown: bool,
              label: str = GUARDED_IQ_MODES) -> dict:
    per = {}
    for prec in ("double", "float"):
        counts, core = vibration_core(n, prec, label)
        zfile = work / "vib.bin"
        counts.astype(np.int64).tofile(zfile)
        per.update(count_core(core, prec, zfile, None, n, work, exe,
                              f"{label}, {prec}" if breakdown else None))
    return per


LFILTER_SCRIPT = """
import numpy as np, scipy.signal as sig
from rlgdemod.design.filters import design_filters
x = np.random.default_rng(0).normal(size={n}); h = design_filters(4000.0).fir_taps
sig.lfilter(h, [1.0], x)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--methods", default=None, help="comma list of row labels (default: all)")
    ap.add_argument("--lfilter", action="store_true")
    ap.add_argument("--breakdown", action="store_true",
                    help="instructions per sample of each C function of the guarded runs")
    a = ap.parse_args()
    from rlgdemod.metrics import comparison as cmp

    labels = (a.methods.split(",") if a.methods else
              list(cmp.DEFAULT_ROWS) + ["lms/pickoff", "rls/pickoff", "kalman/pickoff", GUARDED_IQ,
                                         GUARDED_IQ_MODES, GUARDED_IQ_3MODES])
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        exe = driver(work)
        print(f"instructions per sample (callgrind, {a.samples} samples, the block function and "
              f"its callees)")
        print("(alone: the method's block function; guarded: behind the read-error guard, as "
              "rlgdemod runs it)")
        print(f"{'C core alone':<22} {'double':>10} {'float':>10} {'float/double':>13}"
              f" {'guarded dbl':>12} {'guarded flt':>12} {'float/double':>13}")
        for label, per in core_rows(labels, a.samples, work, exe, a.breakdown):
            gd, gf = per.get("guarded double", math.nan), per.get("guarded float", math.nan)
            print(f"{label:<22} {per['double']:>10.1f} {per['float']:>10.1f} "
                  f"{per['float'] / per['double']:>13.2f} {gd:>12.1f} {gf:>12.1f} {gf / gd:>13.2f}",
                  flush=True)
        if a.lfilter:
            script = work / "lfilter.py"
            script.write_text(LFILTER_SCRIPT.format(n=a.samples))
            ir = callgrind([sys.executable, str(script)], "_pyarray_correlate", work)
            print(f"{'scipy lfilter, 81 taps':<22} {ir / a.samples:>10.1f}")


if __name__ == "__main__":
    main()
