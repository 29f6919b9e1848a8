"""demodulate() and Demodulator: the zero-latency demodulator from Python.

A :class:`Demodulator` is a few small pieces: the input checks (:func:`check_sample_rate`,
:func:`check_chunk`, :func:`check_pickoff`), the user's settings split per gyro
(:func:`split_per_gyro`), the configuration from the data (:class:`Configurator`: the dither
frequency found in the first chunk, the filters for it), one :class:`GyroChannel` per gyro (its
design, compiled core and counter unwrapper) and the stream's bookkeeping (:class:`Stream`:
samples seen, divergence).

The modules: :mod:`rlgdemod.api.checks` (the API's names, the input checks),
:mod:`rlgdemod.api.channels` (settings per gyro, configuration from the data, one gyro's core),
:mod:`rlgdemod.api.stream` (the stream's bookkeeping and its fast path for short chunks),
:mod:`rlgdemod.api.demodulator` (:class:`Demodulator`, :func:`demodulate`).
"""

from rlgdemod.api.channels import UNSTABLE_BURST_S, method_settings, split_per_gyro
from rlgdemod.api.checks import (API_KEYWORDS, DEFAULT_METHOD, GRID_TOLERANCE_SAMPLES,
                                 MAX_GAP_SAMPLES, MAX_SAMPLE_RATE_HZ, METHODS, check_sample_rate)
from rlgdemod.api.demodulator import Demodulator, demodulate

__all__ = ["API_KEYWORDS", "DEFAULT_METHOD", "GRID_TOLERANCE_SAMPLES", "MAX_GAP_SAMPLES",
           "MAX_SAMPLE_RATE_HZ", "METHODS", "UNSTABLE_BURST_S", "Demodulator", "check_sample_rate",
           "demodulate", "method_settings", "split_per_gyro"]
