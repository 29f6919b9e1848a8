"""Independent passes over a record run on two threads: the report's wall time on two cores.

The metrics' passes (the error statistics, the lag search, the spectra, each signal's Allan
deviation) and the figures' (envelopes, the phasor's phase) each read the record a block at a time
and spend their time in numpy's FFTs, dot products and array loops and in the reads of a record on
disk, which release the GIL: two of them on two threads use two cores. At most :data:`THREADS`
passes run at once, each holding its own block or two, so memory stays bounded; each pass is the
same code on its own data, so the numbers do not depend on how many threads ran them.

Examples
--------
>>> with Passes(2) as passes:
...     squares = [passes.submit(pow, k, 2) for k in range(4)]
...     [s.result() for s in squares]
[0, 1, 4, 9]
"""

from __future__ import annotations

import os
from concurrent.futures import Future, ThreadPoolExecutor

from rlgdemod.errors import InputError

__all__ = ["Passes", "THREADS", "THREADS_ENVIRON", "thread_count"]

#: The environment variable that gives the thread count when :data:`THREADS` is None: the workers
#: of the clusters rlgdemod starts get ``1`` (``cli.cluster``), since there the cores are the
#: workers' and two threads per worker would only hand the GIL back and forth.
THREADS_ENVIRON = "RLGDEMOD_METRIC_THREADS"

#: Passes run at once; None (the default): :data:`THREADS_ENVIRON`, else 2 (the machine's two
#: cores); 1 runs them one after the other on the calling thread.
THREADS: int | None = None


def thread_count() -> int:
    """The passes that run at once: :data:`THREADS`, else :data:`THREADS_ENVIRON`, else 2. Read
    when a :class:`Passes` is made (not at import: a bad value is then an error of the run that
    uses it, one line from the command, not a failed ``import rlgdemod``)."""
    if THREADS is not None:
        return int(THREADS)
    text = os.environ.get(THREADS_ENVIRON, "").strip()
    if not text:
        return 2
    try:
        threads = int(text)
    except ValueError:
        threads = 0
    if threads < 1:
        raise InputError(f"environment variable {THREADS_ENVIRON}={text!r}: expected a whole "
                         "number of threads, 1 or more")
    return threads


class Passes:
    """Passes run on up to ``threads`` threads (default :func:`thread_count`): ``submit(fn,
    *args)`` gives a handle whose ``result()`` is ``fn(*args)`` or raises what it raised. With one
    thread ``fn`` runs at once, on the calling thread. Leaving the ``with`` block waits for every
    pass (on an error, for those running only)."""

    def __init__(self, threads: int | None = None):
        threads = thread_count() if threads is None else int(threads)
        self._pool = ThreadPoolExecutor(threads) if threads > 1 else None

    def __enter__(self) -> Passes:
        return self

    def __exit__(self, kind, *exc) -> None:
        if self._pool is not None:  # on an error, what has not started is not started
            self._pool.shutdown(wait=True, cancel_futures=kind is not None)

    def submit(self, fn, *args, **kwargs) -> Future:
        if self._pool is not None:
            return self._pool.submit(fn, *args, **kwargs)
        done: Future = Future()
        try:
            done.set_result(fn(*args, **kwargs))
        except Exception as exc:  # raised where result() is asked for, as from a thread
            done.set_exception(exc)
        return done
