"""Tests of rlgdemod.metrics.spectra: several spectra in one pass are each the spectrum alone."""

from __future__ import annotations

import numpy as np
import pytest

from rlgdemod.metrics.kernels import Blocks, block_difference
from rlgdemod.metrics.spectra import amplitude_spectra, amplitude_spectrum


@pytest.mark.parametrize("stored", [False, True])
def test_spectra_in_one_pass_are_each_spectrum_of_the_difference(stored):
    rng = np.random.default_rng(4)
    n, fs = 4000 * 37 + 123, 4000.0  # more segments than a batch, and a remainder
    k = np.arange(n)
    ref = 0.4 * k + 300.0 * np.sin(2 * np.pi * 0.5 * k / fs)
    signals = {"raw": ref + 480.0 * np.sin(2 * np.pi * 343.3 * k / fs),
               "zero_lag": ref + rng.normal(0.0, 0.3, n), "stripped": ref + 0.25}
    wrap = (lambda a: Blocks(a.size, lambda i, j: a[i:j].copy())) if stored else (lambda a: a)
    freqs, amps = amplitude_spectra({name: wrap(x) for name, x in signals.items()}, wrap(ref),
                                    fs, 4000)
    for name, x in signals.items():
        f1, a1 = amplitude_spectrum(block_difference(x, ref), fs, 4000)
        np.testing.assert_array_equal(freqs, f1)
        np.testing.assert_array_equal(amps[name], a1)
    peak = int(np.argmax(amps["raw"]))
    assert freqs[peak] == pytest.approx(343.3, abs=0.15)
    assert amps["raw"][peak] == pytest.approx(480.0, rel=0.012)  # scalloping below 0.1 dB
