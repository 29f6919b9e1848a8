"""Tests of rlgdemod.metrics.passes: passes on threads give what they give run one by one."""

from __future__ import annotations

import threading

import pytest

from rlgdemod.errors import InputError
from rlgdemod.metrics import passes as passes_module
from rlgdemod.metrics.passes import Passes


@pytest.mark.parametrize("threads", [1, 2])
def test_results_in_order_and_errors_where_asked_for(threads):
    def fails():
        raise InputError("bad pass")

    with Passes(threads) as passes:
        squares = [passes.submit(pow, k, 2) for k in range(20)]
        bad = passes.submit(fails)
        named = passes.submit(dict, a=1)
    assert [s.result() for s in squares] == [k * k for k in range(20)]
    assert named.result() == {"a": 1}
    with pytest.raises(InputError, match="bad pass"):
        bad.result()


def test_one_thread_runs_on_the_caller_and_two_do_not():
    with Passes(1) as passes:
        assert passes.submit(threading.get_ident).result() == threading.get_ident()
    with Passes(2) as passes:
        idents = {passes.submit(threading.get_ident).result() for _ in range(4)}
    assert threading.get_ident() not in idents and len(idents) <= 2


def test_the_thread_count_comes_from_the_environment_and_a_bad_one_is_named(monkeypatch):
    passes = passes_module
    monkeypatch.setattr(passes, "THREADS", None)
    monkeypatch.delenv(passes.THREADS_ENVIRON, raising=False)
    assert passes.thread_count() == 2
    monkeypatch.setenv(passes.THREADS_ENVIRON, " 1 ")
    assert passes.thread_count() == 1
    monkeypatch.setattr(passes, "THREADS", 3)  # set in code, it wins
    assert passes.thread_count() == 3
    monkeypatch.setattr(passes, "THREADS", None)
    for bad in ("0", "-2", "two", "1.5"):
        monkeypatch.setenv(passes.THREADS_ENVIRON, bad)
        with pytest.raises(InputError, match=f"{passes.THREADS_ENVIRON}='{bad}'"):
            passes.thread_count()
