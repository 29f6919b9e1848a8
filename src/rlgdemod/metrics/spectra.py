"""The segment-averaged Hann amplitude spectrum of a record, in bounded memory: the residual
dither's measure (:func:`rlgdemod.metrics.evaluation.evaluate`) and the report's spectrum figure.

Examples
--------
>>> import numpy as np
>>> k = np.arange(40000)
>>> freqs, amp = amplitude_spectrum(3.0 * np.sin(2 * np.pi * 343.0 * k / 4000.0), 4000.0, 4000)
>>> i = int(np.argmax(amp))
>>> round(float(freqs[i]), 1), round(float(amp[i]), 2)   # 4x zero-padded: bins of 0.24 Hz
(343.0, 3.0)
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.metrics.kernels import read_span

__all__ = ["amplitude_spectrum", "amplitude_spectra"]

_FFT_BATCH_VALUES = 1 << 18  # spectrum values per batch of segments: the batch stays in cache


def _periodic_hann(length: int) -> np.ndarray:
    return 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(length) / length)


def amplitude_spectrum(x: np.ndarray, fs: float, seg_len: int) -> tuple[np.ndarray, np.ndarray]:
    """Segment-averaged Hann amplitude spectrum: a steady sinusoid of amplitude A peaks at A.

    Non-overlapping segments of ``seg_len`` samples, each linearly detrended, Hann windowed and
    zero-padded 4x (scalloping below 0.1 dB); the power is averaged over all segments. The
    segments are processed a few at a time in one reused buffer, so memory stays bounded and the
    batch stays in cache. :func:`amplitude_spectra` gives several in one pass.
    """
    freqs, amps = amplitude_spectra({"x": x}, None, fs, seg_len)
    return freqs, amps["x"]


def amplitude_spectra(signals: dict, ref, fs: float,
                      seg_len: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """:func:`amplitude_spectrum` of each of ``signals`` less ``ref`` (None: of the signals
    themselves), all in one pass: ``ref`` (at least as long as the signals, all of one length)
    read once per batch of segments for all of them. Each spectrum is the one
    :func:`amplitude_spectrum` gives of ``block_difference(x, ref)``, to the bit."""
    n = next(iter(signals.values())).size
    n_seg = n // seg_len
    nfft = 1 << int(math.ceil(math.log2(4 * seg_len)))
    window = _periodic_hann(seg_len)
    t = np.arange(seg_len) - 0.5 * (seg_len - 1)
    tt = float(t @ t) if seg_len > 1 else 1.0
    power = {name: np.zeros(nfft // 2 + 1) for name in signals}
    batch = max(1, min(n_seg, _FFT_BATCH_VALUES // nfft))
    padded = np.zeros((batch, nfft))  # the segments zero-padded in place: no copy per batch
    for b0 in range(0, n_seg, batch):
        b1 = min(b0 + batch, n_seg)
        i, j = b0 * seg_len, b1 * seg_len
        rb = None if ref is None else read_span(ref, i, j)
        for name, x in signals.items():
            raw = (read_span(x, i, j) if rb is None else read_span(x, i, j) - rb).reshape(b1 - b0, seg_len)
            seg = padded[:b1 - b0, :seg_len]
            np.subtract(raw, raw.mean(axis=1, keepdims=True), out=seg)
            seg -= np.outer(seg @ t / tt, t)
            seg *= window
            spec = np.fft.rfft(padded[:b1 - b0], axis=1).view(np.float64)  # (re, im) pairs
            power[name] += np.einsum("ij,ij->j", spec, spec).reshape(-1, 2).sum(axis=1)
    amps = {name: np.sqrt(p / n_seg) * 2.0 / window.sum() for name, p in power.items()}
    return np.fft.rfftfreq(nfft, 1.0 / fs), amps
