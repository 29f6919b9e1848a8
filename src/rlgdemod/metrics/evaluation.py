"""Quality metrics of a demodulated ring laser gyro record.

:func:`evaluate` judges a :class:`~rlgdemod.result.DemodResult` (or anything with the same
attributes) in two ways:

* **Against the time-aligned FIR** (the seed paper's own yardstick, no truth needed). The FIR output
  ``fir[k]`` is the low-passed angle of sample ``k - delay``, so ``fir[k + delay]`` is the exact
  low-passed angle of sample ``k``: the *aligned FIR*. The stripping error is
  ``stripped[k] - fir[k + D]``; the D-sample cumulative increment error (the paper's 10 ms increment
  at 4 kHz) is ``(stripped[k] - stripped[k - D]) - (fir[k + D] - fir[k])``; the zero-lag error is
  ``zero_lag[k] - fir[k + D]``.
* **Against a known truth** (simulation or turntable): RMS and max-abs error of ``zero_lag``,
  ``stripped`` and the (delayed) ``fir``; the drift of the zero-lag error; the measured lag of
  ``zero_lag`` and ``fir``; the residual dither at the dither frequency (needs the raw ``counts``).

and, with or without truth, the overlapping Allan deviation of the output rate with the angle random
walk read off at tau = 1 s.

:func:`rlgdemod.metrics.table.format_table` prints the result as a plain text table;
:func:`rlgdemod.metrics.kernels.oadev` is the Allan deviation on its own. Everything is pure NumPy; all angles are in pulses unless a name says otherwise.

Units. Angles: pulses and arcsec (``pulse_arcsec`` arcsec per pulse, 0.466 for the seed's gyro).
Rates: deg/h, which is numerically the same as arcsec/s. Angle random walk: deg/sqrt(h). Every key
of the returned dict ends in its unit (``_pulses``, ``_arcsec``, ``_samples``, ``_ms``, ``_s``,
``_hz``, ``_db``, ``_deg_per_h``, ``_deg_per_sqrt_h``); the few keys without one are counts
(``n_...``), names or notes.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.metrics.inputs import as_angles, per_axis, settings_dither_hz
from rlgdemod.metrics.gaps import gap_starts, merged, without
from rlgdemod.metrics.kernels import (block_difference, increment_error, lag_from_misfit,
                                      lag_misfit, oadev, oadev_m_grid, spread_and_peak,
                                      spreads_and_peaks, too_short_for_lag)
from rlgdemod.metrics.passes import Passes
from rlgdemod.metrics.spectra import amplitude_spectra

__all__ = ["evaluate", "evaluate_with_curves", "default_settle_s", "gap_starts",
           "MIN_EVAL_SAMPLES"]

#: Samples that must remain for the FIR comparison after settling and the ``2 * delay`` samples it
#: loses (``delay`` at each end of the increment error).
MIN_EVAL_SAMPLES = 64

#: Shortest default settling span, s.
MIN_SETTLE_S = 0.25

#: Default half-width of the lag search when ``2 * delay`` is smaller, samples.
DEFAULT_MAX_LAG_SAMPLES = 100

#: Length of one spectrum segment for the residual dither, s (1 Hz resolution).
SPECTRUM_SEGMENT_S = 1.0

#: Half-width of the band searched around a given dither frequency, Hz (the dither loop's range).
DITHER_SEARCH_HZ = 10.0

#: Lowest frequency of the search for the dither peak when no frequency is given, Hz.
DITHER_MIN_HZ = 20.0

#: Window of the drift metric at each end of the settled record, s.
DRIFT_WINDOW_S = 1.0

#: The tau at which the angle random walk is read off, s.
ARW_TAU_S = 1.0


def default_settle_s(fs: float, delay: int) -> float:
    """Default settling span: ``max(0.25 s, 4 * delay / fs)``.

    The FIR needs ``2 * delay`` samples to fill its delay line; the Kalman stripper's gains need a
    few tenths of a second to converge from their initial covariance. The span is skipped at the
    start of every metric.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    delay : int
        FIR group delay, samples.

    Returns
    -------
    float
        Settling span, s.

    Examples
    --------
    >>> default_settle_s(4000.0, 40)
    0.25
    >>> default_settle_s(1000.0, 100)
    0.4
    """
    return max(MIN_SETTLE_S, 4.0 * delay / fs)


# --------------------------------------------------------------------------------------------------
# the building blocks


def _f(x: float) -> float | None:
    """A JSON-safe float: None for NaN or infinity."""
    x = float(x)
    return x if math.isfinite(x) else None


def _err_stats(e, prefix: str, stat: str, pulse_arcsec: float) -> dict:
    """``{prefix}_{stat}_pulses`` etc.: std or rms, and max abs, in pulses and arcsec (``e``: the
    error, or its ``(spread, peak)`` from :func:`spreads_and_peaks`)."""
    spread, peak = e if isinstance(e, tuple) else spread_and_peak(e, stat)
    return {
        f"{prefix}_{stat}_pulses": spread,
        f"{prefix}_{stat}_arcsec": spread * pulse_arcsec,
        f"{prefix}_max_abs_pulses": peak,
        f"{prefix}_max_abs_arcsec": peak * pulse_arcsec,
    }


# --------------------------------------------------------------------------------------------------
# one axis


def _vs_fir(zl, fir, st, d, s0, fs, pa, notes, gaps=()) -> dict:
    n = zl.size
    stop = n - d
    if len(gaps):
        # fir[k + D] is the angle of sample number numbers[k + D] - D: sample k's only when no
        # samples are missing in between; the pairs a gap spoils (k in [j - D, j) for a gap before
        # the given sample j) are left out, and for the increments those within D either side
        spoilt = merged((int(j) - d, int(j)) for j in gaps)
        pairs = {"strip_err": without(st, s0, stop, spoilt),
                 "zero_lag_err": without(zl, s0, stop, spoilt)}
        ref = without(fir, s0 + d, n, [(a + d, b + d) for a, b in spoilt])
        stats = spreads_and_peaks(pairs, ref, "std")
        n_pairs = pairs["zero_lag_err"].size
        notes.append(f"{len(gaps)} gaps in the samples (sample numbers): the FIR comparison "
                     f"leaves out the {stop - s0 - n_pairs} pairs of samples a gap lies between")
    else:
        # the stripping and zero-lag errors in one pass (the aligned FIR read once)
        stats = spreads_and_peaks({"strip_err": st[s0:stop], "zero_lag_err": zl[s0:stop]},
                                  fir[s0 + d:n], "std")
        n_pairs = stop - s0
    out = {"n_samples": int(n_pairs)}
    out.update(_err_stats(stats["strip_err"], "strip_err", "std", pa))
    out["increment_window_samples"] = int(d)
    out["increment_window_ms"] = 1000.0 * d / fs
    inc = increment_error(st, fir, d, s0)
    if len(gaps):  # increment k spans k - D .. k + D
        inc = without(inc, 0, inc.size, merged((int(j) - 2 * d - s0, int(j) - s0)
                                              for j in gaps))
    out["increment_n_samples"] = int(inc.size)
    out.update(_err_stats(inc, "increment_err", "std", pa))
    out.update(_err_stats(stats["zero_lag_err"], "zero_lag_err", "std", pa))
    if d == 0:
        notes.append("FIR delay 0: the increment error is zero by construction")
    return out


def _vs_truth(zl, fir, st, truth, d, s0, fs, pa, max_lag, notes, curves=None) -> dict:
    n = zl.size
    out: dict[str, Any] = {"n_samples": int(n - s0)}
    e_zl = block_difference(zl[s0:], truth[s0:])
    # the three errors in one pass (the truth read once)
    stats = spreads_and_peaks({"zero_lag_err": zl[s0:], "stripped_err": st[s0:],
                               "fir_err": fir[s0:]}, truth[s0:], "rms")
    for key, value in stats.items():
        out.update(_err_stats(value, key, "rms", pa))

    w = min(int(round(DRIFT_WINDOW_S * fs)), e_zl.size // 2)
    drift = float(np.mean(e_zl[-w:]) - np.mean(e_zl[:w]))
    out["drift_window_s"] = w / fs
    out["zero_lag_drift_pulses"] = drift
    out["zero_lag_drift_arcsec"] = drift * pa
    if w < round(DRIFT_WINDOW_S * fs):
        notes.append(f"drift over windows of {w / fs:.3g} s, not {DRIFT_WINDOW_S:g} s: settled "
                     f"record of only {e_zl.size / fs:.3g} s")

    out["lag_search_samples"] = int(max_lag)
    shifts, misfit = lag_misfit({"zero_lag": zl, "fir": fir}, truth, s0, max_lag)
    if curves is not None:
        curves["lag"] = {"reference": "truth", "shifts": shifts, "variance_pulses2": misfit}
    for name in ("zero_lag", "fir"):
        if misfit is None:
            lag, why = None, too_short_for_lag(n, s0, max_lag)
        else:
            lag, why = lag_from_misfit(shifts, misfit[name])
        out[f"{name}_lag_samples"] = lag
        out[f"{name}_lag_ms"] = None if lag is None else 1000.0 * lag / fs
        if why is not None:
            notes.append(f"{name} lag undefined: {why}")
    return out


def _dither_spectra(zl, fir, st, counts, truth, d, s0, fs) -> tuple[list[tuple], str, list]:
    """The residual dither's spectra as passes: ``([(sources, ref, fs, seg_len), ...], reference,
    output names)``, each tuple :func:`amplitude_spectra`'s arguments for half the signals (two
    passes of two spectra, each reading the reference: on two threads, not one pass of four)."""
    n = zl.size
    if truth is not None:
        ref, stop, reference = truth[s0:], n, "truth"
        outputs = {"zero_lag": zl, "stripped": st, "fir": fir}
    else:
        ref, stop, reference = fir[s0 + d:n], n - d, "aligned_fir"
        outputs = {"zero_lag": zl, "stripped": st}
    seg_len = min(stop - s0, int(round(SPECTRUM_SEGMENT_S * fs)))
    sources = list({"raw": counts[s0:stop],
                    **{name: x[s0:stop] for name, x in outputs.items()}}.items())
    half = (len(sources) + 1) // 2
    return ([(dict(part), ref, fs, seg_len) for part in (sources[:half], sources[half:])],
            reference, list(outputs))


def _dither_from(spectra_parts: list, seg_len: int, reference: str, outputs: list, fs, pa,
                 dither_hz, source, notes, curves=None) -> dict:
    """The ``dither`` group from :func:`_dither_spectra`'s passes' results."""
    freqs = spectra_parts[0][0]
    spectra = {name: a for _, amps in spectra_parts for name, a in amps.items()}
    a_raw = spectra["raw"]
    amplitudes = {"raw": a_raw}
    if curves is not None:
        curves["spectrum"] = {"reference": "truth" if reference == "truth" else "aligned FIR",
                              "seg_len": seg_len, "freq_hz": freqs,
                              "amplitude_pulses": amplitudes}
    if dither_hz is None:
        band = (freqs >= DITHER_MIN_HZ) & (freqs <= 0.98 * fs / 2)
        source = "spectral_peak"
    else:
        band = np.abs(freqs - dither_hz) <= max(DITHER_SEARCH_HZ, 2.0 * fs / seg_len)
    out: dict[str, Any] = {"reference": reference, "nominal_dither_hz": dither_hz,
                           "dither_hz_source": source, "spectrum_resolution_hz": fs / seg_len}
    if not band.any():
        notes.append(f"residual dither: no spectrum bins near {dither_hz} Hz (fs {fs:g} Hz)")
        return out
    idx = np.flatnonzero(band)
    i = int(idx[np.argmax(a_raw[idx])])
    out["dither_peak_hz"] = float(freqs[i])
    out["raw_dither_amplitude_pulses"] = float(a_raw[i])
    out["raw_dither_amplitude_arcsec"] = float(a_raw[i]) * pa
    for name in outputs:
        amplitudes[name] = spectra[name]
        a = float(amplitudes[name][i])
        out[f"{name}_residual_amplitude_pulses"] = a
        out[f"{name}_residual_amplitude_arcsec"] = a * pa
        db = 20.0 * math.log10(a / a_raw[i]) if a > 0 and a_raw[i] > 0 else float("nan")
        out[f"{name}_residual_dither_db"] = _f(db)
        if not math.isfinite(db):
            notes.append(f"{name} residual dither: undefined (amplitude {a:g} pulses, raw "
                         f"{float(a_raw[i]):g} pulses at {float(freqs[i]):.2f} Hz)")
    return out


class _Then:
    """Passes' results joined by a function when asked for: ``result()`` is
    ``then([f.result() for f in futures])``."""

    def __init__(self, futures: list, then):
        self._futures, self._then = futures, then

    def result(self):
        return self._then([f.result() for f in self._futures])


def _error_stats(entry: dict) -> dict:
    """``(std or rms, max abs)`` in pulses of the errors the figures show too ("vs_fir.strip_err",
    "vs_truth.fir_err", ...): the metrics' own numbers, for the figures not to compute again."""
    out = {}
    for group, stat, keys in (("vs_fir", "std", ("strip_err", "increment_err", "zero_lag_err")),
                              ("vs_truth", "rms", ("zero_lag_err", "stripped_err", "fir_err"))):
        for key in keys if group in entry else ():
            out[f"{group}.{key}"] = (entry[group][f"{key}_{stat}_pulses"],
                                     entry[group][f"{key}_max_abs_pulses"])
    return out


def _allan_signals(zl, fir, truth, s0, fs) -> tuple[dict, np.ndarray, int]:
    """The signals whose Allan deviation is reported (settled), their averaging factors and the
    factor of the ARW's tau."""
    m1 = int(round(ARW_TAU_S * fs))
    signals = {"zero_lag": zl[s0:], "fir": fir[s0:]}
    if truth is not None:
        signals["zero_lag_err"] = block_difference(zl[s0:], truth[s0:])
    return signals, oadev_m_grid(signals["zero_lag"].size, m1), m1


def _allan(sigmas: dict, ms: np.ndarray, m1: int, n: int, fs, pa, notes, curves=None) -> dict:
    """The ``allan`` group from each signal's Allan deviation on ``ms`` (``n`` settled
    samples)."""
    out: dict[str, Any] = {"tau_s": (ms / fs).tolist()}
    have_arw = m1 in set(ms.tolist())
    if curves is not None:
        curves["allan"] = {"m": ms, "pulse_arcsec": pa, "oadev_deg_per_h": sigmas}
    for name, sig in sigmas.items():
        out[f"{name}_oadev_deg_per_h"] = [float(v) for v in sig]
        if have_arw:
            s1 = float(sig[int(np.flatnonzero(ms == m1)[0])])
            out[f"{name}_arw_deg_per_sqrt_h"] = s1 * math.sqrt(m1 / fs / 3600.0)
        else:
            out[f"{name}_arw_deg_per_sqrt_h"] = None
    out["arw_tau_s"] = m1 / fs if have_arw else None
    if not have_arw:
        notes.append(f"ARW: needs at least {2 * m1 + 2} settled samples for tau = {ARW_TAU_S:g} s, "
                     f"have {n}")
    elif n / fs < 10 * ARW_TAU_S:
        notes.append(f"ARW read from only {n / fs:.3g} s of settled record: few averages at "
                     f"tau = {ARW_TAU_S:g} s")
    return out


# --------------------------------------------------------------------------------------------------
# the public entry points


def evaluate(output: Any, truth: Any = None, fs: float | None = None, *, counts: Any = None,
             pulse_arcsec: float = 0.466, settle_s: float | None = None,
             dither_hz: float | list | None = None, max_lag_samples: int | None = None,
             sample_numbers: Any = None) -> dict:
    """Quality metrics of a demodulated record, with units in every key.

    Parameters
    ----------
    output : DemodResult or object
        Anything with ``zero_lag``, ``fir``, ``stripped`` (pulses, shape ``(n,)`` or
        ``(n, axes)``), ``delay`` (samples) and ``fs`` (Hz; may be absent if ``fs`` is given);
        ``method`` and ``settings`` (a list with one dict per axis) are used when present.
    truth : array_like, optional
        True angle, pulses, same shape as the output. Enables the ``vs_truth`` group and the
        Allan deviation of the zero-lag error.
    fs : float, optional
        Sample rate, Hz, when ``output`` has none. If both are given they must agree.
    counts : array_like, optional
        The raw counter angle (the demodulator's input), pulses, same shape. Enables the residual
        dither (``dither`` group): against ``truth`` if given, else against the aligned FIR.
    pulse_arcsec : float, optional
        Angle of one pulse, arcsec (default 0.466).
    settle_s : float, optional
        Span skipped at the start of every metric, s; default :func:`default_settle_s`,
        ``max(0.25 s, 4 * delay / fs)`` (the FIR's delay line fills and the stripper converges).
    dither_hz : float or sequence of float, optional
        Dither frequency per axis, Hz. Default: ``output.settings[axis]["dither_hz"]``, else the
        strongest spectral peak above 20 Hz of the raw dither. The amplitude is read at the
        strongest peak within +-10 Hz of the given frequency.
    max_lag_samples : int, optional
        Half-width of the lag search, samples; default ``max(100, 2 * delay)``.
    sample_numbers : array_like of int, optional
        Each sample's number, for a record with missing samples (default
        ``output.sample_numbers``): ``vs_fir`` then leaves out the pairs a gap lies between
        (``fir[k + D]`` is sample ``k``'s angle only without one), a note says how many; the other
        metrics take the given samples as evenly spaced.

    Returns
    -------
    dict
        JSON-serialisable (floats, ints, strings, lists, None; never NaN). Top level:
        ``method``, ``n_axes``, ``n_samples``, ``duration_s``, ``fs_hz``, ``pulse_arcsec``
        (arcsec per pulse), ``fir_delay_samples``, ``fir_delay_ms``, ``settle_samples``,
        ``settle_s`` and ``axes``: a
        list with one dict per axis (one entry for a 1-D output), each holding ``axis`` (index),
        ``notes`` (list of str: what was omitted and why) and the groups:

        ``vs_fir`` (always), over samples ``settle .. n - delay``:
            ``n_samples``; ``strip_err_std_pulses|arcsec``, ``strip_err_max_abs_pulses|arcsec``
            (``stripped[k] - fir[k + D]``); ``increment_window_samples|ms`` (= D),
            ``increment_n_samples``, ``increment_err_std_pulses|arcsec``,
            ``increment_err_max_abs_pulses|arcsec``
            (``(stripped[k] - stripped[k-D]) - (fir[k+D] - fir[k])``, k from ``settle + D``);
            ``zero_lag_err_std_pulses|arcsec``, ``zero_lag_err_max_abs_pulses|arcsec``
            (``zero_lag[k] - fir[k + D]``).
        ``vs_truth`` (with ``truth``), over samples ``settle .. n``:
            ``n_samples``; ``{zero_lag,stripped,fir}_err_rms_pulses|arcsec`` and
            ``..._err_max_abs_pulses|arcsec`` (the fir as output, i.e. delayed);
            ``drift_window_s``, ``zero_lag_drift_pulses|arcsec`` (mean zero-lag error over the
            last window minus over the first; 1 s windows, or half the settled record if shorter);
            ``lag_search_samples``, ``zero_lag_lag_samples|ms``, ``fir_lag_samples|ms``: the shift
            (positive = late) minimising the RMS of ``x[k] - truth[k - shift]`` after removing its
            mean (so a constant offset is not read as a lag), refined by a parabola; None, with a
            note, when the search's RMS curve is flatter than its minimum (a static record, or a
            pure ramp, where offset and lag cannot be told apart) or the minimum is at the edge.
            A truth periodic within the search range makes the lag ambiguous: use motion that is
            not, e.g. a ramp plus a sine.
        ``dither`` (with ``counts``):
            ``reference`` ("truth" or "aligned_fir"), ``nominal_dither_hz`` (the centre of the
            search, None when searched over the whole spectrum), ``dither_hz_source``
            ("argument", "settings", "spectral_peak"), ``spectrum_resolution_hz``,
            ``dither_peak_hz``, ``raw_dither_amplitude_pulses|arcsec`` (of counts - reference),
            ``{zero_lag,stripped[,fir]}_residual_amplitude_pulses|arcsec`` and
            ``..._residual_dither_db`` = 20 log10(A_err / A_raw) at the peak (negative: below the
            raw dither). Amplitude spectra: 1 s Hann segments, averaged. A residual at the noise
            floor reads as the floor (an upper bound).
        ``allan`` (always):
            ``tau_s`` (list, octave-spaced: ``2**k / fs``, plus exactly 1 s);
            ``zero_lag_oadev_deg_per_h``, ``fir_oadev_deg_per_h`` and, with ``truth``,
            ``zero_lag_err_oadev_deg_per_h`` (lists: overlapping Allan deviation of the rate,
            deg/h = arcsec/s); ``..._arw_deg_per_sqrt_h`` = sigma(1 s) * sqrt(1 s in h)
            = sigma(1 s) / 60; ``arw_tau_s``. None when the settled record is under ~2 s.
            White angle noise sigma_theta (quantisation, stripping error) still adds about
            sqrt(3) sigma_theta / tau at 1 s, so the zero-lag ARW reads above the fir's.

    Raises
    ------
    InputError
        Missing attributes, shapes that do not match (the message gives both), non-finite
        values (the message names the array, first sample and axis), or a record shorter than
        ``settle + 2 * delay + 64`` samples (the message says how many are needed).

    Examples
    --------
    A perfect zero-lag output and an FIR exactly ``delay`` samples late, on a ramp plus a sine:

    >>> import numpy as np
    >>> from rlgdemod.result import DemodResult
    >>> fs, d = 4000.0, 40
    >>> k = np.arange(8000)
    >>> def angle(k):  # pulses
    ...     return 0.5 * k + 200.0 * np.sin(2 * np.pi * 2.0 * k / fs)
    >>> truth = angle(k)
    >>> out = DemodResult(zero_lag=truth.copy(), fir=angle(k - d), stripped=truth + 0.25,
    ...                   gains=np.zeros((k.size, 2)), fs=fs, delay=d, method="kalman")
    >>> m = evaluate(out, truth)
    >>> m["settle_s"], m["fir_delay_ms"]
    (0.25, 10.0)
    >>> ax = m["axes"][0]
    >>> vf = ax["vs_fir"]
    >>> round(vf["strip_err_max_abs_pulses"], 9), vf["increment_err_max_abs_pulses"]
    (0.25, 0.0)
    >>> vt = ax["vs_truth"]
    >>> round(vt["fir_lag_samples"], 3), abs(vt["zero_lag_lag_samples"]) < 1e-3
    (40.0, True)
    >>> from rlgdemod.metrics.table import format_table
    >>> print(format_table(m).splitlines()[0])
    rlgdemod evaluate: method kalman, 1 axis, 8000 samples = 2 s at 4000 Hz
    """
    return evaluate_with_curves(output, truth, fs, counts=counts, pulse_arcsec=pulse_arcsec,
                                 settle_s=settle_s, dither_hz=dither_hz,
                                 max_lag_samples=max_lag_samples,
                                 sample_numbers=sample_numbers)[0]


def evaluate_with_curves(output: Any, truth: Any = None, fs: float | None = None, *,
                          counts: Any = None, pulse_arcsec: float = 0.466,
                          settle_s: float | None = None, dither_hz: float | list | None = None,
                          max_lag_samples: int | None = None, sample_numbers: Any = None,
                          gaps: Any = None) -> tuple[dict, list[dict]]:
    """:func:`evaluate`, and per axis the curves its numbers were read from.

    ``gaps``: instead of ``sample_numbers``, the indices of the samples after each gap
    (:func:`gap_starts`), for a record whose numbers are not held whole (the report's).

    For the report, whose figures draw these curves: computed once, not again for the figures.
    Each axis's dict holds ``settle`` and ``max_lag`` (samples), ``stats`` ("vs_fir.strip_err" and
    the like -> the error's ``(std or rms, max abs)``, pulses) and, when computed: ``lag`` (with a
    truth: ``shifts`` and ``variance_pulses2``, name -> the misfit of :func:`lag_misfit`),
    ``spectrum`` (with counts: ``freq_hz``, ``seg_len``, ``reference`` and
    ``amplitude_pulses``, name -> the amplitude spectrum) and ``allan`` (``m``, ``pulse_arcsec``
    and ``oadev_deg_per_h``, name -> the Allan deviation on those m).
    """
    for attr in ("zero_lag", "fir", "stripped", "delay"):
        if not hasattr(output, attr):
            raise InputError(f"output has no attribute '{attr}' (expected a DemodResult)")
    zl = as_angles("zero_lag", output.zero_lag)
    shape = zl.shape
    fir = as_angles("fir", output.fir, shape)
    st = as_angles("stripped", output.stripped, shape)
    tr = None if truth is None else as_angles("truth", truth, shape)
    ct = None if counts is None else as_angles("counts", counts, shape)

    own_fs = getattr(output, "fs", None)
    if fs is None:
        fs = own_fs
    elif own_fs is not None and not math.isclose(float(fs), float(own_fs), rel_tol=1e-9):
        raise InputError(f"fs = {fs} Hz given, but the output says {own_fs} Hz")
    if fs is None:
        raise InputError("no sample rate: the output has no fs; pass fs (Hz)")
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0):
        raise InputError(f"fs must be a positive number of Hz, got {fs}")
    delay = output.delay
    if isinstance(delay, (float, np.floating)) and float(delay).is_integer():
        delay = int(delay)
    if not isinstance(delay, (int, np.integer)) or isinstance(delay, bool) or delay < 0:
        raise InputError(f"delay must be a non-negative whole number of samples, got {delay!r}")
    delay = int(delay)
    pa = float(pulse_arcsec)
    if not (math.isfinite(pa) and pa > 0):
        raise InputError(f"pulse_arcsec must be a positive number of arcsec, got {pulse_arcsec}")

    if settle_s is None:
        settle_s = default_settle_s(fs, delay)
    settle_s = float(settle_s)
    if not (math.isfinite(settle_s) and settle_s >= 0):
        raise InputError(f"settle_s must be >= 0 s, got {settle_s}")
    s0 = int(math.ceil(settle_s * fs - 1e-9))
    n = shape[0]
    need = s0 + 2 * delay + MIN_EVAL_SAMPLES
    if n < need:
        raise InputError(f"record too short for the metrics: {n} samples, need at least {need} "
                         f"(settling {s0} + 2 x FIR delay {delay} + {MIN_EVAL_SAMPLES}); a shorter "
                         f"settle_s lowers the need")
    if max_lag_samples is None:
        max_lag = max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay)
    else:
        max_lag = int(max_lag_samples)
        if max_lag < 1:
            raise InputError(f"max_lag_samples must be >= 1, got {max_lag_samples}")

    if gaps is None:
        numbers = getattr(output, "sample_numbers", None) if sample_numbers is None \
            else sample_numbers
        if numbers is not None and np.shape(numbers)[:1] != shape[:1]:
            raise InputError(f"sample_numbers has shape {np.shape(numbers)}, the output "
                             f"{shape[0]} samples: one number per sample")
        gaps = gap_starts(numbers)
    gaps = np.asarray(gaps, dtype=np.int64).reshape(-1)
    two_d = zl.ndim == 2
    n_axes = shape[1] if two_d else 1
    settings = getattr(output, "settings", None)
    given = per_axis(dither_hz, n_axes, "dither_hz")

    def col(a, j):
        return None if a is None else (a[:, j] if two_d else a)

    # the passes over the record on two threads (rlgdemod.metrics.passes): the same numbers
    with Passes() as passes:
        # every pass of every gyro submitted first (the longest first), then gathered in order
        pending = []
        for j in range(n_axes):
            zj, fj, sj, tj, cj = col(zl, j), col(fir, j), col(st, j), col(tr, j), col(ct, j)
            fd, source = None, None
            if cj is not None:
                fd, source = given[j], "argument"
                if fd is None:
                    fd, source = settings_dither_hz(settings, j), "settings"
                if fd is not None:
                    fd = float(fd)
                    if not (math.isfinite(fd) and fd > 0):
                        raise InputError(f"dither_hz must be a positive number of Hz, got {fd}")
            # each pass its own notes and curves, joined in the groups' order when gathered
            groups = ("vs_fir", "vs_truth", "dither")
            part = {"notes": {g: [] for g in groups}, "curves": {g: {} for g in groups}}
            notes, curves_j = part["notes"], part["curves"]
            if cj is not None:
                specs, reference, names = _dither_spectra(zj, fj, sj, cj, tj, delay, s0, fs)
                part["dither"] = _Then([passes.submit(amplitude_spectra, *a) for a in specs],
                                       partial(_dither_from, seg_len=specs[0][3],
                                               reference=reference, outputs=names, fs=fs, pa=pa,
                                               dither_hz=fd, source=source,
                                               notes=notes["dither"],
                                               curves=curves_j["dither"]))
            if tj is not None:
                part["vs_truth"] = passes.submit(_vs_truth, zj, fj, sj, tj, delay, s0, fs, pa,
                                                 max_lag, notes["vs_truth"], curves_j["vs_truth"])
            signals, ms, m1 = _allan_signals(zj, fj, tj, s0, fs)
            allan = partial(oadev, fs=fs, pulse_arcsec=pa, m=ms)
            part["allan"] = ({name: passes.submit(allan, x)
                              for name, x in signals.items()}, ms, m1, signals["zero_lag"].size)
            part["vs_fir"] = passes.submit(_vs_fir, zj, fj, sj, delay, s0, fs, pa,
                                           notes["vs_fir"], gaps)
            pending.append(part)
        axes, curves = [], []
        for j, part in enumerate(pending):
            notes, entry = [], {"axis": j}
            axis_curves: dict[str, Any] = {"settle": s0, "max_lag": max_lag}
            for group, missing in (("vs_fir", ""), ("vs_truth", "no truth: vs_truth metrics "
                                   "omitted"), ("dither", "no raw counts: residual dither omitted")):
                if group in part:
                    entry[group] = part[group].result()
                    notes += part["notes"][group]
                    axis_curves.update(part["curves"][group])
                else:
                    notes.append(missing)
            futures, ms, m1, n_settled = part["allan"]
            sigmas = {name: f.result()[1] for name, f in futures.items()}
            entry["allan"] = _allan(sigmas, ms, m1, n_settled, fs, pa, notes, axis_curves)
            axis_curves["stats"] = _error_stats(entry)
            entry["notes"] = notes
            axes.append(entry)
            curves.append(axis_curves)

    metrics = {
        "method": str(getattr(output, "method", "unknown")),
        "n_axes": int(n_axes),
        "n_samples": int(n),
        "duration_s": n / fs,
        "fs_hz": fs,
        "pulse_arcsec": pa,
        "fir_delay_samples": delay,
        "fir_delay_ms": 1000.0 * delay / fs,
        "settle_samples": s0,
        "settle_s": s0 / fs,
        "axes": axes,
    }
    return metrics, curves


