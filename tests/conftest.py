"""Shared test helpers: a small dithered-gyro generator that does not depend on rlgdemod.sim.simulator."""

import numpy as np
import pytest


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
