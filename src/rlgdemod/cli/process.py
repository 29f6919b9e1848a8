"""The command's process: BLAS on one thread, before the command's work (and for the processes it
starts: the drawing processes, local Dask workers), unless the user set it.

BLAS serves the command only in small solves (kalman-iq tuning's 44 Riccati equations, the
spectra's detrending), where OpenBLAS's threads spin against the command's own two (the C core,
the metric passes). Measured on this 2-core machine, 44 designs (``design_iqkf`` over the tuning's
candidates, a fresh process): on a quiet machine (17 December 2026, 14:40 UTC) 0.35-0.48 s of wall
clock and 0.54-0.76 s of CPU with OpenBLAS's default threads, 0.26 s of both with one; at load 2
(13:24 UTC) 1.04 s against 0.16 s. The variables must be set before NumPy loads its BLAS: at this
module's import, which :mod:`rlgdemod.cli.main` does first.
"""

from __future__ import annotations

import os

__all__ = ["ONE_THREAD_BLAS"]

#: Set to 1 unless set: the BLAS thread counts of OpenBLAS, OpenMP and MKL.
ONE_THREAD_BLAS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

for _var in ONE_THREAD_BLAS:
    os.environ.setdefault(_var, "1")
