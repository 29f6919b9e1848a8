"""What the benchmarks share: the synthetic record they time and the best-of-N timer.

Not a benchmark itself: the scripts beside it import it (``from bench_common import ...``; Python
puts the script's folder, bench/, first on the path), so that every script times the same record.
"""

from __future__ import annotations

import time

import numpy as np

import rlgdemod.methods.registry as _registry
from rlgdemod.api import method_settings
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS, design_filters
from rlgdemod.metrics import comparison as _cmp


def synthetic_record(n: int, fs: float = 4000.0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` samples of a 500-pulse dither at 343 Hz on a 0.5 pulse/sample rate, with uniform
    sub-pulse noise (seed 0): the counts (int64) and a dither pickoff (0.1 rad ahead)."""
    k = np.arange(n)
    rng = np.random.default_rng(0)
    counts = np.floor(500 * np.sin(2 * np.pi * 343 * k / fs) + 0.5 * k + rng.uniform(size=n))
    return counts.astype(np.int64), 500 * np.sin(2 * np.pi * 343 * k / fs + 0.1)


def best_time(fn, repeat: int) -> float:
    """The shortest of ``repeat`` wall-clock runs of ``fn()``, s (the least disturbed by a shared
    machine)."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def guarded_iq_core(used: dict, fs: float, first_chunk: np.ndarray):
    """kalman-iq's C core as demodulate runs it: the estimator, the yardstick FIR and the
    read-error guard (with agility), built from a result's ``settings[0]`` (``used``) as
    rlgdemod.metrics.comparison.cost_core builds the bare estimator (which leaves the FIR and the
    guard out)."""
    spec = _registry.get("kalman-iq")
    s = _cmp._settings_as_used(spec, used)
    design = design_filters(fs, **{k: s[k] for k in DEFAULT_FILTER_SETTINGS})
    ctx = _registry.AxisContext(fs=fs, design=design,
                                settings={**design.settings, **method_settings(spec, s, 0)},
                                precision=used["precision"], fir_combination=False,
                                pickoff=False, yardstick=True, first_chunk=first_chunk)
    return spec.build(ctx)
