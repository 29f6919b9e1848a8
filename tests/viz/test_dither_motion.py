"""kalman-iq's dither phasor as envelope and phase, fed a block at a time (65536 rows)."""

import numpy as np
import pytest

from rlgdemod.viz.dither_motion import phasor_envelope_phase


def test_phase_unwrapped_across_blocks_as_numpy_unwraps_the_whole():
    """A phasor 0.5 Hz off its 343 Hz carrier, its phase wandering, over four blocks: the fitted
    frequency offset is that of ``np.unwrap`` on the whole record (a step of the block-wise
    unwrap going wrong at a block edge, or at a wrap, moves it by 2 pi over a block)."""
    fs, f0, n, settle = 4000.0, 343.0, 230_000, 400
    rng = np.random.default_rng(7)
    k = np.arange(n)
    wander = np.cumsum(rng.normal(scale=0.02, size=n))  # rad
    p = 400.0 * np.exp(1j * (2 * np.pi * (f0 + 0.5) * k / fs + 0.3 + wander))
    gains = np.column_stack([p.real, p.imag])
    got = phasor_envelope_phase(gains, fs, f0, settle=settle)

    angle = np.unwrap(np.arctan2(gains[:, 1], gains[:, 0]))
    residual = np.unwrap(np.angle(np.exp(1j * (angle - 2 * np.pi * f0 * k / fs))))
    slope = np.polyfit(k[settle:] / fs, residual[settle:], 1)[0]
    assert got["frequency_offset_hz"] == pytest.approx(slope / (2 * np.pi), rel=1e-9)
    assert got["envelope_final_pulses"] == pytest.approx(400.0, rel=1e-12)
