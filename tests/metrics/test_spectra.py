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


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spectra_fed_in_blocks_are_the_spectra_of_the_whole_record_to_the_bit(seed):
    """SpectraStream: the signals and a reference that leads them by ``d`` samples (the aligned
    FIR), fed in blocks of random lengths, each side on its own schedule: amplitude_spectra's
    numbers, bit for bit; the samples past the last whole segment are not used."""
    from rlgdemod.metrics.spectra import SpectraStream

    rng = np.random.default_rng(seed)
    n, fs, seg, start, d = 4000 * 41 + 777, 4000.0, 4000, 1000, 40
    k = np.arange(n)
    ref = 0.3 * k + rng.normal(0.0, 1.0, n).cumsum()
    signals = {"raw": ref + 500.0 * np.sin(2 * np.pi * 343.0 * k / fs),
               "zero_lag": ref + rng.normal(0.0, 0.3, n)}
    used = n - d - start
    stream = SpectraStream(list(signals), fs, seg, start=start, n=used, ref_start=start + d)
    cuts = {side: np.sort(rng.choice(np.arange(1, n), size=60, replace=False))
            for side in ("x", "ref")}
    parts = {side: np.split(np.arange(n), c) for side, c in cuts.items()}
    for i in range(max(len(p) for p in parts.values())):
        for side, p in parts.items():
            if i < len(p) and p[i].size:
                if side == "x":
                    stream.feed({name: x[p[i]] for name, x in signals.items()})
                else:
                    stream.feed_ref(ref[p[i]])
    assert stream.complete
    freqs, amps = stream.result()
    f0, a0 = amplitude_spectra({name: x[start:start + used] for name, x in signals.items()},
                               ref[start + d:start + d + used], fs, seg)
    np.testing.assert_array_equal(freqs, f0)
    for name in signals:
        np.testing.assert_array_equal(amps[name], a0[name])


def test_spectra_asked_for_before_every_segment_is_fed_is_a_bug():
    from rlgdemod.metrics.spectra import SpectraStream

    stream = SpectraStream(["x"], 4000.0, 1000, start=0, n=5000, ref_start=0)
    stream.feed({"x": np.zeros(3000)})
    stream.feed_ref(np.zeros(3000))
    with pytest.raises(RuntimeError, match="of 5 segments fed"):
        stream.result()
