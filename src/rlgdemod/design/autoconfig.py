"""Configuration from the recording: the dither frequency of each gyro, and the filters for it.

:func:`detect_dither` finds each axis's dither frequency in the first second or so of the counts:
the spectrum of the count increments (differencing flattens the body motion's 1/f^2 spectrum and
the counter's offset) through a Hann window, the strongest peak between ``DETECT_MIN_HZ`` and
``0.45 fs``, refined to a small fraction of a bin by maximising the windowed DTFT's magnitude
around it (golden-section search). The dither's amplitude and how far it stands above the rest of
the spectrum come back too, and a record without a clear dither is an error that says so.

:func:`filter_settings` designs the seed method's filters for a found frequency: the FIR stop edge
below the dither (310 Hz, the paper's, or 0.9 f_d when the dither is lower), the fewest taps from
81 up that keep 100 dB of stop-band attenuation, and the band-pass centred on the dither;
:func:`integer_period_samples` gives the integer-period method its window. The tracked frequency
(the resonator-IQ estimator's phase-locked loop) follows the dither as it drifts afterwards.

Examples
--------
>>> import numpy as np
>>> k = np.arange(4000)
>>> counts = np.floor(400 * np.sin(2 * np.pi * 512.3 * k / 4000) + 0.2 * k).astype(np.int64)
>>> found = detect_dither(counts, 4000.0)
>>> round(found[0]["dither_hz"], 2)
512.3
"""

from __future__ import annotations

import math

import numpy as np

from rlgdemod.design.filters import MAX_FIR_TAPS, design_lowpass, fir_report
from rlgdemod.errors import InputError

#: Lowest dither frequency searched, Hz.
DETECT_MIN_HZ = 100.0
#: Highest, as a fraction of the sample rate (at least 2.2 samples a dither period).
DETECT_MAX_FRACTION = 0.45
#: Samples used for the detection: the first second (at least 0.1 s is needed).
DETECT_SECONDS = 1.0
#: A dither peak must stand this far above the median of the searched spectrum, dB.
MIN_PEAK_DB = 20.0
#: The FIR's stop-band attenuation :func:`filter_settings` asks for, dB.
FIR_MIN_ATTENUATION_DB = 100.0


def _padded_spectrum(x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                        np.ndarray]:
    """``(windowed x, window, frequencies Hz, |spectrum|)``: Hann window, zero padding to 4x."""
    n = x.size
    win = 0.5 - 0.5 * np.cos(2 * np.pi * (np.arange(n) + 0.5) / n)
    xw = (x - x.mean()) * win
    nfft = 1 << int(math.ceil(math.log2(4 * n)))
    return xw, win, np.fft.rfftfreq(nfft, 1.0 / fs), np.abs(np.fft.rfft(xw, nfft))


def _spectrum_peak(x: np.ndarray, fs: float, lo: float, hi: float,
                   spectrum=None) -> tuple[float, float, float]:
    """(frequency Hz, amplitude of the increments, peak-to-median dB) of the strongest line;
    ``spectrum``: :func:`_padded_spectrum` of ``x``, when the caller has it already."""
    n = x.size
    xw, win, f, spec = _padded_spectrum(x, fs) if spectrum is None else spectrum
    band = (f >= lo) & (f <= hi)
    if not band.any():
        raise InputError(f"no frequencies between {lo:g} and {hi:g} Hz at fs {fs:g} Hz")
    idx = np.flatnonzero(band)
    i = int(idx[np.argmax(spec[idx])])
    median = float(np.median(spec[idx])) + 1e-300
    t = np.arange(n)

    def mag(freq: float) -> float:
        return float(abs(np.dot(xw, np.exp(-2j * np.pi * freq / fs * t))))

    # golden-section search for the maximum within one padded bin either side
    a, b = f[max(i - 1, 0)], f[min(i + 1, f.size - 1)]
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    mc, md = mag(c), mag(d)
    for _ in range(40):
        if mc > md:
            b, d, md = d, c, mc
            c = b - g * (b - a)
            mc = mag(c)
        else:
            a, c, mc = c, d, md
            d = a + g * (b - a)
            md = mag(d)
    freq = 0.5 * (a + b)
    peak = mag(freq)
    amp = 2 * peak / win.sum()
    return freq, amp, 20 * math.log10(peak / median) if peak > 0 else -math.inf


def detect_dither(counts, fs: float, *, seconds: float = DETECT_SECONDS,
                  min_hz: float = DETECT_MIN_HZ, max_hz: float | None = None) -> list[dict]:
    """Each axis's dither frequency, from the first ``seconds`` of the (unwrapped) counts.

    Parameters
    ----------
    counts : array_like of int
        Counts, pulses, shape (n,) or (n, axes), already unwrapped.
    fs : float
        Sample rate, Hz.
    seconds : float
        How much of the record's start to use, s (at least 0.1 s must be there).
    min_hz, max_hz : float
        The search band, Hz; ``max_hz`` defaults to 0.45 fs.

    Returns
    -------
    list of dict
        Per axis: ``dither_hz``, ``amplitude_pulses`` (peak dither angle), ``peak_db`` (how far the
        line stands above the median of the band), ``samples_used``.

    Raises
    ------
    InputError
        Too short a record, or no clear dither line (a gyro with the dither off needs ``dither_hz``
        and another method).
    """
    c = np.asarray(counts, dtype=np.int64)
    if c.ndim == 1:
        c = c[:, None]
    fs = float(fs)
    n = min(c.shape[0], max(int(round(seconds * fs)), 2))
    if n < max(int(0.1 * fs), 16):
        raise InputError(f"detecting the dither frequency needs at least 0.1 s of record "
                         f"({max(int(0.1 * fs), 16)} samples at fs {fs:g} Hz), have {c.shape[0]}; "
                         f"give dither_hz")
    hi = DETECT_MAX_FRACTION * fs if max_hz is None else float(max_hz)
    out = []
    for a in range(c.shape[1]):
        inc = np.diff(c[:n, a]).astype(np.float64)
        freq, amp_inc, db = _spectrum_peak(inc, fs, min_hz, hi)
        if not np.any(inc != inc[0]):
            raise InputError(f"axis {a}: the first {n / fs:.2f} s show no dither at all (the counter "
                             f"moves by the same step every sample); give dither_hz")
        if not db >= MIN_PEAK_DB:
            raise InputError(f"axis {a}: no clear dither line between {min_hz:g} and {hi:g} Hz in "
                             f"the first {n / fs:.2f} s (the strongest, at {freq:.1f} Hz, stands "
                             f"only {db:.1f} dB above the rest); give dither_hz")
        # an increment of a sine of amplitude A at w has amplitude 2 A sin(w/2)
        amp = amp_inc / (2 * math.sin(math.pi * freq / fs))
        out.append({"dither_hz": float(freq), "amplitude_pulses": float(amp),
                    "peak_db": float(db), "samples_used": int(n)})
    return out


#: Vibration lines (:func:`detect_vibration_lines`) are searched from this frequency, Hz (below it
#: the body's own model follows the motion) ...
VIBRATION_MIN_HZ = 20.0
#: ... up to this fraction of the dither frequency (the drive noise's sidebands lie within a few
#: tens of Hz of the dither), ...
VIBRATION_MAX_FRACTION = 0.7
#: ... each at most this far below the strongest line, dB, and at most this many lines.
VIBRATION_REL_DB = 20.0
MAX_VIBRATION_LINES = 3


def detect_vibration_lines(counts, fs: float, dither_hz: float,
                           max_lines: int = MAX_VIBRATION_LINES, gaps=None) -> list[float]:
    """The strongest spectral lines of body vibration well below the dither, Hz (strongest first).

    The count increments' spectrum (Hann window, zero padding to 4x, as :func:`detect_dither`)
    between :data:`VIBRATION_MIN_HZ` and ``VIBRATION_MAX_FRACTION * dither_hz``: each peak at least
    :data:`MIN_PEAK_DB` above the band's median and within :data:`VIBRATION_REL_DB` of the
    strongest, 5 Hz or more from a stronger one, refined as the dither is. ``counts`` (unwrapped,
    one axis) is used whole: give the window to look at. A record without vibration has none; band
    noise shows as many lines, of which the strongest come back (the tuning's likelihood decides
    whether modelling them helps).

    ``gaps`` (samples missing before each count, or None): the increments are then placed at their
    own sample numbers, and the missing ones and each increment across a gap are left at 0. Taken
    as contiguous, a gap shifts every later sample's phase, and a line's frequency with it (30
    pulses at 150 Hz with four gaps of 20 samples in 4 s: 149.83 Hz, and a mode there gives 0.80
    pulse RMS where 150.0 gives 0.11).
    """
    z = np.asarray(counts, dtype=np.float64)
    if gaps is None or not np.any(np.asarray(gaps)[1:]):
        inc = np.diff(z)
    else:
        num = np.cumsum(np.asarray(gaps, dtype=np.int64) + 1)
        inc = np.zeros(int(num[-1] - num[0]))
        whole = np.asarray(gaps)[1:] == 0  # count i follows count i - 1 with nothing missing
        inc[(num[1:] - num[0] - 1)[whole]] = np.diff(z)[whole]
    lo, hi = VIBRATION_MIN_HZ, VIBRATION_MAX_FRACTION * float(dither_hz)
    if inc.size < 64 or not hi > lo:
        return []
    spectrum = _padded_spectrum(inc, fs)  # once: the search below and each line's refinement
    f, spec = spectrum[2], spectrum[3]
    idx = np.flatnonzero((f >= lo) & (f <= hi))
    if idx.size < 8:
        return []
    s = spec[idx]
    floor = max(float(np.median(s)) * 10 ** (MIN_PEAK_DB / 20), float(s.max()) * 10 ** (-VIBRATION_REL_DB / 20))
    found: list[float] = []
    for i in np.argsort(s)[::-1]:
        if s[i] < floor or len(found) >= max_lines:
            break
        fi = f[idx[i]]
        # a line, not a slope: above its own neighbourhood (1-10 Hz either side) too (a manoeuvre's
        # spectrum falls steeply from 20 Hz, a drive noise's rises towards the dither)
        near = s[(np.abs(f[idx] - fi) > 1.0) & (np.abs(f[idx] - fi) < 10.0)]
        if 0 < i < s.size - 1 and s[i] >= s[i - 1] and s[i] >= s[i + 1] \
                and near.size and s[i] >= float(np.median(near)) * 10 ** (MIN_PEAK_DB / 20) \
                and all(abs(fi - g) > 5.0 for g in found):
            found.append(float(fi))
    # each refined to a small fraction of a bin (the golden-section search of detect_dither)
    return [_spectrum_peak(inc, fs, g - 0.5, g + 0.5, spectrum)[0] for g in found]


def check_fs(fs: float, dither_hz: float) -> list[str]:
    """Raise if fs cannot carry this dither; return notes on what it costs (aliased harmonics)."""
    if not dither_hz < DETECT_MAX_FRACTION * fs:
        raise InputError(f"fs {fs:g} Hz is too low for a {dither_hz:g} Hz dither: it needs "
                         f"fs > {dither_hz / DETECT_MAX_FRACTION:g} Hz (2.2 samples a period)")
    notes = []
    for h in (3, 5):
        if h * dither_hz > fs / 2:
            notes.append(f"harmonic {h} of the dither ({h * dither_hz:g} Hz) is above fs/2 and "
                         f"aliases")
    return notes


def integer_period_samples(fs: float, dither_hz: float) -> dict:
    """The integer-period method's window: one dither period in samples, exact and rounded."""
    p = fs / dither_hz
    return {"period_samples": float(p), "window_samples": int(max(round(p), 1))}


def filter_settings(fs: float, dither_hz: float) -> dict:
    """The seed method's filter settings for a dither at ``dither_hz`` (see the module docstring)."""
    stop = min(310.0, 0.9 * dither_hz)
    best = None
    for taps in range(81, MAX_FIR_TAPS + 1, 20):
        try:
            h = design_lowpass(fs, taps, 30.0 if stop > 60.0 else stop / 2, stop)
        except InputError:
            continue
        rep = fir_report(h, fs, 30.0, stop, dither_hz)
        best = taps
        if rep["stopband_attenuation_db"] >= FIR_MIN_ATTENUATION_DB:
            break
    if best is None:
        raise InputError(f"no FIR low-pass fits a {dither_hz:g} Hz dither at fs {fs:g} Hz")
    return {"dither_hz": float(dither_hz), "fir_stop_hz": float(stop), "fir_taps": int(best),
            "fir_pass_hz": 30.0 if stop > 60.0 else stop / 2}
