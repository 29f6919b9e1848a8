"""The command's process: BLAS on one thread and glibc's allocator set for arrays of megabytes,
before the command's work (and for the processes it starts: the drawing processes, local Dask
workers), unless the user set them.

Both were measured on the ``rlgdemod`` command on this 2-core machine:

* **BLAS** serves the command only in small solves (kalman-iq tuning's 44 Riccati equations, the
  spectra's detrending), where OpenBLAS's threads spin against the command's own two (the C core,
  the metric passes): 44 designs took 1.04 s of CPU with OpenBLAS's default threads, 0.16 s with
  one (17 December 2026, 13:24 UTC, load 2); ``rlgdemod report`` on 2 h, 34.1 -> 29.9 s of user
  CPU. The variables must be set before NumPy loads its BLAS: at this module's import, which
  :mod:`rlgdemod.cli.main` does first.
* **The allocator.** glibc's mmap threshold starts at 128 kB: the blocks a metric pass reads and
  makes (512 kB: 2^16 samples) are each a fresh mapping, faulted in page by page and unmapped
  when freed (the threshold rises only as large blocks are freed, and falls back with every
  trim). Arrays up to 32 MB now come from the heap, and up to 64 MB of free heap is kept:
  ``rlgdemod report`` on 2 h, user + sys CPU 27.0-27.2 s -> 23.4-25.2 s (three runs each, in
  turn, 14:05 UTC, load 4), peak RSS the same (340 MB). The variables reach the processes the
  command starts; this process, started already, gets the same settings through ``mallopt``.
"""

from __future__ import annotations

import ctypes
import os
import sys

__all__ = ["ONE_THREAD_BLAS", "MALLOC_ENVIRON", "prepare"]

#: Set to 1 unless set: the BLAS thread counts of OpenBLAS, OpenMP and MKL.
ONE_THREAD_BLAS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

#: glibc's allocator, unless set: arrays up to 32 MB (glibc's largest mmap threshold) from the
#: heap, and up to 64 MB of free heap kept for the next block (docs/scaling.md: the same for the
#: Dask workers, where Dask's own MALLOC_TRIM_THRESHOLD_=65536 made it worse).
MALLOC_ENVIRON = {"MALLOC_MMAP_THRESHOLD_": str(32 << 20),
                  "MALLOC_TRIM_THRESHOLD_": str(64 << 20)}

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h

for _var in ONE_THREAD_BLAS:
    os.environ.setdefault(_var, "1")


def prepare() -> None:
    """The allocator's settings for this process (``mallopt``, on glibc) and, through the
    environment, for the processes it starts; a variable the user set is left as it is (and, read
    by glibc at this process's start, already applies here)."""
    unset = {k: v for k, v in MALLOC_ENVIRON.items() if k not in os.environ}
    os.environ.update(unset)
    if not unset or not sys.platform.startswith("linux"):
        return
    try:
        mallopt = ctypes.CDLL("libc.so.6").mallopt
    except (OSError, AttributeError):  # not glibc (musl, ...): its own allocator, as it is
        return
    if "MALLOC_MMAP_THRESHOLD_" in unset:
        mallopt(_M_MMAP_THRESHOLD, int(MALLOC_ENVIRON["MALLOC_MMAP_THRESHOLD_"]))
    if "MALLOC_TRIM_THRESHOLD_" in unset:
        mallopt(_M_TRIM_THRESHOLD, int(MALLOC_ENVIRON["MALLOC_TRIM_THRESHOLD_"]))
