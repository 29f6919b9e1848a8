"""rlgdemod.design.autoconfig: what is found in the record itself (here: vibration lines)."""

import numpy as np
import pytest

from rlgdemod.design.autoconfig import detect_vibration_lines
from rlgdemod.sim import simulate

FAST_TRACKING = {"motion": "sine", "amplitude_deg": 5.0, "freq_hz": 1.0}


def _gaps(rec):
    """Samples missing before each count, from the record's sample numbers."""
    return np.r_[0, np.diff(rec.sample_numbers) - 1]


def test_a_vibration_line_is_found_at_its_frequency_across_gaps():
    # 30 pulses at 150 Hz with four gaps of 20 samples in the 4 s looked at (seed 64): taken as
    # contiguous, each gap shifted the later samples' phase and the line came out at 149.83 Hz
    rec = simulate("static", seconds=4.0, seed=64, vibration_pulses=30.0, vibration_hz=[150.0],
                   drops=4, drop_length_samples=[20, 20], **FAST_TRACKING)
    gaps = _gaps(rec)
    assert gaps.sum() == 80 and gaps[0] == 0
    lines = detect_vibration_lines(rec.counts, rec.fs, 343.0, gaps=gaps)
    assert lines == [pytest.approx(150.0, abs=0.01)]
    blind = detect_vibration_lines(rec.counts, rec.fs, 343.0)  # the gaps not said
    assert len(blind) == 1 and abs(blind[0] - 150.0) > 0.1
    # without gaps the same as before: gaps of zeros change nothing
    clean = simulate("static", seconds=4.0, seed=64, vibration_pulses=30.0, vibration_hz=[150.0],
                     **FAST_TRACKING)
    assert (detect_vibration_lines(clean.counts, clean.fs, 343.0, gaps=np.zeros(len(clean), int))
            == detect_vibration_lines(clean.counts, clean.fs, 343.0))


def test_no_line_without_vibration_with_gaps_or_not():
    rec = simulate("static", seconds=4.0, seed=64, drops=4, drop_length_samples=[20, 20],
                   **FAST_TRACKING)
    assert detect_vibration_lines(rec.counts, rec.fs, 343.0, gaps=_gaps(rec)) == []
    assert detect_vibration_lines(rec.counts, rec.fs, 343.0) == []
