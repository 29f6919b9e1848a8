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

__all__ = ["SpectraStream", "amplitude_spectrum", "amplitude_spectra"]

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


def _layout(n: int, seg_len: int) -> tuple[int, int, int]:
    """Segments, FFT length (4x zero-padded, a power of two) and segments per batch."""
    n_seg = n // seg_len
    nfft = 1 << int(math.ceil(math.log2(4 * seg_len)))
    return n_seg, nfft, max(1, min(n_seg, _FFT_BATCH_VALUES // nfft))


class _Power:
    """The segments' summed power spectra, a batch of segments at a time: the one computation of
    :func:`amplitude_spectra` and :class:`SpectraStream`, so that the two give the same bits when
    their batches hold the same segments."""

    def __init__(self, names, n: int, seg_len: int):
        self.n_seg, self.nfft, self.batch = _layout(n, seg_len)
        self.seg_len = seg_len
        self.window = _periodic_hann(seg_len)
        self.t = np.arange(seg_len) - 0.5 * (seg_len - 1)
        self.tt = float(self.t @ self.t) if seg_len > 1 else 1.0
        self.power = {name: np.zeros(self.nfft // 2 + 1) for name in names}
        self.padded = np.zeros((self.batch, self.nfft))  # zero-padded in place: no copy a batch

    def add(self, name: str, raw: np.ndarray) -> None:
        """``raw``: a batch's samples (signal less reference), whole segments in order."""
        m = raw.size // self.seg_len
        raw = raw.reshape(m, self.seg_len)
        seg = self.padded[:m, :self.seg_len]
        np.subtract(raw, raw.mean(axis=1, keepdims=True), out=seg)
        seg -= np.outer(seg @ self.t / self.tt, self.t)
        seg *= self.window
        spec = np.fft.rfft(self.padded[:m], axis=1).view(np.float64)  # (re, im) pairs
        self.power[name] += np.einsum("ij,ij->j", spec, spec).reshape(-1, 2).sum(axis=1)

    def result(self, fs: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        amps = {name: np.sqrt(p / self.n_seg) * 2.0 / self.window.sum()
                for name, p in self.power.items()}
        return np.fft.rfftfreq(self.nfft, 1.0 / fs), amps


def amplitude_spectra(signals: dict, ref, fs: float,
                      seg_len: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """:func:`amplitude_spectrum` of each of ``signals`` less ``ref`` (None: of the signals
    themselves), all in one pass: ``ref`` (at least as long as the signals, all of one length)
    read once per batch of segments for all of them. Each spectrum is the one
    :func:`amplitude_spectrum` gives of ``block_difference(x, ref)``, to the bit."""
    n = next(iter(signals.values())).size
    acc = _Power(signals, n, seg_len)
    for b0 in range(0, acc.n_seg, acc.batch):
        i, j = b0 * seg_len, min(b0 + acc.batch, acc.n_seg) * seg_len
        rb = None if ref is None else read_span(ref, i, j)
        for name, x in signals.items():
            acc.add(name, read_span(x, i, j) if rb is None else read_span(x, i, j) - rb)
    return acc.result(fs)


class SpectraStream:
    """:func:`amplitude_spectra` of signals that arrive a block at a time (a record being
    demodulated), to the bit: ``amplitude_spectra({name: x[start:start + n]}, ref[ref_start:
    ref_start + n], fs, seg_len)`` for records ``x`` and ``ref`` fed from their first sample in
    blocks of any length (:meth:`feed` and :meth:`feed_ref`, in any interleaving: the reference
    may lag or lead the signals, as a FIR aligned by its delay does). Memory: one batch of
    segments and what one side is ahead of the other.

    >>> import numpy as np
    >>> x = np.sin(np.arange(20000) * 0.5); ref = np.cos(np.arange(20000) * 0.1)
    >>> s = SpectraStream(["x"], 4000.0, 1000, start=100, n=19000, ref_start=100)
    >>> for i in range(0, 20000, 3000):
    ...     s.feed({"x": x[i:i + 3000]}); s.feed_ref(ref[i:i + 3000])
    >>> f, a = s.result(); f0, a0 = amplitude_spectra({"x": x[100:19100]}, ref[100:19100], 4000.0, 1000)
    >>> bool(np.array_equal(a["x"], a0["x"]))
    True
    """

    def __init__(self, names, fs: float, seg_len: int, *, start: int, n: int, ref_start: int):
        self.fs, self.names = float(fs), list(names)
        self._power = _Power(self.names, n, seg_len)
        self._skip = {"x": int(start), "ref": int(ref_start)}  # leading samples not used
        self._pending = {"x": [], "ref": []}  # blocks fed, not yet in a batch
        self._have = {"x": 0, "ref": 0}
        self._segments_done = 0

    def _take(self, side: str, block) -> None:
        skip = self._skip[side]
        size = len(next(iter(block.values()))) if side == "x" else len(block)
        if skip >= size:
            self._skip[side] = skip - size
            return
        if skip:
            block = ({k: v[skip:] for k, v in block.items()} if side == "x" else block[skip:])
            self._skip[side] = 0
            size -= skip
        self._pending[side].append(block)
        self._have[side] += size
        self._batches()

    def feed(self, signals: dict) -> None:
        """The signals' next samples (every name of the constructor's, one length)."""
        self._take("x", {k: np.asarray(signals[k], dtype=np.float64) for k in self.names})

    def feed_ref(self, ref) -> None:
        """The reference's next samples."""
        self._take("ref", np.asarray(ref, dtype=np.float64))

    def _pop(self, side: str, rows: int):
        """The first ``rows`` samples fed of one side, as arrays (a copy only across blocks)."""
        parts, got = [], 0
        q = self._pending[side]
        while got < rows:
            block = q[0]
            size = len(next(iter(block.values()))) if side == "x" else len(block)
            use = min(size, rows - got)
            if side == "x":
                parts.append({k: v[:use] for k, v in block.items()})
                rest = {k: v[use:] for k, v in block.items()} if use < size else None
            else:
                parts.append(block[:use])
                rest = block[use:] if use < size else None
            if rest is None:
                q.pop(0)
            else:
                q[0] = rest
            got += use
        self._have[side] -= rows
        if side == "x":
            return {k: (parts[0][k] if len(parts) == 1 else
                        np.concatenate([p[k] for p in parts])) for k in self.names}
        return parts[0] if len(parts) == 1 else np.concatenate(parts)

    def _batches(self) -> None:
        acc = self._power
        while self._segments_done < acc.n_seg:
            m = min(acc.batch, acc.n_seg - self._segments_done)
            rows = m * acc.seg_len
            if min(self._have.values()) < rows:
                return
            x, ref = self._pop("x", rows), self._pop("ref", rows)
            for name in self.names:
                acc.add(name, x[name] - ref)
            self._segments_done += m
        self._pending = {"x": [], "ref": []}  # every segment done: the rest is not used
        self._have = {"x": 0, "ref": 0}

    @property
    def complete(self) -> bool:
        """Whether every segment has been fed."""
        return self._segments_done == self._power.n_seg

    def result(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """``(freqs, {name: amplitude})``, as :func:`amplitude_spectra`; every segment must have
        been fed."""
        if not self.complete:
            raise RuntimeError(f"spectra: {self._segments_done} of {self._power.n_seg} segments "
                               f"fed (a bug)")
        return self._power.result(self.fs)
