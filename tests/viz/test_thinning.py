"""viz.thinning: the envelope of a series fed a block at a time is the envelope of the whole."""

import numpy as np
import pytest

from rlgdemod.metrics.kernels import Blocks
from rlgdemod.viz.thinning import DECIMATE_ABOVE, ENVELOPE_BUCKETS, Thinner, envelope, thin_series


@pytest.mark.parametrize("n, block", [(123_457, 7000), (50_000, 1), (DECIMATE_ABOVE, 999),
                                      (3_000_001, 1 << 16)])
def test_thinner_fed_in_blocks_is_the_envelope_of_the_whole(n, block):
    y = np.cumsum(np.random.default_rng(n).standard_normal(n))
    if n > 10:
        y[n // 3] += 1e4  # a one-sample spike
    thinner = Thinner(n)
    for i in range(0, n, block):
        thinner.add(y[i:i + block])
    idx, values = thinner.result()
    x_env, y_env = envelope(np.arange(n), y)
    np.testing.assert_array_equal(idx, x_env)
    np.testing.assert_array_equal(values, y_env)
    assert values.size <= max(2 * ENVELOPE_BUCKETS, DECIMATE_ABOVE)


def test_thinner_skips_nan_and_refuses_a_short_feed():
    y = np.arange(100_000, dtype=float)
    y[:500] = np.nan  # five buckets (of 100 samples) of NaN only, and one partly
    y[1000] = np.nan
    thinner = Thinner(y.size)
    thinner.add(y)
    _, v = thinner.result()
    assert np.isnan(v[:10]).all() and not np.isnan(v[10:]).any()
    short = Thinner(10)
    short.add(np.zeros(9))
    with pytest.raises(ValueError, match="9 samples, expected 10"):
        short.result()


def test_thin_series_reads_a_record_on_disk_a_block_at_a_time():
    y = np.sin(np.arange(400_000) / 300.0)
    reads = []
    blocks = Blocks(y.size, lambda i, j: (reads.append(j - i), y[i:j].copy())[1])
    t, thin = thin_series({"y": blocks}, 100, 4000.0)
    x_env, y_env = envelope((100 + np.arange(y.size)) / 4000.0, y)
    np.testing.assert_array_equal(thin["y"], y_env)
    np.testing.assert_array_equal(t["y"], x_env)
    assert max(reads) <= 1 << 16  # never the whole record at once
