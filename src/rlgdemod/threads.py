"""BLAS on one thread for the package's small linear algebra.

kalman-iq's tuning solves 44 Riccati equations of a dozen states. OpenBLAS runs such small solves
on all its threads by default, and its threads spin against the demodulator's own: on this 2-core
machine (17 December 2026, 13:24 UTC, load 2) the 44 designs took 1.04 s of CPU with OpenBLAS's
default threads, 0.16 s with one. The ``rlgdemod`` command sets ``OPENBLAS_NUM_THREADS=1`` for its
process before NumPy loads (:mod:`rlgdemod.cli.main`); in a program of one's own NumPy's BLAS is
already loaded, and :func:`one_blas_thread` limits it for the tuning, through ``threadpoolctl``
(NumPy's and scipy's own recommendation for it) when that is installed, else not at all.
"""

from __future__ import annotations

import contextlib
import functools

__all__ = ["on_one_blas_thread", "one_blas_thread"]


def one_blas_thread():
    """A context in which BLAS runs on one thread (``threadpoolctl.threadpool_limits``), or a
    context that does nothing when ``threadpoolctl`` is not installed.

    >>> with one_blas_thread():
    ...     pass
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def on_one_blas_thread(fn):
    """``fn`` run inside :func:`one_blas_thread` (a decorator)."""

    @functools.wraps(fn)
    def run(*args, **kwargs):
        with one_blas_thread():
            return fn(*args, **kwargs)

    return run
