"""What each figure of the report shows, computed with NumPy alone (no matplotlib needed).

``figure_data_<name>(a)`` computes everything figure ``<name>`` of :mod:`rlgdemod.viz.figures`
shows (a dict of arrays and numbers, angles in pulses) from one gyro of a record, an
:class:`GyroData` (:func:`gyro_data` makes one): every number from every sample, each series over
time thinned for drawing as it is read (:mod:`rlgdemod.viz.thinning`: the min and max of each of
1000 spans, each at its own time; a series of up to 20000 samples whole), so that a record of any
length, in memory or on disk (its arrays :class:`~rlgdemod.metrics.kernels.Blocks`, read a block
at a time), is drawn in bounded memory. ``compare_data_<name>(gyros)`` does the same for the
figures that overlay several methods (records in memory). The numbers follow
:func:`rlgdemod.metrics.evaluate` exactly (same settling span, same aligned FIR, same spectrum,
Allan deviation and lag search, from :mod:`rlgdemod.metrics.kernels`), so each figure can be
checked against its metrics table: e.g. ``figure_data_strip_error(a)["std_pulses"]`` is the
table's ``strip_err_std``.

Why this module is long (about 660 lines): it is one table, what each figure shows, one short
``figure_data_<name>`` or ``compare_data_<name>`` per figure of :mod:`rlgdemod.viz.figures` over the
one :class:`GyroData`; it reads side by side with the drawing, figure by figure.

Examples
--------
>>> import numpy as np
>>> from rlgdemod import demodulate
>>> k = np.arange(8000)
>>> counts = np.floor(0.3 * k + 500 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
>>> out = demodulate(counts, fs=4000.0)
>>> a = gyro_data(counts, out)
>>> d = figure_data_strip_error(a)
>>> d["t_s"].size == d["err"].size == 8000 - a.settle - a.delay
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.methods.registry import REGISTRY, gain_labels
from rlgdemod.metrics.kernels import STATIC_RATE_STD_DEG_PER_H, rate_spread_deg_per_h
from rlgdemod.viz.dither_motion import phasor_envelope_phase
from rlgdemod.metrics.evaluation import ARW_TAU_S, DEFAULT_MAX_LAG_SAMPLES, SPECTRUM_SEGMENT_S, default_settle_s
from rlgdemod.metrics.kernels import (Table, block_difference, every,
                                      increment_error, is_blocks, lag_from_misfit, lag_misfit, oadev,
                                      oadev_m_grid, spread_and_peak)
from rlgdemod.metrics.spectra import amplitude_spectra
from rlgdemod.viz.thinning import (DECIMATE_ABOVE, ENVELOPE_BUCKETS, Thinner, envelope,
                                   thin_series)

__all__ = ["GyroData", "gyro_data", "envelope", "detail_window", "lag_curve", "has_gains",
           "finite_range", "GAIN_NAMES", "DECIMATE_ABOVE", "ENVELOPE_BUCKETS", "DETAIL_S",
           "PULSE_BAND", "INCREMENT_BAND",
           "figure_data_raw", "figure_data_gains", "figure_data_strip_error",
           "figure_data_increment_error", "figure_data_tracking", "figure_data_spectrum",
           "figure_data_allan", "figure_data_lag", "figure_data_truth_error",
           "compare_data_detail", "compare_data_error", "compare_data_spectrum",
           "compare_data_allan", "compare_data_lag", "compare_data_gains"]


#: Length of the detail window of Fig. 6 (b), (c), s.
DETAIL_S = 0.1


#: The band drawn around the stripping and zero-lag errors (Fig. 4, 6c), pulses.
PULSE_BAND = 1.0


#: The band drawn around the increment error (Fig. 5), pulses (the paper's +-2).
INCREMENT_BAND = 2.0


@dataclass
class GyroData:
    """One gyro of a demodulated record: what every figure is computed from.

    Attributes
    ----------
    counts : ndarray
        The demodulator's input, unwrapped counts, pulses (float64).
    zero_lag, fir, stripped : ndarray
        The result's outputs, pulses.
    gains : ndarray, shape (n, 2)
        The stripper's gains w1, w2.
    truth : ndarray or None
        The true angle, pulses.
    fs : float
        Sample rate, Hz.
    delay : int
        The FIR's delay D, samples.
    settle : int
        Samples skipped at the start of every metric (as :func:`rlgdemod.metrics.evaluation.evaluate`).
    pulse_arcsec : float
        Angle of one pulse, arcsec.
    max_lag : int
        Half-width of the lag search, samples.
    gyro : int
        The gyro's index (the column of the counts).
    gyro_name : str or None
        How the input names it (:func:`rlgdemod.io.output_names.gyro_names`: ``x`` for the column
        ``counts_x``); None: by its index when there are several.
    n_gyros : int
        How many gyros the record has.
    method : str
        The method that produced the result.
    dither_hz : float or None
        The nominal dither frequency from the settings, Hz.
    curves : dict or None
        The curves :func:`rlgdemod.metrics.evaluation.evaluate` read this gyro's metrics from (lag misfit,
        spectra, Allan deviation), when the report computed them: the figures draw these instead
        of computing them again. Used only when their settling span and lag search are this
        gyro's.
    """

    counts: np.ndarray
    zero_lag: np.ndarray
    fir: np.ndarray
    stripped: np.ndarray
    gains: np.ndarray
    truth: np.ndarray | None
    fs: float
    delay: int
    settle: int
    pulse_arcsec: float
    max_lag: int
    gyro: int = 0
    method: str = "kalman"
    dither_hz: float | None = None
    curves: dict | None = field(default=None, repr=False)
    gyro_name: str | None = None
    n_gyros: int = 1

    @property
    def n(self) -> int:
        return int(self.zero_lag.size)

    @property
    def label(self) -> str | None:
        """How titles name the gyro: ``gyro x`` (``gyro 1``), or None for a record's only one
        when the input does not name it."""
        name = self.gyro_name if self.gyro_name is not None else (
            "" if self.n_gyros == 1 else str(self.gyro))
        return f"gyro {name}" if name else None

    def t(self, start: int = 0, stop: int | None = None) -> np.ndarray:
        """Sample times of samples ``start .. stop``, s."""
        stop = self.n if stop is None else (stop if stop >= 0 else self.n + stop)
        return np.arange(start, stop, dtype=np.float64) / self.fs

    @property
    def aligned_fir(self) -> np.ndarray:
        """``fir[k + D]`` for ``k = 0 .. n - D``: the exact low-passed angle of sample ``k``."""
        return self.fir[self.delay:]


def _column(a, gyro: int, n_gyros: int, name: str) -> np.ndarray:
    if is_blocks(a):  # a record on disk: a column read a block at a time
        return a[:, gyro] if a.ndim == 2 else a
    arr = np.asarray(a, dtype=np.float64)
    if n_gyros == 1 and arr.ndim == 1:
        return arr
    if arr.ndim == 2 and arr.shape[1] == n_gyros:
        return arr[:, gyro]
    if n_gyros == 1 and arr.ndim == 2 and arr.shape[1] == 1:
        return arr[:, 0]
    raise InputError(f"{name} has shape {arr.shape}, expected ({arr.shape[0]},) or "
                     f"({arr.shape[0]}, {n_gyros}) like the result")


def gyro_data(counts, result, truth=None, gyro: int = 0, *, pulse_arcsec: float = 0.466,
              settle_s: float | None = None, max_lag_samples: int | None = None,
              metrics: dict | None = None, curves: dict | None = None,
              gyro_names=None) -> GyroData:
    """One gyro of a record, ready for the figures.

    Parameters
    ----------
    counts : array_like
        The unwrapped counts the result was computed from (pulses), shape like ``result.zero_lag``.
    result : DemodResult
        The demodulation.
    truth : array_like, optional
        The true angle, pulses, same shape.
    gyro : int
        Which gyro (column).
    pulse_arcsec : float
        Angle of one pulse, arcsec.
    settle_s, max_lag_samples : optional
        As :func:`rlgdemod.metrics.evaluation.evaluate` (default: its defaults).
    metrics : dict, optional
        :func:`rlgdemod.metrics.evaluation.evaluate`'s result for this record: its settling span, pulse
        size and lag search are used, so the figures show what the table measured.
    curves : dict, optional
        This gyro's curves from the evaluation that gave ``metrics`` (the report's
        ``rlgdemod.metrics.evaluation.evaluate_with_curves``): the figures draw them instead of computing
        them again (see :class:`GyroData`).
    gyro_names : list of str, optional
        How the input names the gyros (the titles say ``gyro x``); default by index.
    """
    n_gyros = result.n_gyros if hasattr(result, "n_gyros") else (
        1 if np.ndim(result.zero_lag) == 1 else np.shape(result.zero_lag)[1])
    if not 0 <= gyro < n_gyros:
        raise InputError(f"gyro {gyro} out of range: the result has {n_gyros} gyro(s)")
    zl = _column(result.zero_lag, gyro, n_gyros, "zero_lag")
    n = zl.size
    cols = {name: _column(getattr(result, name), gyro, n_gyros, name)
            for name in ("fir", "stripped")}
    ct = _column(counts, gyro, n_gyros, "counts")
    tr = None if truth is None else _column(truth, gyro, n_gyros, "truth")
    for name, arr in (("counts", ct), ("truth", tr), *cols.items()):
        if arr is not None and arr.size != n:
            raise InputError(f"{name} has {arr.size} samples, the result has {n}")
    if isinstance(result.gains, Table):  # on disk: two columns per gyro
        gains = Table(result.gains.columns[2 * gyro:2 * gyro + 2])
    else:
        g = np.asarray(result.gains, dtype=np.float64)
        gains = (g if g.ndim == 2 else g[:, gyro, :]) if g.size else np.zeros((n, 2))
    fs, delay = float(result.fs), int(result.delay)
    if metrics is not None:
        pulse_arcsec = float(metrics.get("pulse_arcsec", pulse_arcsec))
        settle = int(metrics["settle_samples"])
        vt = metrics["axes"][gyro].get("vs_truth", {})
        max_lag = int(vt.get("lag_search_samples") or max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay))
    else:
        s = default_settle_s(fs, delay) if settle_s is None else float(settle_s)
        settle = int(math.ceil(s * fs - 1e-9))
        max_lag = (max(DEFAULT_MAX_LAG_SAMPLES, 2 * delay) if max_lag_samples is None
                   else int(max_lag_samples))
    settings = getattr(result, "settings", None) or []
    entry = settings[gyro] if gyro < len(settings) and isinstance(settings[gyro], dict) else {}
    dither_hz = entry.get("dither_hz")
    return GyroData(counts=ct, zero_lag=zl, fir=cols["fir"], stripped=cols["stripped"],
                    gains=gains, truth=tr, fs=fs, delay=delay, settle=settle,
                    pulse_arcsec=float(pulse_arcsec), max_lag=max_lag, gyro=gyro,
                    method=str(getattr(result, "method", "unknown")),
                    dither_hz=None if dither_hz is None else float(dither_hz), curves=curves,
                    gyro_name=None if gyro_names is None else str(gyro_names[gyro]),
                    n_gyros=n_gyros)


def _shared(a: GyroData, kind: str) -> dict | None:
    """The evaluation's curve ``kind`` for this gyro, if it used this gyro's settling span and lag
    search (else the figure computes its own)."""
    c = a.curves
    if not c or kind not in c or c.get("settle") != a.settle or c.get("max_lag") != a.max_lag:
        return None
    return c[kind]


def _stats(a: GyroData, key: str, err, stat: str) -> tuple[float, float]:
    """``(std or rms, max abs)`` of ``err``: the metrics' own numbers for it (``key`` of the
    evaluation's ``stats``) when this gyro's evaluation is at hand, else computed."""
    shared = _shared(a, "stats")
    if shared is not None and key in shared:
        return shared[key]
    return spread_and_peak(err, stat)


def figure_data_raw(a: GyroData) -> dict:
    """Fig. 2: ``counts`` (raw angle) and the dither amount ``counts - stripped``, pulses."""
    thinners = {"raw": Thinner(a.n), "dither": Thinner(a.n)}
    hi, lo = -math.inf, math.inf
    for i, counts in every(a.counts):  # one pass: both envelopes, the settled dither's peak
        dither = counts - a.stripped[i:i + counts.size]
        thinners["raw"].add(counts)
        thinners["dither"].add(dither)
        settled = dither[max(a.settle - i, 0):]
        if settled.size:
            hi, lo = max(hi, float(settled.max())), min(lo, float(settled.min()))
    (i_raw, raw), (i_dither, dither) = (th.result() for th in thinners.values())
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec,
            "t_s": i_raw / a.fs, "t_dither_s": i_dither / a.fs,
            "raw": raw, "dither": dither, "settle_s": a.settle / a.fs,
            "dither_peak_pulses": max(hi, -lo) if a.n > a.settle else float("nan")}


#: Labels of each method's two gains (from the method registry, the one source of their names).
GAIN_NAMES = {name: gain_labels(name) for name in REGISTRY}


def _is_phasor(method: str) -> bool:
    """Whether ``method``'s two gains are a dither phasor in pulses (kalman-iq's), not gains."""
    spec = REGISTRY.get(method)
    return spec is not None and spec.gain_unit == "pulses"


def has_gains(a: GyroData) -> bool:
    """Whether the method reports gains (fir and integer-period give NaN: nothing to draw)."""
    return any(np.isfinite(block).any() for j in range(2) for _, block in every(a.gains[:, j]))


def figure_data_gains(a: GyroData) -> dict:
    """Fig. 3: the stripper's two gains over the whole record (dimensionless): w1, w2 on the
    reference y(k), y(k-1) (notch: its lattice's c and rho). ``w1``, ``w2`` hold them whatever
    their names (``names``). A method whose gains are a dither phasor in pulses (kalman-iq's,
    turning at the dither frequency) gets ``kind`` "phasor" and the dither's envelope and phase
    (:func:`~rlgdemod.viz.dither_motion.phasor_envelope_phase`) instead; else ``kind`` "gains"."""
    last = _last_finite_row(a.gains)
    if _is_phasor(a.method):
        return {"gyro": a.gyro, "gyro_label": a.label, "kind": "phasor",
                "method": a.method, "settle_s": a.settle / a.fs,
                **phasor_envelope_phase(a.gains, a.fs, a.dither_hz, a.settle)}
    t, thin = thin_series({"w1": a.gains[:, 0], "w2": a.gains[:, 1]}, 0, a.fs)
    return {"kind": "gains", "gyro": a.gyro, "gyro_label": a.label, "t_s": t["w1"],
            "t_w2_s": t["w2"], **thin,
            "names": gain_labels(a.method), "method": a.method,
            "settle_s": a.settle / a.fs, "w1_final": float(last[0]), "w2_final": float(last[1])}


def finite_range(y: np.ndarray) -> tuple[float, float] | None:
    """(min, max) of the finite values of ``y``, None if there are none (two passes and no copy
    when every value is finite, the usual case)."""
    if y.size == 0:
        return None
    lo, hi = float(y.min()), float(y.max())
    if not (math.isfinite(lo) and math.isfinite(hi)):  # NaN or infinities: the slow way
        y = y[np.isfinite(y)]
        if y.size == 0:
            return None
        lo, hi = float(y.min()), float(y.max())
    return lo, hi


def _last_finite_row(g: np.ndarray) -> np.ndarray:
    """The last row of ``g`` (n, 2) with both values finite (NaN if none), read from the end in
    blocks: usually the very last row, without a pass over the record."""
    step = 1 << 12
    for stop in range(g.shape[0], 0, -step):
        rows = g[max(stop - step, 0):stop]
        ok = np.flatnonzero(np.isfinite(rows).all(axis=1))
        if ok.size:
            return rows[ok[-1]]
    return np.full(2, np.nan)


def figure_data_strip_error(a: GyroData) -> dict:
    """Fig. 4: ``stripped[k] - fir[k + D]`` over the settled samples ``settle .. n - D``."""
    s0, stop = a.settle, a.n - a.delay
    err = block_difference(a.stripped[s0:stop], a.aligned_fir[s0:])
    std, peak = _stats(a, "vs_fir.strip_err", err, "std")  # as the metrics table
    thinner, within = Thinner(err.size), 0
    for _, e in every(err):  # one pass: the samples within the band, and the envelope
        within += np.count_nonzero((e >= -PULSE_BAND) & (e <= PULSE_BAND))
        thinner.add(e)
    idx, thin = thinner.result()
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay,
            "t_s": (s0 + idx) / a.fs, "err": thin, "n_samples": err.size, "std_pulses": std,
            "max_abs_pulses": peak,
            "within_band": within / err.size, "band_pulses": PULSE_BAND}


def figure_data_increment_error(a: GyroData) -> dict:
    """Fig. 5: ``(stripped[k] - stripped[k-D]) - (fir[k+D] - fir[k])``, k = settle + D .. n - D."""
    d, s0 = a.delay, a.settle
    k0 = s0 + d
    inc = increment_error(a.stripped, a.fir, d, s0)  # the metrics' own error
    std, peak = _stats(a, "vs_fir.increment_err", inc, "std")
    t, thin = thin_series({"err": inc}, k0, a.fs)
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec, "window_samples": d,
            "window_ms": 1000.0 * d / a.fs, "t_s": t["err"], "err": thin["err"], "n_samples": inc.size,
            "std_pulses": std, "max_abs_pulses": peak, "band_pulses": INCREMENT_BAND}


def detail_window(a: GyroData, seconds: float = DETAIL_S) -> tuple[int, int]:
    """Samples ``(start, stop)`` of the settled ``seconds`` with the fastest rotation.

    The rate is read from the aligned FIR; the window lies within ``settle .. n - D``.
    """
    s0, stop = a.settle, a.n - a.delay
    w = max(2, min(int(round(seconds * a.fs)), stop - s0))
    n_diff = stop - s0 - 1
    if n_diff < w:
        return s0, s0 + w
    # c[k] = sum of |aligned[s0 + j + 1] - aligned[s0 + j]| for j < k, a block at a time (each
    # block's first value carried on, so that the sum is the one running sum of the record); the
    # window of w samples (w - 1 differences) with the largest sum, the first if tied
    aligned = a.aligned_fir
    n_win, step = n_diff - w + 2, 1 << 16
    best, i = -math.inf, 0
    buf, b, carry = np.zeros(1), 0, 0.0  # buf: c[b ..] not yet used as a window's start
    for k0 in range(0, n_diff, step):
        k1 = min(k0 + step, n_diff)
        x = np.asarray(aligned[s0 + k0:s0 + k1 + 1], dtype=np.float64)
        d = np.abs(x[1:] - x[:-1])
        d[0] += carry
        c = np.cumsum(d)
        carry = float(c[-1])
        buf = np.concatenate([buf, c])
        last = k1 == n_diff
        while b < n_win and (buf.size >= step + w - 1 or last):
            m = min(step, n_win - b, buf.size - w + 1)
            sums = buf[w - 1:w - 1 + m] - buf[:m]
            j = int(np.argmax(sums))
            if sums[j] > best:
                best, i = float(sums[j]), b + j
            buf, b = buf[m:], b + m
    if not best > 0:
        i = (stop - s0 - w) // 2
    return s0 + i, s0 + i + w


def figure_data_tracking(a: GyroData) -> dict:
    """Fig. 6: zero-lag output and time-aligned FIR; a detail window; the error in it."""
    s0, stop = a.settle, a.n - a.delay
    i0, i1 = detail_window(a)
    aligned = a.aligned_fir
    err_std, err_peak = _stats(a, "vs_fir.zero_lag_err",
                               block_difference(a.zero_lag[s0:stop], aligned[s0:]), "std")
    derr = a.zero_lag[i0:i1] - aligned[i0:i1]
    rate = np.diff(aligned[i0:i1]) * a.fs
    t, zl = thin_series({"zero_lag": a.zero_lag}, 0, a.fs)
    t_aligned, fa = thin_series({"fir_aligned": aligned[:stop]}, 0, a.fs)
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay, "method": a.method,
            "t_s": t["zero_lag"], **zl, "t_aligned_s": t_aligned["fir_aligned"], **fa,
            "settle_s": s0 / a.fs,
            "detail_start": i0, "detail_stop": i1, "t_detail_s": a.t(i0, i1),
            "zero_lag_detail": a.zero_lag[i0:i1], "fir_aligned_detail": aligned[i0:i1],
            "counts_detail": a.counts[i0:i1],
            "fir_output_detail": a.fir[i0:i1], "err_detail": derr,
            "detail_rate_deg_s": float(np.mean(np.abs(rate))) * a.pulse_arcsec / 3600.0
            if rate.size else 0.0,
            "err_std_pulses": err_std, "err_max_abs_pulses": err_peak,
            "detail_err_std_pulses": float(np.std(derr)),
            "detail_err_max_abs_pulses": float(np.max(np.abs(derr))), "band_pulses": PULSE_BAND}


def _reference(a: GyroData) -> tuple[np.ndarray, int, str]:
    """The residual-dither reference over ``settle .. stop``: truth, else the aligned FIR."""
    if a.truth is not None:
        return a.truth[a.settle:], a.n, "truth"
    return a.aligned_fir[a.settle:], a.n - a.delay, "aligned FIR"


def figure_data_spectrum(a: GyroData, dither_peak_hz: float | None = None) -> dict:
    """Amplitude spectra (1 s Hann segments, averaged) of the dither before and after.

    ``raw`` is ``counts - ref``, and ``zero_lag``, ``stripped`` (and with a truth ``fir``) are
    each output minus ``ref``, with ``ref`` the truth, else the time-aligned FIR, over the settled
    samples: the spectra :func:`rlgdemod.metrics.evaluation.evaluate` reads the residual dither from.
    ``peak_index`` is the bin at ``dither_peak_hz`` (default: the strongest raw bin within +-10 Hz
    of the nominal dither, else above 20 Hz).
    """
    ref, stop, ref_name = _reference(a)
    s0 = a.settle
    sources = {"raw": a.counts, "zero_lag": a.zero_lag, "stripped": a.stripped}
    if a.truth is not None:
        sources["fir"] = a.fir
    seg = min(stop - s0, int(round(SPECTRUM_SEGMENT_S * a.fs)))
    shared = _shared(a, "spectrum")
    if (shared is not None and shared["seg_len"] == seg and shared["reference"] == ref_name
            and set(sources) <= set(shared["amplitude_pulses"])):
        freqs = shared["freq_hz"]
        amps = {name: shared["amplitude_pulses"][name] for name in sources}
    else:  # every spectrum in one pass, the reference read once
        freqs, amps = amplitude_spectra({name: x[s0:stop] for name, x in sources.items()}, ref,
                                        a.fs, seg)
    if dither_peak_hz is not None:
        i = int(np.argmin(np.abs(freqs - dither_peak_hz)))
    else:
        if a.dither_hz is not None:
            band = np.abs(freqs - a.dither_hz) <= max(10.0, 2.0 * a.fs / seg)
        else:
            band = (freqs >= 20.0) & (freqs <= 0.98 * a.fs / 2)
        idx = np.flatnonzero(band) if band.any() else np.arange(1, freqs.size)
        i = int(idx[np.argmax(amps["raw"][idx])])
    raw_peak = float(amps["raw"][i])
    db = {name: (20.0 * math.log10(amps[name][i] / raw_peak)
                 if amps[name][i] > 0 and raw_peak > 0 else float("nan"))
          for name in amps if name != "raw"}
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec, "reference": ref_name,
            "freq_hz": freqs, "amplitude_pulses": amps, "peak_index": i,
            "peak_hz": float(freqs[i]), "resolution_hz": a.fs / seg,
            "peak_amplitude_pulses": {name: float(v[i]) for name, v in amps.items()},
            "suppression_db": db}


def figure_data_allan(a: GyroData) -> dict:
    """Overlapping Allan deviation of the rate (deg/h) of the settled outputs; ARW at 1 s.

    ``zero_lag`` and ``fir``, and with a truth ``zero_lag_err`` (zero-lag minus truth), on the
    same taus as :func:`rlgdemod.metrics.evaluation.evaluate` (octaves, plus exactly 1 s).
    ``rate_std_1s_deg_per_h``: the spread of the record's 1 s rates (from the FIR); a record
    whose rates spread by :data:`~rlgdemod.metrics.kernels.STATIC_RATE_STD_DEG_PER_H` or more
    is ``turning``, and the outputs' ARW (the table's numbers, kept here) is the motion, not an
    angle random walk: ``arw_withheld`` names them (the error's, with a truth, stays an ARW).
    """
    s0 = a.settle
    names = ["zero_lag", "fir"] + (["zero_lag_err"] if a.truth is not None else [])
    m1 = int(round(ARW_TAU_S * a.fs))
    ms = oadev_m_grid(a.n - s0, m1)
    shared = _shared(a, "allan")
    if (shared is None or shared["pulse_arcsec"] != a.pulse_arcsec
            or not np.array_equal(shared["m"], ms) or set(shared["oadev_deg_per_h"]) != set(names)):
        shared = None
    spread, mean = rate_spread_deg_per_h(a.fir, a.fs, a.delay, a.pulse_arcsec)
    # a record that turns: its outputs' Allan deviation is the motion, not a random walk
    turning = spread is not None and spread >= STATIC_RATE_STD_DEG_PER_H
    out = {"gyro": a.gyro, "gyro_label": a.label, "tau_s": ms / a.fs, "oadev_deg_per_h": {},
           "arw_deg_per_sqrt_h": {}, "rate_std_1s_deg_per_h": spread,
           "mean_rate_deg_per_h": mean, "turning": turning, "arw_withheld": []}
    for name in names:
        if shared is not None:
            s = shared["oadev_deg_per_h"][name]
        else:
            x = (block_difference(a.zero_lag[s0:], a.truth[s0:]) if name == "zero_lag_err"
                 else getattr(a, name)[s0:])
            _, s = oadev(x, a.fs, pulse_arcsec=a.pulse_arcsec, m=ms)
        out["oadev_deg_per_h"][name] = s
        hit = np.flatnonzero(ms == m1)
        out["arw_deg_per_sqrt_h"][name] = (float(s[hit[0]]) * math.sqrt(m1 / a.fs / 3600.0)
                                           if hit.size else None)
        if turning and name != "zero_lag_err":  # not an ARW: the error's (truth) still is
            out["arw_withheld"].append(name)
    return out


def lag_curve(x: np.ndarray, ref: np.ndarray, start: int,
              max_lag: int) -> tuple[np.ndarray, np.ndarray | None, float | None]:
    """The misfit of ``x[k] - ref[k - s]`` for shifts ``s = -max_lag .. max_lag`` and its minimum.

    :func:`rlgdemod.metrics.evaluation.evaluate`'s lag search itself: the mean of the difference is removed
    (a constant offset is not a lag), the same samples of ``x`` are used for every shift, and the
    integer minimum of the variance is refined by a parabola. Returns ``(shifts, rms_pulses,
    lag)``; ``rms_pulses`` is None when the record is too short, ``lag`` None when it is undefined.
    """
    shifts, var = lag_misfit({"x": x}, ref, start, max_lag)
    if var is None:
        return shifts, None, None
    return shifts, np.sqrt(var["x"]), lag_from_misfit(shifts, var["x"])[0]


def figure_data_lag(a: GyroData) -> dict:
    """The lag found by alignment, samples: zero-lag and FIR against the truth (else the
    time-aligned FIR, ``fir[k + D]``), with the misfit curve over the search."""
    if a.truth is not None:
        ref, n, ref_name = a.truth, a.n, "truth"
    else:
        ref, n, ref_name = a.aligned_fir, a.n - a.delay, "time-aligned FIR"
    shared = _shared(a, "lag")
    if shared is not None and shared["reference"] == ref_name:
        shifts, var = shared["shifts"], shared["variance_pulses2"]
    else:  # both outputs in one lag search: they share its passes over the reference
        shifts, var = lag_misfit({"zero_lag": a.zero_lag[:n], "fir": a.fir[:n]}, ref, a.settle,
                                  a.max_lag)
    out = {"gyro": a.gyro, "gyro_label": a.label, "reference": ref_name, "fs": a.fs, "delay": a.delay, "curves": {},
           "lag_samples": {}, "shifts": shifts}
    for name in ("zero_lag", "fir"):
        if var is None:
            out["lag_samples"][name] = None
            continue
        out["curves"][name] = np.sqrt(var[name])
        out["lag_samples"][name] = lag_from_misfit(shifts, var[name])[0]
    return out


def figure_data_truth_error(a: GyroData) -> dict:
    """With a truth: ``zero_lag``, ``stripped`` and ``fir`` (as output, i.e. late) minus the truth
    over the settled samples ``settle .. n``."""
    if a.truth is None:
        raise InputError("the error against truth needs a truth")
    s0 = a.settle
    tr = a.truth[s0:]
    outputs = {"zero_lag": a.zero_lag[s0:], "stripped": a.stripped[s0:], "fir": a.fir[s0:]}
    stats = {k: _stats(a, f"vs_truth.{k}_err", block_difference(x, tr), "rms")
             for k, x in outputs.items()}  # as the metrics table
    thinners = {k: Thinner(tr.size) for k in outputs}
    for i, ref in every(tr):  # one pass, the truth read once for the three errors
        for k, x in outputs.items():
            thinners[k].add(x[i:i + ref.size] - ref)
    t, thin = {}, {}
    for k, thinner in thinners.items():
        idx, thin[k] = thinner.result()
        t[k] = (s0 + idx) / a.fs
    return {"gyro": a.gyro, "gyro_label": a.label, "pulse_arcsec": a.pulse_arcsec, "delay": a.delay,
            "t_s": t, "err": thin, "n_samples": tr.size,
            "rms_pulses": {k: v[0] for k, v in stats.items()},
            "max_abs_pulses": {k: v[1] for k, v in stats.items()}}


def compare_data_detail(axes: dict[str, GyroData]) -> dict:
    """Each method's zero-lag output in the detail window of the first method's record."""
    first = next(iter(axes.values()))
    i0, i1 = detail_window(first)
    out = {"gyro": first.gyro, "gyro_label": first.label, "pulse_arcsec": first.pulse_arcsec, "delay": first.delay,
           "fs": first.fs, "t_detail_s": first.t(i0, i1), "detail_start": i0, "detail_stop": i1,
           "fir_aligned_detail": first.aligned_fir[i0:i1],
           "truth_detail": None if first.truth is None else first.truth[i0:i1],
           "zero_lag_detail": {name: a.zero_lag[i0:i1] for name, a in axes.items()}}
    return out


def compare_data_error(axes: dict[str, GyroData]) -> dict:
    """Each method's zero-lag error over the settled record: against the truth when there is one
    (samples ``settle .. n``), else against its own time-aligned FIR (``settle .. n - D``)."""
    first = next(iter(axes.values()))
    errs, ts, stats = {}, {}, {}
    for name, a in axes.items():
        if a.truth is not None:
            e, t = a.zero_lag[a.settle:] - a.truth[a.settle:], a.t(a.settle)
            spread, peak = spread_and_peak(e, "rms")
            stats[name] = {"rms_pulses": spread}
        else:
            stop = a.n - a.delay
            e, t = a.zero_lag[a.settle:stop] - a.aligned_fir[a.settle:], a.t(a.settle, stop)
            spread, peak = spread_and_peak(e, "std")
            stats[name] = {"std_pulses": spread}
        stats[name]["max_abs_pulses"] = peak
        errs[name], ts[name] = e, t
    i0, i1 = detail_window(first)
    return {"gyro": first.gyro, "gyro_label": first.label, "pulse_arcsec": first.pulse_arcsec,
            "reference": "truth" if first.truth is not None else "time-aligned FIR",
            "t_s": ts, "err": errs, "stats": stats, "t_detail": (i0 / first.fs, i1 / first.fs)}


def compare_data_spectrum(axes: dict[str, GyroData]) -> dict:
    """Raw dither spectrum (first method's reference) and each method's zero-lag residual."""
    per = {name: figure_data_spectrum(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    return {"gyro": first["gyro"], "gyro_label": first["gyro_label"], "pulse_arcsec": first["pulse_arcsec"],
            "reference": first["reference"], "freq_hz": first["freq_hz"],
            "raw": first["amplitude_pulses"]["raw"], "peak_hz": first["peak_hz"],
            "zero_lag": {name: p["amplitude_pulses"]["zero_lag"] for name, p in per.items()},
            "suppression_db": {name: p["suppression_db"]["zero_lag"] for name, p in per.items()}}


def compare_data_allan(axes: dict[str, GyroData]) -> dict:
    """Allan deviation per method: of the zero-lag error with a truth, else of the zero-lag rate."""
    per = {name: figure_data_allan(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    key = "zero_lag_err" if "zero_lag_err" in first["oadev_deg_per_h"] else "zero_lag"
    return {"gyro": first["gyro"], "gyro_label": first["gyro_label"], "signal": key,
            "tau_s": {n: p["tau_s"] for n, p in per.items()},
            "oadev_deg_per_h": {n: p["oadev_deg_per_h"][key] for n, p in per.items()},
            "arw_deg_per_sqrt_h": {n: p["arw_deg_per_sqrt_h"][key] for n, p in per.items()},
            "turning": first["turning"], "arw_withheld": [n for n, p in per.items()
                                                          if key in p["arw_withheld"]],
            "rate_std_1s_deg_per_h": first["rate_std_1s_deg_per_h"]}


def compare_data_lag(axes: dict[str, GyroData]) -> dict:
    """Each method's zero-lag misfit curve and lag against the truth (else its aligned FIR)."""
    per = {name: figure_data_lag(a) for name, a in axes.items()}
    first = next(iter(per.values()))
    return {"gyro": first["gyro"], "gyro_label": first["gyro_label"], "reference": first["reference"], "fs": first["fs"],
            "delay": first["delay"], "shifts": first["shifts"],
            "curves": {n: p["curves"].get("zero_lag") for n, p in per.items()},
            "lag_samples": {n: p["lag_samples"]["zero_lag"] for n, p in per.items()}}


def compare_data_gains(axes: dict[str, GyroData]) -> dict:
    """The two gains of the methods that report any (finite, not all zero): w1, w2 (notch: c,
    rho, see ``names``). A dither phasor (kalman-iq's, pulses, turning at the dither) is no
    stripping gain: it is left out here (its own Fig. 3 draws its envelope and phase)."""
    first = next(iter(axes.values()))
    keep = {name: a for name, a in axes.items()
            if has_gains(a) and not _is_phasor(a.method)
            and np.any(np.nan_to_num(a.gains) != 0)}
    return {"gyro": first.gyro, "gyro_label": first.label, "t_s": first.t(), "settle_s": first.settle / first.fs,
            "names": {n: gain_labels(a.method) for n, a in keep.items()},
            "w1": {n: a.gains[:, 0] for n, a in keep.items()},
            "w2": {n: a.gains[:, 1] for n, a in keep.items()}}
