"""Shared test helpers: a small dithered-gyro generator that does not depend on rlgdemod.sim, and
synthetic demodulated outputs whose metrics are known."""

import numpy as np
import pytest

from rlgdemod.result import DemodResult


def dithered_record(seconds=1.0, fs=4000.0, dither_hz=343.0, dither_pulses=500.0, rate=0.0,
                    start=0, seed=0, amplitude_wander=0.0):
    """Counts (int64) and truth (float64 pulses) of a gyro turning at `rate` pulses/sample."""
    rng = np.random.default_rng(seed)
    n = int(round(seconds * fs))
    k = np.arange(n)
    truth = rate * k + 0.1 * np.cumsum(rng.standard_normal(n)) * 0.05
    amp = dither_pulses * (1 + amplitude_wander * np.sin(2 * np.pi * 0.7 * k / fs))
    dither = amp * np.sin(2 * np.pi * dither_hz * k / fs + rng.uniform(0, 2 * np.pi))
    counts = np.floor(truth + dither + rng.uniform()).astype(np.int64) + start
    return counts, truth + start


@pytest.fixture
def record():
    return dithered_record


# synthetic outputs with known metrics (tests/metrics, tests/cli)
FS = 4000.0
D = 40


def demod_result(zero_lag, fir=None, stripped=None, fs=FS, delay=D, settings=None,
                 method="kalman"):
    """A DemodResult of the given outputs (fir and stripped default to zero_lag), no gains."""
    zero_lag = np.asarray(zero_lag, dtype=float)
    return DemodResult(zero_lag=zero_lag, fir=zero_lag.copy() if fir is None else fir,
                       stripped=zero_lag.copy() if stripped is None else stripped,
                       gains=np.zeros((*zero_lag.shape, 2)), fs=fs, delay=delay,
                       method=method, settings=settings or [])


def motion(t):
    """A ramp plus a slow sine, pulses: not periodic, so the lag is unambiguous."""
    return 800.0 * t + 300.0 * np.sin(2 * np.pi * 1.3 * t)


def delayed(x, d):
    """``x`` late by ``d`` samples (the first ``d`` samples hold x[0])."""
    return np.concatenate([np.full(d, x[0]), x[:-d]]) if d else x.copy()


def dither_case(f_d=343.3, a_raw=480.0, a_err=0.9, seconds=4.0):
    """Times, truth, counts (dither of ``a_raw`` at ``f_d``) and a zero-lag output leaving ``a_err``
    of it, pulses: a record whose residual dither is known."""
    t = np.arange(int(seconds * FS)) / FS
    truth = motion(t)
    rng = np.random.default_rng(3)
    counts = truth + a_raw * np.sin(2 * np.pi * f_d * t + 0.3) + rng.normal(0.0, 0.3, t.size)
    zl = truth + a_err * np.sin(2 * np.pi * f_d * t + 1.1) + rng.normal(0.0, 0.05, t.size)
    return t, truth, counts, zl
