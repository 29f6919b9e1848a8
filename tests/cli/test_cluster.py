"""rlgdemod.cli.cluster: the Dask engine of the command line (the rest is in tests/test_dask.py
and tests/cli/test_batch.py, which run it)."""

import sys

import pytest

from rlgdemod.cli import cluster


def test_warm_up_imports_what_the_tasks_need_and_says_how_long():
    seconds = cluster.warm_up()
    assert seconds >= 0.0
    for name in cluster.WARM_MODULES:
        assert name in sys.modules, name
    assert cluster.warm_up() < 1.0  # warm already: nothing left to import


def test_a_cluster_started_by_the_command_line_is_warm_when_it_is_handed_over():
    pytest.importorskip("distributed", reason="dask[distributed] is not installed")
    with cluster.dask_client(1, None) as client:
        (seconds,) = client.run(cluster.warm_up).values()
        assert seconds < 1.0  # dask_client ran warm_up on it already


def test_a_cluster_started_by_the_command_line_keeps_its_arrays_on_the_heap(monkeypatch):
    """The workers get WORKER_MALLOC_ENVIRON, not Dask's MALLOC_TRIM_THRESHOLD_=65536 (which
    fixes glibc's mmap threshold at 128 kB: every array a fresh mapping, faulted in page by page),
    and run without the statistical profiler."""
    pytest.importorskip("distributed", reason="dask[distributed] is not installed")
    for name in cluster.WORKER_ENVIRON:  # another cluster of this process may have set it
        monkeypatch.setenv(name, "unset")  # (Dask's nanny leaves its values in os.environ);
        monkeypatch.delenv(name)  # restored, or removed, after the test

    def seen():
        import os

        import dask

        from rlgdemod.metrics import passes

        return ({k: os.environ.get(k) for k in cluster.WORKER_ENVIRON},
                dask.config.get("distributed.worker.profile.enabled"), passes.thread_count())

    with cluster.dask_client(1, None) as client:
        ((environ, profiling, threads),) = client.run(seen).values()
    assert environ == cluster.WORKER_ENVIRON
    assert profiling is False
    assert threads == 1  # the metrics' passes: one thread a worker, the cores are the workers'
