"""The public API: demodulate, Demodulator, DemodResult, METHODS and the errors."""

import copy
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import rlgdemod
from rlgdemod import METHODS, CoreError, Demodulator, demodulate
from rlgdemod.core import binding


def _record(n=24000, axes=1, seed=0):
    """A dithered counter with a slow acceleration and noise: every method has work to do."""
    rng = np.random.default_rng(seed)
    k = np.arange(n)[:, None]
    hz = np.array([343.0, 379.0, 411.0][:axes])
    angle = 400 * np.sin(2 * np.pi * hz * k / 4000) + 0.3 * k + 2e-6 * k ** 2
    counts = np.floor(angle + rng.normal(0, 0.3, angle.shape)).astype(np.int64)
    return counts[:, 0] if axes == 1 else counts


def _equal(a, b) -> bool:
    return all(np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True)
               for f in ("zero_lag", "fir", "stripped", "gains"))


# --------------------------------------------------------------------------------------------------
# copying and pickling a stream (issue 13's Dask workers need it)

@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("configured_from_data", [True, False])
def test_a_pickled_or_copied_demodulator_continues_bit_for_bit(method, configured_from_data):
    """Mid-stream, a pickled and a deep-copied Demodulator give exactly the original's next chunks:
    the C state, the unwrapper's, the tuning and the tracked frequency all travel."""
    counts = _record()
    given = {} if configured_from_data else {"dither_hz": 343.0}
    demod = Demodulator(fs=4000.0, method=method, counter_bits=16, **given)
    demod.process(counts[:17000])
    clones = [pickle.loads(pickle.dumps(demod)), copy.deepcopy(demod)]
    for chunk in (counts[17000:20001], counts[20001:]):
        want = demod.process(chunk)
        for clone in clones:
            got = clone.process(chunk)
            assert _equal(got, want)
            assert got.settings == want.settings


def test_a_copy_is_independent_of_the_original():
    counts = _record()
    demod = Demodulator(fs=4000.0, dither_hz=343.0, tune=False)
    demod.process(counts[:8000])
    twin = copy.deepcopy(demod)
    first = demod.process(counts[8000:12000])
    demod.process(counts[12000:])  # the original moves on: the copy does not
    assert _equal(twin.process(counts[8000:12000]), first)


def test_pickling_keeps_several_gyros_float_build_and_pickoff():
    counts = _record(axes=3)
    pick = 400 * np.sin(2 * np.pi * np.array([343.0, 379.0, 411.0]) * np.arange(len(counts))[:, None]
                        / 4000)
    for kwargs in ({"precision": "float"}, {"method": "kalman-paper", "pickoff": True},
                   {"method": "lms", "pickoff": True, "precision": "float"}):
        demod = Demodulator(fs=4000.0, **kwargs)
        pk = (lambda a, b: pick[a:b]) if kwargs.get("pickoff") else (lambda a, b: None)
        demod.process(counts[:9000], pickoff=pk(0, 9000))
        clone = pickle.loads(pickle.dumps(demod))
        assert _equal(clone.process(counts[9000:], pickoff=pk(9000, None)),
                      demod.process(counts[9000:], pickoff=pk(9000, None)))


def test_a_demodulator_pickled_before_its_first_chunk_configures_from_it():
    counts = _record()
    fresh = Demodulator(fs=4000.0)
    clone = pickle.loads(pickle.dumps(fresh))
    assert clone.needs_data
    assert _equal(clone.process(counts), fresh.process(counts))


def test_a_pickle_continues_in_another_process():
    """What a Dask worker does: unpickle in a fresh interpreter (the library loaded anew)."""
    counts = _record()
    demod = Demodulator(fs=4000.0, counter_bits=32)
    demod.process(counts[:12000])
    blob = pickle.dumps((demod, counts[12000:]))
    want = demod.process(counts[12000:])
    script = ("import pickle, sys; d, c = pickle.loads(sys.stdin.buffer.read()); "
              "sys.stdout.buffer.write(pickle.dumps(d.process(c)))")
    done = subprocess.run([sys.executable, "-c", script], input=blob, capture_output=True,
                          env=os.environ, check=True)
    assert _equal(pickle.loads(done.stdout), want)


def test_a_state_from_another_build_is_refused():
    p = binding.Demod("fir", np.ones(3) / 3, None, {})
    state = p.__getstate__()
    state["_size"] += 8
    q = binding.Demod.__new__(binding.Demod)
    with pytest.raises(CoreError, match="different core build"):
        q.__setstate__(state)


def test_a_diverged_demodulator_pickles_as_diverged():
    counts = _record()
    demod = Demodulator(fs=4000.0, method="lms", dither_hz=343.0, lms_mu=0.5)
    with pytest.raises(rlgdemod.InputError, match="diverged"):
        demod.process(counts)
    clone = pickle.loads(pickle.dumps(demod))
    with pytest.raises(rlgdemod.InputError, match="reset"):
        clone.process(counts[:10])
