"""The benchmark and prototype scripts in bench/ still run against the package (they are not imported
by anything else, so an API change would otherwise break them unnoticed). Tiny sizes: this checks
that they run and print their rows, not their figures (timing is never tested)."""

import re
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # the bench scripts, up to 30 s each (.ci/run runs them)

BENCH = Path(__file__).resolve().parent.parent / "bench"


def _run(script: str, *args: str) -> str:
    proc = subprocess.run([sys.executable, str(BENCH / script), *args], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_bench_pipeline_prints_every_row():
    out = _run("bench_pipeline.py", "--seconds", "1", "--repeat", "1", "--reference-samples", "500")
    for row in ("C pipeline, double", "kalman-iq default", "scipy.signal.lfilter",
                "NumPy reference", "C core alone: kalman-iq, double", "C core alone: kalman-iq, float",
                "C core alone: rls/pickoff, float"):
        assert row in out, out
    lockstep = out[out.index("in lockstep"):]  # the last table: one row per method, ratios
    assert re.search(r"kalman-iq, guarded pipeline( +\d+\.\d+){6}", lockstep), out


@pytest.mark.parametrize("method", ["kalman-iq", "lms"])
def test_bench_stream_prints_its_rows(method):
    out = _run("bench_stream.py", "--calls", "200", "--repeats", "1", "--method", method)
    for row in ("load average", "Demodulator.process(chunk) ", "process(chunk, out=res)",
                "the bound block call alone", "C core alone, same samples"):
        assert row in out, out
    assert out.count("median/C") == 1, out


def test_guard_precision_prints_a_row_per_record(tmp_path):
    # two records and a cell of the field sweep; the column "same" says whether the float build's
    # guard decided as the double one (the samples held, the counts)
    out = _run("guard_precision.py", "--only", "read_errors s1", "slip +3 static s1",
               "--save", str(tmp_path / "a.npz"))
    rows = [line for line in out.splitlines() if line.startswith(("read_errors s1", "slip +3"))]
    assert len(rows) == 2 and all(line.split()[-1] == "yes" for line in rows), out
    field = _run("guard_precision.py", "--field-seeds", "20", "--gyros", "default", "--only",
                 "read_errors 100 pulses default s20")
    assert field.splitlines()[-1].startswith("read_errors 100 pulses default s20"), field
    # against its own saved outputs (the same build): the double ones the same bits
    again = _run("guard_precision.py", "--only", "read_errors s1", "--compare",
                 str(tmp_path / "a.npz"))
    row = next(line for line in again.splitlines() if line.startswith("read_errors s1"))
    assert row.split()[-3:] == ["yes", "same", "0.00e+00"], again


def test_accuracy_table_runs_a_scenario():
    out = _run("accuracy_table.py", "--seconds", "2.5", "--skip", "1", "--only", "radar_scan")
    rows = [line for line in out.splitlines() if line.startswith("radar_scan")]
    assert len(rows) == 3, out        # the plain scan and the two with noise injection
    assert all(line.count(" / ") == 3 for line in rows), out


def test_field_sweep_prints_a_row_per_cell():
    out = _run("field_sweep.py", "--quick", "--only", "read_errors", "--gyros", "default")
    rows = [line for line in out.splitlines() if line.startswith("read_errors")]
    assert len(rows) == 2 and all(re.search(r" (pass|FAIL)", line) for line in rows), out
    assert "2 cells x 1 seeds" in out, out


def test_field_sweep_runs_its_variants():
    out = _run("field_sweep.py", "--variants", "--only", "drops", "--seeds", "20")
    rows = [line for line in out.splitlines() if line.startswith("drops")]
    assert len(rows) == 3 and all(" default " in r for r in rows), out
    assert "3 cells x 1 seeds" in out, out


def test_forgetting_prints_a_row_per_method():
    # the table of docs/scaling.md, a part: kalman-iq with and without tracking and the FIR,
    # whose window forgets exactly (0 difference once the warm-up covers it)
    out = _run("forgetting.py", "--seconds", "10.5", "--overlaps", "100", "1000", "--methods",
               "kalman-iq", "fir")
    rows = {line.split("  ")[0].strip(): line for line in out.splitlines()[1:]}
    assert set(rows) == {"kalman-iq", "kalman-iq (no tracking)", "fir"}, out
    assert "1000: 0.0e+00 / 0e+00" in rows["fir"], out


def test_field_sweep_runs_the_named_scenarios():
    out = _run("field_sweep.py", "--scenarios", "--only", "read_errors", "slips", "--seeds", "5")
    read_errors = re.search(r"^read_errors +default +read_errors .* 1/1 ", out, re.M)
    slips = re.search(r"^slips +default +slips +(\d+\.\d+) +(\d+\.\d+) ", out, re.M)
    assert read_errors and slips, out
    # the slips' first 5 ms are left out (the slip's own sample is off by the slip, up to 100
    # pulses, by design): what is left is the turntable's own error, about a pulse at most
    assert float(slips.group(2)) < 2.0, out
    assert "2 cells x 1 seeds" in out, out


def test_field_sweep_refuses_variants_with_scenarios():
    proc = subprocess.run([sys.executable, str(BENCH / "field_sweep.py"), "--variants",
                           "--scenarios"], capture_output=True, text=True)
    assert proc.returncode == 2 and "give one" in proc.stderr, proc.stderr


@pytest.mark.parametrize("script, args", [
    ("ls_window_prototype.py", ("--quick", "--seconds", "2.5", "--skip", "1")),
    ("imm_prototype.py", ("--seconds", "1.2", "--skip", "0.6")),
])
def test_prototypes_run(script, args):
    out = _run(script, *args)
    rows = [line for line in out.splitlines() if line.startswith("radar_scan")]
    assert rows and all(re.search(r"\d\.\d+ ?/ ?\d+\.\d+", line) for line in rows), out


def test_drive_jump_prototype_prints_its_variants():
    # the finding it records (docs 8.5): with the drive's jumps known and the resonator's decay
    # modelled, the stiff dither model beats the same filter without them by far on band
    # vibration under drive noise (measured 0.342 against 1.839 RMS on this record)
    out = _run("drive_jump_prototype.py", "--seeds", "20", "--seconds", "2.5", "--gyros",
               "noise_mild")
    rows = [line for line in out.splitlines() if line.startswith("band")]
    assert len(rows) == 1, out
    rms = [float(v) for v in re.findall(r"(\d+\.\d+) / ", rows[0])]
    assert len(rms) == 6, out  # tuned, kf, kf+decay, kf+jumps, kf+decay+jumps, kf+decay+glr
    assert rms[4] < 0.5 * rms[1] and rms[4] < rms[3], out


def test_bench_report_prints_its_rows():
    pytest.importorskip("matplotlib")
    out = _run("bench_report.py", "--seconds", "2")
    for row in ("demodulate (baseline)", "evaluate (the metrics alone)", "write_report"):
        assert row in out, out


def test_bench_scale_prints_its_ratios():
    pytest.importorskip("distributed", reason="dask[distributed] is not installed: bench_scale.py "
                        "needs it")
    out = _run("bench_scale.py", "--fleet-files", "2", "--fleet-seconds", "3", "--long-seconds",
               "12", "--tasks", "10", "--segment-samples", "16000", "--prime-mb", "8",
               "--repeat", "1")
    for row in ("1 worker:", "2 workers:", "serial stream:", "per-task overhead", "load average"):
        assert row in out, out
    assert out.count("ratio ") == 3, out


def test_worker_memory_prints_a_row_per_record():
    pytest.importorskip("distributed", reason="dask[distributed] is not installed: "
                        "worker_memory.py needs it")
    out = _run("worker_memory.py", "--minutes", "0.2", "0.4", "--segment-samples", "16384")
    rows = re.findall(r"record ([\d.]+) min: .* worker peak (\d+) MB", out)
    assert [r[0] for r in rows] == ["0.2", "0.4"], out


def test_bench_report_memory_prints_a_row_per_length():
    pytest.importorskip("matplotlib")
    out = _run("bench_report_memory.py", "--minutes", "0.05,0.1")
    rows = [line for line in out.splitlines() if re.match(r"\s+0\.(05|1) ", line)]
    assert len(rows) == 2 and "bytes per sample" in out, out


def test_scale_parts_prints_each_part():
    pytest.importorskip("distributed", reason="dask[distributed] is not installed: scale_parts.py "
                        "needs it")
    out = _run("scale_parts.py", "--long-seconds", "12", "--segment-samples", "16000",
               "--prime-mb", "8")
    for row in ("serial stream:", "2 workers:", "tasks: demodulation", "writes", "outside their "
                "tasks", "load average"):
        assert row in out, out
    assert out.count("ratio ") == 2, out


def test_fleet_parts_prints_every_task_and_the_summary():
    pytest.importorskip("distributed", reason="dask[distributed] is not installed: fleet_parts.py "
                        "needs it")
    out = _run("fleet_parts.py", "--fleet-files", "2", "--fleet-seconds", "5", "--prime-mb", "8")
    assert out.count("   rec00") == 4, out  # 2 files, on 1 worker then on 2
    for row in ("1 worker(s):", "2 worker(s):", "minor faults", "the summary: draw_figures",
                "load average"):
        assert row in out, out


def test_fleet_pair_prints_one_against_two():
    out = _run("fleet_pair.py", "--files", "2", "--seconds", "5", "--repeats", "1",
               "--prime-mb", "8")
    assert re.search(r"one process, 2 files: CPU [\d.]+ s .* two at once, 1 each: CPU [\d.]+ s .* "
                     r"times the CPU", out), out


def test_page_cache_writes_prints_both_comparisons():
    out = _run("page_cache_writes.py", "--mb", "48", "--rounds", "1", "--free-seconds", "0",
               "--prime-mb", "8")
    assert "free memory: after 0 s free, sys" in out and "two into different files" in out, out


def test_slip_table_prints_a_row_per_seed():
    out = _run("slip_table.py", "--seeds", "1", "--slips", "3")
    rows = [line.split() for line in out.splitlines() if line.strip().startswith("1 ")]
    assert len(rows) == 1 and rows[0][3] in ("(found)", "(held)", "(through)"), out


def test_vibration_modes_prototype_runs():
    out = _run("vibration_modes_prototype.py", "--seconds", "2", "--seeds", "20", "--gyros", "mild",
               "--records", "150 Hz", "--what", "oracle", "select")
    rows = [line for line in out.splitlines() if line.startswith("mild")]
    assert rows and all(re.search(r"\d\.\d+ ?/ ?\d+\.\d+", line) for line in rows), out


def test_logger_gaps_prints_a_row_per_motion_and_gaps():
    out = _run("logger_gaps.py", "--seeds", "1", "--seconds", "3", "--motions", "rest",
               "--gaps", "0", "1")
    rows = [line for line in out.splitlines() if line.startswith("rest")]
    assert len(rows) == 2 and "200     1-3" in rows[1], out


def test_bench_default_cost_prints_both_trees_and_their_ratio():
    # the baseline here is this checkout with its own core (no worktree to build): the script's
    # rows and its ratio line, not their figures
    from rlgdemod.core.library import library
    core = Path(library("double")._name).parent
    out = _run("bench_default_cost.py", "--baseline-tree", str(BENCH.parent), "--baseline-core",
               str(core), "--seconds", "6", "--rounds", "1", "--repeat", "1")
    assert re.search(r"^ +1  this tree( +[\d.]+){4} +[\d,]+$", out, re.M), out
    assert re.search(r"^ +1  baseline .*( +[\d.]+){4} +[\d,]+$", out, re.M), out
    assert re.search(r"wall \d+\.\d\dx, CPU \d+\.\d\dx", out), out


def test_body_imm_table_compares_each_row_with_its_baseline():
    # the checkout as its own baseline: each row's baseline figures are today's (the baseline's
    # run in its own process on the same counts), and the summary counts the IMM's worse figures
    from rlgdemod.core.library import library
    core = Path(library("double")._name).parent
    out = _run("body_imm_prototype.py", "--table", "--only", "radar_scan", "--seeds", "1",
               "--baseline-tree", str(BENCH.parent), "--baseline-core", str(core))
    rows = re.findall(r"^radar_scan.* baseline (\S+ / \S+)  today (\S+ / \S+)  imm \S+ / \S+$",
                      out, re.M)
    assert len(rows) == 3 and all(base == today for base, today in rows), out
    assert re.search(r"(\d+) of 6 figures more than 5 % worse than the baseline's", out), out


def test_accuracy_vs_baseline_finds_nothing_worse_against_itself():
    # the checkout as its own baseline: the same table, so no figure is worse and every row is
    # compared (the listing of worse figures and of rows left out are what a real baseline shows)
    from rlgdemod.core.library import library
    core = Path(library("double")._name).parent
    out = _run("accuracy_vs_baseline.py", "--baseline-tree", str(BENCH.parent), "--baseline-core",
               str(core), "--seeds", "1")
    m = re.search(r"(\d+) figures of the rows both have; (\d+) more than 5% worse", out)
    assert m and int(m.group(1)) > 100 and int(m.group(2)) == 0, out
    assert "not compared" not in out, out
