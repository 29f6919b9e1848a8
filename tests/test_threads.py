"""The command's process (rlgdemod.cli.process): BLAS on one thread unless the user said otherwise;
the tuning limits BLAS where threadpoolctl is installed (rlgdemod.threads). Checked in fresh
interpreters, whose environment is the question."""

import os
import subprocess
import sys

import pytest

PROBE = ("import os\nfrom rlgdemod.cli.main import main\nfrom rlgdemod.cli.process import "
         "ONE_THREAD_BLAS\nprint(','.join(os.environ.get(v, '-') for v in ONE_THREAD_BLAS))")


def _blas_environment(**set_here) -> str:
    return _probe(PROBE, **set_here)


def _probe(code: str, **set_here) -> str:
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**env, **set_here})
    return out.stdout.strip().splitlines()[-1]


def test_the_command_runs_blas_on_one_thread_unless_told_otherwise():
    assert _blas_environment() == "1,1,1"
    assert _blas_environment(OPENBLAS_NUM_THREADS="4") == "4,1,1"


def test_one_blas_thread_limits_openblas_where_threadpoolctl_is_installed():
    threadpoolctl = pytest.importorskip("threadpoolctl", reason="threadpoolctl not installed")
    import numpy  # noqa: F401  (its BLAS loaded)

    from rlgdemod.threads import one_blas_thread

    blas = [p for p in threadpoolctl.threadpool_info() if p["user_api"] == "blas"]
    if not blas:
        pytest.skip("no BLAS that threadpoolctl can see")
    with one_blas_thread():
        inside = [p["num_threads"] for p in threadpoolctl.threadpool_info()
                  if p["user_api"] == "blas"]
    assert inside and all(n == 1 for n in inside)

