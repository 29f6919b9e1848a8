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
