"""Tests of rlgdemod.metrics.kernels' one-pass forms: each gives, to the bit, what the kernel it
fuses gives signal by signal (arrays in memory and records read a block at a time alike)."""

from __future__ import annotations

import numpy as np
import pytest

from rlgdemod.metrics import kernels
from rlgdemod.metrics.kernels import (Blocks, SpreadPeak, block_difference, oadev, spread_and_peak,
                                      spreads_and_peaks)


def _as_blocks(a: np.ndarray) -> Blocks:
    return Blocks(a.size, lambda i, j: a[i:j].copy())


@pytest.fixture(scope="module")
def record():
    rng = np.random.default_rng(21)
    n = 100_003  # not a multiple of any block
    ref = np.cumsum(rng.normal(0.3, 1.0, n)) + 1e6
    return ref, {"a": ref + rng.normal(0.0, 0.5, n), "b": ref[::-1].copy() + 2.0,
                 "c": ref + np.sin(np.arange(n) / 30.0)}


@pytest.mark.parametrize("stat", ["std", "rms"])
@pytest.mark.parametrize("stored", [False, True])
def test_spreads_and_peaks_are_spread_and_peak_of_each_difference(record, stat, stored):
    ref, signals = record
    wrap = _as_blocks if stored else (lambda a: a)
    got = spreads_and_peaks({k: wrap(x[5:]) for k, x in signals.items()}, wrap(ref[5:]), stat)
    for name, x in signals.items():
        assert got[name] == spread_and_peak(block_difference(x[5:], ref[5:]), stat)


def test_spread_peak_fed_in_spans_is_spread_and_peak(record):
    ref, signals = record
    e = signals["a"] - ref
    acc = SpreadPeak("std")
    for i in range(0, e.size, 3 * 8192):
        acc.add(e[i:i + 3 * 8192])
    assert acc.result() == spread_and_peak(e, "std")
    assert np.isnan(SpreadPeak("rms").result()[0])


def test_oadev_of_a_strided_column_is_that_of_its_copy(monkeypatch):
    """The C kernel reads plain addresses: a column of a 2-D record (a strided view) and a
    record read a block at a time give the sums of the same numbers laid out contiguously."""
    monkeypatch.setattr(kernels, "_OADEV_BLOCK_SAMPLES", 64)
    monkeypatch.setattr(kernels, "_OADEV_CHUNK_BLOCKS", 4)
    two = np.cumsum(np.random.default_rng(9).normal(0.0, 1.0, (3001, 2)), axis=0) + 1e6
    ms = [1, 2, 5, 64, 127, 128, 700, 1500]
    for j in range(2):
        _, strided = oadev(two[:, j], 100.0, m=ms)
        _, copied = oadev(np.ascontiguousarray(two[:, j]), 100.0, m=ms)
        np.testing.assert_array_equal(strided, copied)
        for m, s in zip(ms, strided):
            x = two[:, j]
            d = (x[2 * m:] - x[m:-m]) - (x[m:-m] - x[:-2 * m])
            assert s == pytest.approx(np.sqrt(np.sum(d * d) / (2 * (m / 100.0) ** 2 * d.size))
                                      * 0.466, rel=1e-12)


def test_oadev_of_the_large_m_is_the_plain_sum(monkeypatch):
    """Averaging factors beyond a chunk (each shifted chunk read once for two octaves) give the
    plain overlapping Allan sums, on an array and on a record read a block at a time."""
    monkeypatch.setattr(kernels, "_OADEV_BLOCK_SAMPLES", 64)
    monkeypatch.setattr(kernels, "_OADEV_CHUNK_BLOCKS", 4)  # chunks of 256 samples
    angle = np.cumsum(np.random.default_rng(8).normal(0.0, 1.0, 5000)) + 1e5
    ms = [1, 3, 100, 128, 256, 300, 512, 1024, 2048]  # 128 and up: larger than half a chunk
    fs = 100.0
    _, sig = oadev(angle, fs, pulse_arcsec=1.0, m=ms)
    _, sig_stored = oadev(_as_blocks(angle), fs, pulse_arcsec=1.0, m=ms)
    np.testing.assert_array_equal(sig, sig_stored)
    for m, s in zip(ms, sig):
        d = (angle[2 * m:] - angle[m:-m]) - (angle[m:-m] - angle[:-2 * m])
        tau = m / fs
        assert s == pytest.approx(np.sqrt(np.sum(d * d) / (2 * tau * tau * d.size)), rel=1e-12)
