"""No drift and no loss of precision: an hour at 100 deg/s from a counter at 2^40, both builds."""

import numpy as np
import pytest

import rlgdemod
from rlgdemod.sim.simulator import simulate

pytestmark = pytest.mark.slow  # an hour of record in each build (.ci/run runs it)


@pytest.fixture(scope="module")
def hour_at_100_deg_s():
    # 14.4 M samples, 2.8e9 pulses travelled, on top of 2^40: 2 s to simulate.
    return simulate("high_rate", seconds=3600.0, seed=3, counter_start=2**40, counter_bits=64)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_an_hour_at_100_deg_s_from_2_pow_40_stays_within_a_pulse(hour_at_100_deg_s, precision):
    rec = hour_at_100_deg_s
    fs = rec.fs
    assert rec.counts[-1] - rec.counts[0] > 2.7e9
    out = rlgdemod.demodulate(rec.counts, fs=fs, precision=precision)
    d = out.delay
    settle = int(2 * fs)
    # The FIR path is exact: its output against the truth of 40 samples before, every sample.
    fir_err = out.fir[d:] - rec.truth[:-d]
    assert np.abs(fir_err[settle:]).max() < 1.0
    # The zero-latency output does not drift: its mean error over the last second is that of the
    # first, and its scatter at the end is its scatter at the start.
    err = out.zero_lag - rec.truth
    first, last = err[settle:settle + int(fs)], err[-int(fs):]
    assert abs(last.mean()) < 0.1 and abs(first.mean()) < 0.1
    first_min, last_min = err[settle:settle + int(60 * fs)], err[-int(60 * fs):]
    assert last_min.std() == pytest.approx(first_min.std(), rel=0.1)
    assert np.abs(err[settle:]).max() < 2.5  # the stripper's own noise, unchanged after an hour
