"""rlgdemod.design: the paper's filters meet their specifications; impossible ones are refused."""

import numpy as np
import pytest
import scipy.signal as sig

from rlgdemod.design.filters import design_bandpass, design_filters, design_lowpass
from rlgdemod.errors import InputError


def test_paper_lowpass_meets_eq16():
    d = design_filters(4000.0)
    h = d.fir_taps
    assert len(h) == 81 and d.delay_samples == 40 and d.delay_s == pytest.approx(0.010)
    np.testing.assert_array_equal(h, h[::-1])  # linear phase
    assert h.sum() == pytest.approx(1.0, abs=1e-15)
    f, H = sig.freqz(h, worN=4096, fs=4000.0)
    db = 20 * np.log10(np.abs(H))
    assert np.abs(db[f <= 30]).max() < 1e-3          # pass band flat to a thousandth of a dB
    assert db[f >= 310].max() < -100                 # far below the dither
    r = d.fir_report
    assert r["attenuation_at_dither_db"] > 100 and r["delay_ms"] == 10.0


def test_paper_bandpass_meets_eq15():
    d = design_filters(4000.0)
    _, H = sig.sosfreqz(d.bandpass_sos, worN=[343.0, 338.0, 348.0, 313.0, 373.0, 0.0], fs=4000.0)
    db = 20 * np.log10(np.maximum(np.abs(H), 1e-300))
    assert abs(db[0]) < 0.01                         # unit gain at the dither
    assert db[1] >= -3.01 and db[2] >= -3.01         # pass edges at -3 dB
    assert db[3] <= -60 and db[4] <= -60             # stop edges 60 dB down
    assert db[5] < -250                              # exactly zero at DC, up to rounding
    assert d.bandpass_report["order"] == 4


@pytest.mark.parametrize("dither_hz, fs", [(200.0, 2000.0), (560.0, 4000.0), (800.0, 10000.0)])
def test_bandpass_follows_the_dither(dither_hz, fs):
    sos = design_bandpass(fs, dither_hz=dither_hz)
    f, H = sig.sosfreqz(sos, worN=8192, fs=fs)
    assert abs(f[np.argmax(np.abs(H))] - dither_hz) < 3.0


@pytest.mark.parametrize("kwargs, words", [
    (dict(fir_taps=80), "odd"),
    (dict(fir_taps=301), "capacity"),
    (dict(fir_pass_hz=320.0), "below fir_stop_hz"),
    (dict(fir_stop_hz=350.0), "below dither_hz"),
    (dict(dither_hz=2100.0), "Nyquist"),
    (dict(bp_stop_db=400.0, bp_stop_width_hz=12.0), "sections"),
    (dict(bp_pass_width_hz=80.0), "less than bp_stop_width_hz"),
    (dict(colour="red"), "unknown filter setting"),
    (dict(dither_hz=float("nan")), "dither_hz"),
])
def test_impossible_settings_are_refused_by_name(kwargs, words):
    with pytest.raises(InputError, match=words):
        design_filters(4000.0, **kwargs)


def test_fs_too_low_for_the_dither_band():
    with pytest.raises(InputError, match="too low"):
        design_filters(720.0, dither_hz=343.0, fir_stop_hz=300.0, fir_pass_hz=20.0, fir_taps=21)


def test_unmeetable_lowpass_is_an_input_error():
    with pytest.raises(InputError, match="cannot be designed"):
        design_filters(700.0, dither_hz=343.0, fir_stop_hz=300.0, fir_pass_hz=20.0)


def test_lowpass_rejects_bad_fs():
    with pytest.raises(InputError, match="fs"):
        design_lowpass(-1.0)


def test_design_returns_private_copies():
    a = design_filters(4000.0)
    a.fir_taps[:] = 0
    b = design_filters(4000.0)
    assert b.fir_taps.sum() == pytest.approx(1.0)
