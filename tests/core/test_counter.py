"""The counter unwrapper: short chunks (on Python integers) and long ones (NumPy) are the same."""

import numpy as np

from rlgdemod.core import counter


def test_short_chunks_unwrap_as_numpy_does(monkeypatch):
    """Random counters of 2 to 63 bits, steps up to half the range, totals wrapping in int64, cut
    into chunks of any length: the short-chunk path (up to counter._SHORT readings) gives what the
    NumPy path alone gives, and carries the same state into either path next."""
    rng = np.random.default_rng(1)
    for _ in range(300):
        bits = int(rng.integers(2, 64))
        n = int(rng.integers(1, 120))
        full = 1 << bits
        step = rng.integers(-(full >> 1), full >> 1, size=n, dtype=np.int64)
        true = int(rng.integers(-2**62, 2**62)) + np.cumsum(step)
        raw = ((true.astype(object) + (full >> 1)) % full - (full >> 1)).astype(np.int64)
        cuts = sorted(set(rng.integers(0, n, size=5).tolist() + [0, n]))
        mixed = counter.CounterUnwrapper(bits)
        got = [mixed.process(raw[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]
        with monkeypatch.context() as m:
            m.setattr(counter, "_SHORT", -1)  # NumPy for every chunk
            plain = counter.CounterUnwrapper(bits)
            want = [plain.process(raw[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]
        for g, w in zip(got, want):
            assert g.dtype == np.int64 and np.array_equal(g, w), (bits, cuts)
