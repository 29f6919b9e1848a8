"""The soak test (bench/soak.py) at a reduced length: every method's streaming Demodulator, one and
three gyros, fed a simulated record in chunks, with flat memory, no drift beyond 1 pulse and no
non-finite output. The full 24 h is `python bench/soak.py --hours 24` (tens of minutes)."""

import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parent.parent / "bench"


def test_soak_reduced_length_is_flat_and_finite(tmp_path):
    report = tmp_path / "soak.json"
    proc = subprocess.run([sys.executable, str(BENCH / "soak.py"), "--hours", "0.012", "--chunk",
                           "16384", "--window-s", "8", "--progress", "1e9", "--json", str(report)],
                          capture_output=True, text=True, timeout=600)
    print(proc.stdout)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "PASS" in proc.stdout
    import json

    figures = json.loads(report.read_text())
    rows = {(r["method"], r["gyros"]) for r in figures["rows"]}
    for m in ("kalman-iq", "kalman-paper", "fir", "integer-period", "lms", "rls", "notch",
              "lms+zl", "rls+zl", "notch+zl"):
        assert (m, 1) in rows and (m, 3) in rows, rows
    assert all(r["windows"] for r in figures["rows"])   # drift was measured, not skipped
    assert all(r["nonfinite"] == 0 and max(r["drift_pulses"]) < 1.0 for r in figures["rows"])
    assert len(figures["rss_samples"]) >= 10 and figures["rss_growth"] < 0.05
