"""Filter design for the zero-latency demodulator, from :mod:`scipy.signal`.

Two filters, both following from settings (the defaults are the seed paper's, at fs = 4000 Hz):

* the **low-pass**: a linear-phase equiripple FIR (Parks-McClellan, :func:`scipy.signal.remez`),
  81 taps, pass 0-30 Hz, stop from 310 Hz; its delay is (taps - 1) / 2 = 40 samples = 10 ms. The taps
  are scaled to a DC gain of exactly 1 (the C core also evaluates it relative to the centre sample,
  so the absolute counter value never meets the taps' rounding);
* the **dither reference**: a causal Butterworth band-pass around the dither frequency (pass
  338-348 Hz at its -3 dB points, at least 60 dB down at the stop edges 313 and 373 Hz), as
  second-order sections. Butterworth because its zeros sit exactly at z = +1 and z = -1: the C core
  takes one z = 1 zero out and applies it as the exact integer increment of the counter, so the
  reference has exactly zero gain at DC (an elliptic or Chebyshev design of even order leaks DC by its
  stop-band level, which a counter at 2^40 turns into a huge bogus reference). The order is the
  smallest that meets the specification (:func:`scipy.signal.buttord`): 4 for the paper's edges.

Examples
--------
>>> from rlgdemod.design.filters import design_filters
>>> d = design_filters(fs=4000.0)
>>> len(d.fir_taps), d.delay_samples, d.bandpass_sos.shape
(81, 40, (4, 6))
>>> round(d.fir_report["attenuation_at_dither_db"]) >= 100
True
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from rlgdemod.lazy import lazy_module

from rlgdemod.errors import InputError
from rlgdemod.settings import FilterSettings, defaults, positive

sig = lazy_module("scipy.signal")  # imported at the first design (rlgdemod.lazy)

#: The compiled core's capacities (csrc/rlgd_types.h).
MAX_FIR_TAPS = 255
MAX_SOS_SECTIONS = 8

#: The FIR must suppress the dither at least this much, dB: an exact-but-late angle is its job.
MIN_DITHER_ATTENUATION_DB = 60.0

#: The seed paper's filter settings (eqs. 15 and 16), units in the names: from
#: :class:`rlgdemod.settings.FilterSettings`, which says each one's meaning (``dither_hz`` 343 is
#: the design's default; the demodulator finds it in the data when it is not given).
DEFAULT_FILTER_SETTINGS = defaults(FilterSettings)


@dataclass
class FilterDesign:
    """The designed filters and their figures of merit.

    Attributes
    ----------
    fs : float
        Sample rate, Hz.
    fir_taps : ndarray
        Low-pass taps h_0 .. h_{N-1}, DC gain exactly 1.
    delay_samples : int
        The low-pass's group delay, (N - 1) / 2 samples.
    bandpass_sos : ndarray
        Band-pass second-order sections, shape (sections, 6), scipy's layout.
    fir_report, bandpass_report : dict
        Ripple, attenuation and delay figures, units in the keys (see :func:`fir_report`,
        :func:`bandpass_report`).
    settings : dict
        Every filter setting used.
    """

    fs: float
    fir_taps: np.ndarray
    delay_samples: int
    bandpass_sos: np.ndarray
    fir_report: dict = field(default_factory=dict)
    bandpass_report: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)

    @property
    def delay_s(self) -> float:
        """The low-pass's delay, seconds."""
        return self.delay_samples / self.fs


def _require(cond: bool, message: str) -> None:
    if not cond:
        raise InputError(message)


def _whole(value) -> bool:
    try:
        return not isinstance(value, bool) and float(value).is_integer()
    except (TypeError, ValueError, OverflowError):
        return False


def design_lowpass(fs: float = 4000.0, fir_taps: int = 81, fir_pass_hz: float = 30.0,
                   fir_stop_hz: float = 310.0) -> np.ndarray:
    """Equiripple linear-phase FIR low-pass, DC gain exactly 1.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    fir_taps : int
        Number of taps, odd, 3 to 255; the delay is (fir_taps - 1) / 2 samples.
    fir_pass_hz, fir_stop_hz : float
        Pass-band and stop-band edges, Hz, 0 < pass < stop < fs / 2.

    Examples
    --------
    >>> h = design_lowpass(4000.0)
    >>> h.shape, round(float(h.sum()), 12)
    ((81,), 1.0)
    """
    fs = positive("fs", fs)
    fp = positive("fir_pass_hz", fir_pass_hz)
    fst = positive("fir_stop_hz", fir_stop_hz)
    if not _whole(fir_taps):
        raise InputError(f"fir_taps must be a whole number, got {fir_taps!r}")
    n = int(fir_taps)
    _require(3 <= n <= MAX_FIR_TAPS and n % 2 == 1,
             f"fir_taps must be odd, 3 to {MAX_FIR_TAPS} (the core's capacity), got {n}")
    _require(fp < fst, f"fir_pass_hz ({fp:g} Hz) must be below fir_stop_hz ({fst:g} Hz)")
    _require(fst < fs / 2, f"fir_stop_hz ({fst:g} Hz) must be below the Nyquist frequency "
             f"fs/2 = {fs / 2:g} Hz")
    cannot = (f"the FIR low-pass cannot be designed: {n} taps, pass {fp:g} Hz, stop {fst:g} Hz at "
              f"fs {fs:g} Hz (widen the transition band or change the taps)")
    try:
        h = sig.remez(n, [0.0, fp, fst, fs / 2], [1.0, 0.0], fs=fs, maxiter=100)
    except ValueError:
        raise InputError(cannot) from None
    _require(np.all(np.isfinite(h)) and h.sum() > 0.5, cannot)
    h = 0.5 * (h + h[::-1])  # exactly symmetric: exactly linear phase
    return h / h.sum()


def design_bandpass(fs: float = 4000.0, dither_hz: float = 343.0, bp_pass_width_hz: float = 10.0,
                    bp_stop_width_hz: float = 60.0, bp_pass_db: float = 3.0,
                    bp_stop_db: float = 60.0, bp_order: int | None = None) -> np.ndarray:
    """Butterworth band-pass around the dither frequency, as second-order sections.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    dither_hz : float
        Centre of the band, Hz.
    bp_pass_width_hz, bp_stop_width_hz : float
        Width of the pass band (between the ``-bp_pass_db`` points) and distance between the stop
        edges, Hz; the paper's 338-348 and 313-373 Hz are 10 and 60 around 343 Hz.
    bp_pass_db, bp_stop_db : float
        Loss allowed at the pass edges and attenuation required at the stop edges, dB.
    bp_order : int, optional
        Force the order (number of sections, 1 to 8), with the -3 dB points at the pass edges; by
        default the smallest order that meets the spec.

    Examples
    --------
    >>> sos = design_bandpass(4000.0, dither_hz=343.0)
    >>> sos.shape
    (4, 6)
    """
    fs = positive("fs", fs)
    fd = positive("dither_hz", dither_hz)
    wp = positive("bp_pass_width_hz", bp_pass_width_hz)
    ws = positive("bp_stop_width_hz", bp_stop_width_hz)
    gp = positive("bp_pass_db", bp_pass_db)
    gs = positive("bp_stop_db", bp_stop_db)
    _require(wp < ws, f"bp_pass_width_hz ({wp:g} Hz) must be less than bp_stop_width_hz ({ws:g} Hz)")
    _require(gp < gs, f"bp_pass_db ({gp:g} dB) must be less than bp_stop_db ({gs:g} dB)")
    lo_stop, hi_stop = fd - ws / 2, fd + ws / 2
    _require(lo_stop > 0, f"the dither band's lower stop edge {lo_stop:g} Hz (dither_hz {fd:g} - "
             f"bp_stop_width_hz/2) must be above 0 Hz")
    _require(hi_stop < fs / 2, f"fs {fs:g} Hz is too low for the dither band: its upper stop edge "
             f"{hi_stop:g} Hz must be below fs/2 = {fs / 2:g} Hz")
    passband = [fd - wp / 2, fd + wp / 2]
    if bp_order is None:
        try:
            order, wn = sig.buttord(passband, [lo_stop, hi_stop], gp, gs, fs=fs)
        except (ArithmeticError, ValueError):
            raise InputError(f"the band-pass cannot be designed for {gs:g} dB at the stop edges "
                             f"and {gp:g} dB at the pass edges") from None
    else:
        if not _whole(bp_order) or bp_order < 1:
            raise InputError(f"bp_order must be a whole number of sections >= 1, got {bp_order!r}")
        order = int(bp_order)
        wn = passband  # a forced order puts its -3 dB points at the pass edges
    _require(order <= MAX_SOS_SECTIONS,
             f"the band-pass specification needs a Butterworth of order {order}, more than the "
             f"core's {MAX_SOS_SECTIONS} sections: widen bp_stop_width_hz or lower bp_stop_db")
    sos = sig.butter(order, wn, btype="bandpass", fs=fs, output="sos")
    return np.ascontiguousarray(sos, dtype=np.float64)


def fir_report(taps: np.ndarray, fs: float, fir_pass_hz: float, fir_stop_hz: float,
               dither_hz: float) -> dict:
    """Figures of merit of a low-pass: pass-band ripple, stop-band attenuation, delay.

    Returns a dict with ``taps``, ``delay_samples``, ``delay_ms``, ``passband_ripple_db`` (peak
    deviation from 0 dB over 0..fir_pass_hz), ``stopband_attenuation_db`` (worst, from fir_stop_hz to
    fs/2), ``attenuation_at_dither_db`` and ``dc_gain``.
    """
    f = np.linspace(0.0, fs / 2, 8193)
    _, resp = sig.freqz(taps, worN=f, fs=fs)
    mag = np.abs(resp)
    db = 20 * np.log10(np.maximum(mag, 1e-300))
    passband = f <= fir_pass_hz
    stop = f >= fir_stop_hz
    _, at_dither = sig.freqz(taps, worN=[dither_hz], fs=fs)
    delay = (len(taps) - 1) // 2
    return {
        "taps": int(len(taps)),
        "delay_samples": int(delay),
        "delay_ms": 1e3 * delay / fs,
        "passband_ripple_db": float(np.max(np.abs(db[passband]))),
        "stopband_attenuation_db": float(-np.max(db[stop])),
        "attenuation_at_dither_db": float(-20 * np.log10(max(abs(at_dither[0]), 1e-300))),
        "dc_gain": float(np.sum(taps)),
    }


def bandpass_report(sos: np.ndarray, fs: float, dither_hz: float, bp_pass_width_hz: float,
                    bp_stop_width_hz: float) -> dict:
    """Figures of merit of the dither reference band-pass.

    Returns a dict with ``order`` (sections), ``gain_at_dither_db``, ``loss_at_pass_edges_db``
    (worst), ``attenuation_at_stop_edges_db`` (worst), ``group_delay_at_dither_ms`` and
    ``group_delay_at_dither_samples``.
    """
    edges_p = [dither_hz - bp_pass_width_hz / 2, dither_hz + bp_pass_width_hz / 2]
    edges_s = [dither_hz - bp_stop_width_hz / 2, dither_hz + bp_stop_width_hz / 2]
    _, h = sig.sosfreqz(sos, worN=[dither_hz] + edges_p + edges_s, fs=fs)
    db = 20 * np.log10(np.maximum(np.abs(h), 1e-300))
    # Group delay at the dither frequency, from the phase slope over +-0.01 Hz.
    df = 0.01
    _, hh = sig.sosfreqz(sos, worN=[dither_hz - df, dither_hz + df], fs=fs)
    dphi = np.angle(hh[1] / hh[0])
    gd_s = -dphi / (2 * np.pi * 2 * df)
    return {
        "order": int(sos.shape[0]),
        "gain_at_dither_db": float(db[0]),
        "loss_at_pass_edges_db": float(-min(db[1], db[2])),
        "attenuation_at_stop_edges_db": float(-max(db[3], db[4])),
        "group_delay_at_dither_ms": float(1e3 * gd_s),
        "group_delay_at_dither_samples": float(gd_s * fs),
    }


def design_filters(fs: float = 4000.0, **settings) -> FilterDesign:
    """Design both filters from settings (see ``DEFAULT_FILTER_SETTINGS``) and report on them.

    Raises :class:`~rlgdemod.errors.InputError` for an unknown setting or one that cannot be met,
    naming it. The FIR's stop edge must lie below the dither frequency, or it would not remove it.

    Examples
    --------
    >>> d = design_filters(fs=4000.0, dither_hz=420.0, fir_stop_hz=380.0)
    >>> d.settings["dither_hz"], d.delay_samples
    (420.0, 40)
    """
    try:
        d = _design_cached(float(fs), tuple(sorted(settings.items())))
    except TypeError:  # an unhashable setting value: design it uncached, to report what is wrong
        return _design(fs, settings)
    # The caller gets its own arrays and dicts: the cached design stays as it was made.
    return replace(d, fir_taps=d.fir_taps.copy(), bandpass_sos=d.bandpass_sos.copy(),
                   fir_report=dict(d.fir_report), bandpass_report=dict(d.bandpass_report),
                   settings=dict(d.settings))


@lru_cache(maxsize=64)
def _design_cached(fs: float, items: tuple) -> FilterDesign:
    # Designs are deterministic, so demodulating many records or axes designs each filter once.
    return _design(fs, dict(items))


def _design(fs, settings: dict) -> FilterDesign:
    unknown = sorted(set(settings) - set(DEFAULT_FILTER_SETTINGS))
    if unknown:
        raise InputError(f"unknown filter setting(s) {', '.join(unknown)}; valid: "
                         f"{', '.join(DEFAULT_FILTER_SETTINGS)}")
    s = dict(DEFAULT_FILTER_SETTINGS)
    s.update(settings)
    fs = positive("fs", fs)
    s["dither_hz"] = positive("dither_hz", s["dither_hz"])
    _require(s["dither_hz"] < fs / 2, f"dither_hz ({s['dither_hz']:g} Hz) must be below the Nyquist "
             f"frequency fs/2 = {fs / 2:g} Hz (fs {fs:g} Hz is too low for this dither)")
    s["fir_stop_hz"] = positive("fir_stop_hz", s["fir_stop_hz"])
    _require(float(s["fir_stop_hz"]) < s["dither_hz"],
             f"fir_stop_hz ({float(s['fir_stop_hz']):g} Hz) must be below dither_hz "
             f"({s['dither_hz']:g} Hz), or the low-pass would not remove the dither")
    taps = design_lowpass(fs, s["fir_taps"], s["fir_pass_hz"], s["fir_stop_hz"])
    sos = design_bandpass(fs, s["dither_hz"], s["bp_pass_width_hz"], s["bp_stop_width_hz"],
                          s["bp_pass_db"], s["bp_stop_db"], s["bp_order"])
    report = fir_report(taps, fs, float(s["fir_pass_hz"]), s["fir_stop_hz"], s["dither_hz"])
    _require(report["attenuation_at_dither_db"] >= MIN_DITHER_ATTENUATION_DB,
             f"the FIR low-pass ({len(taps)} taps, stop from {s['fir_stop_hz']:g} Hz) attenuates "
             f"the dither at {s['dither_hz']:g} Hz by only {report['attenuation_at_dither_db']:.1f} "
             f"dB; at least {MIN_DITHER_ATTENUATION_DB:g} dB are needed (more taps, or a lower "
             f"fir_stop_hz)")
    s["fir_taps"] = int(len(taps))
    s["bp_order"] = int(sos.shape[0])
    for k in ("fir_pass_hz", "fir_stop_hz", "bp_pass_width_hz", "bp_stop_width_hz", "bp_pass_db",
              "bp_stop_db"):
        s[k] = float(s[k])
    return FilterDesign(
        fs=fs, fir_taps=taps, delay_samples=(len(taps) - 1) // 2, bandpass_sos=sos,
        fir_report=report,
        bandpass_report=bandpass_report(sos, fs, s["dither_hz"], s["bp_pass_width_hz"],
                                        s["bp_stop_width_hz"]),
        settings=s)
