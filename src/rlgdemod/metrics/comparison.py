"""Every demodulation method on the same record, side by side: accuracy, latency, cost per sample.

:func:`compare` runs each method (and each stripper inside the seed paper's zero-latency
combination) on one record and scores all of them the same way, with
:func:`rlgdemod.metrics.evaluation.evaluate` on their ``zero_lag`` output (for fir and notch: their delayed
output, which is what they give in real time). Against a truth when there is one (a simulated
record, a turntable), else against the time-aligned FIR of the counts, ``fir[k + D]``.

Row labels: ``NAME`` (the method with its default ``fir_combination``), ``NAME+zl``
(``fir_combination=True``: the FIR + stripper combination), ``NAME-zl`` (``fir_combination=False``:
the stripper alone), each optionally
followed by ``/pickoff`` (the external pickoff as the reference). The default rows are
:data:`DEFAULT_ROWS`, plus the ``/pickoff`` rows of kalman, lms and rls when a pickoff is given.

Columns: error RMS and max-abs of ``zero_lag`` (pulses and arcsec), its lag (samples and ms,
positive = late), the residual dither at the dither frequency (dB below the raw dither) and the
cost of the C core (ns per sample, measured by timing the compiled core alone on the record, in
the configuration the other columns score, e.g. kalman-iq as tuned for them: a measurement of this
machine, not a promise).

Examples
--------
>>> from rlgdemod.metrics.comparison import compare
>>> from rlgdemod.sim.simulator import simulate
>>> table = compare(simulate("fast_tracking", 1.5, seed=1), methods=["fir", "kalman"],
...                 time_cost=False)
>>> [row["method"] for row in table.rows]
['fir', 'kalman']
>>> fir, kalman = table.rows
>>> round(fir["lag_samples"]), kalman["err_rms_pulses"] < 1.0 < fir["err_rms_pulses"]
(40, True)
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rlgdemod.design import autoconfig as _autoconfig
from rlgdemod.methods import registry as _methods
from rlgdemod.api import check_sample_rate, demodulate, method_settings
from rlgdemod.core.counter import CounterUnwrapper, as_counts, truth_on_counter_scale
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS, design_filters
from rlgdemod.errors import InputError
from rlgdemod.metrics.evaluation import evaluate

__all__ = ["DEFAULT_ROWS", "ComparisonTable", "compare", "parse_label", "simulated_pickoff"]

#: The rows compared by default.
DEFAULT_ROWS = ("fir", "integer-period", "kalman-iq", "kalman-zl", "kalman", "lms", "lms+zl", "rls",
                "rls+zl", "notch", "notch+zl")

#: Samples timed for the cost column at most (the record's start), and the repeats (best taken).
COST_SAMPLES = 200_000
COST_REPEATS = 3

_COLUMNS = (  # key, header, format
    ("method", "method", "{}"),
    ("err_rms_pulses", "err RMS pulses", "{:.3f}"),
    ("err_rms_arcsec", "arcsec", "{:.3f}"),
    ("err_max_pulses", "err max pulses", "{:.2f}"),
    ("err_max_arcsec", "arcsec", "{:.2f}"),
    ("lag_samples", "lag samples", "{:.2f}"),
    ("lag_ms", "ms", "{:.3f}"),
    ("residual_dither_db", "dither dB", "{:.1f}"),
    ("cost_ns_per_sample", "cost ns/sample", "{:.0f}"),
)


def parse_label(label: str) -> tuple[str, bool | None, bool]:
    """``"lms+zl/pickoff"`` -> ``("lms", True, True)``: method, fir_combination (None = default),
    pickoff.

    Examples
    --------
    >>> parse_label("kalman-zl"), parse_label("rls+zl/pickoff"), parse_label("fir")
    (('kalman', False, False), ('rls', True, True), ('fir', None, False))
    """
    if not isinstance(label, str):
        raise InputError(f"a row is a method label (str), got {label!r}")
    rest, pickoff = (label[:-8], True) if label.endswith("/pickoff") else (label, False)
    zero_lag = None
    if rest.endswith("+zl"):
        rest, zero_lag = rest[:-3], True
    elif rest.endswith("-zl"):
        rest, zero_lag = rest[:-3], False
    if rest not in _methods.REGISTRY:
        raise InputError(f"unknown method {rest!r} in row {label!r}; valid methods: "
                         f"{', '.join(_methods.REGISTRY)} (with +zl, -zl, /pickoff)")
    spec = _methods.REGISTRY[rest]
    if zero_lag is not None and not spec.strips:
        raise InputError(f"row {label!r}: {rest} has no stripper, so no +zl/-zl variant")
    if pickoff and not spec.takes_pickoff:
        raise InputError(f"row {label!r}: {rest} takes no pickoff reference")
    return rest, zero_lag, pickoff


def simulated_pickoff(record, delay_samples: float = 0.3, noise_pulses: float = 0.3,
                      seed: int = 0) -> np.ndarray:
    """A dither pickoff for a simulated record: its dither, delayed (a phase lag) plus white noise.

    A real pickoff senses the dither motion directly; here ``record.dither`` (pulses) is delayed by
    ``delay_samples`` (linear interpolation) and ``noise_pulses`` RMS of noise is added. Pulses of
    dither angle, the scale the defaults are tuned for.
    """
    d = np.asarray(record.dither, dtype=np.float64)
    k = np.arange(d.shape[0], dtype=np.float64)
    cols = [d] if d.ndim == 1 else [d[:, i] for i in range(d.shape[1])]
    shifted = [np.interp(k - delay_samples, k, c) for c in cols]
    out = shifted[0] if d.ndim == 1 else np.stack(shifted, axis=1)
    return out + np.random.default_rng(seed).normal(0.0, noise_pulses, out.shape)


@dataclass
class ComparisonTable:
    """The result of :func:`compare`.

    Attributes
    ----------
    rows : list of dict
        One per method: ``method`` (the row label), ``err_rms_pulses``, ``err_rms_arcsec``,
        ``err_max_pulses``, ``err_max_arcsec``, ``lag_samples``, ``lag_ms``, ``residual_dither_db``,
        ``cost_ns_per_sample`` (None when not measured or undefined) and ``summary``.
    reference : str
        ``"truth"`` or ``"aligned_fir"``: what the errors are measured against.
    meta : dict
        ``fs_hz``, ``n_samples``, ``settle_s``, ``pulse_arcsec``, ``dither_hz``, ``source``.
    errors : dict
        Row label -> the zero-lag error over time, pulses (for :func:`rlgdemod.viz.figures.plot_comparison_errors`).
    results : dict
        Row label -> its :class:`~rlgdemod.DemodResult` (for :func:`rlgdemod.report.html.write_compare_report`).
    counts, truth : ndarray
        The unwrapped counts compared on, and the truth (or None).
    """

    rows: list
    reference: str
    meta: dict = field(default_factory=dict)
    errors: dict = field(default_factory=dict, repr=False)
    results: dict = field(default_factory=dict, repr=False)
    counts: Any = field(default=None, repr=False)
    truth: Any = field(default=None, repr=False)

    def format(self) -> str:
        """A plain text table, one row per method, units in the header."""
        m = self.meta
        head = (f"rlgdemod compare: {m.get('source', 'record')}, {m['n_samples']} samples at "
                f"{m['fs_hz']:g} Hz, errors against the {self.reference.replace('_', ' ')}, "
                f"first {m['settle_s']:g} s skipped")
        cells = [[h for _, h, _ in _COLUMNS]]
        for r in self.rows:
            cells.append([("n/a" if r.get(k) is None else fmt.format(r[k])) for k, _, fmt in _COLUMNS])
        widths = [max(len(c[i]) for c in cells) for i in range(len(_COLUMNS))]
        lines = [head]
        for j, row in enumerate(cells):
            lines.append("  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                                   for i, (c, w) in enumerate(zip(row, widths))))
            if j == 0:
                lines.append("  ".join("-" * w for w in widths))
        return "\n".join(lines)


def _settings_as_used(spec: _methods.Method, used: dict) -> dict:
    """The filter and method settings of a result's ``settings[0]`` (``used``), with what was
    chosen on the data written in, so that a core built from them is that result's configuration
    and nothing is tuned or measured again: kalman-iq's tuned ``iq_q_*`` (already in ``used``)
    with tuning off, integer-period's measured period."""
    s = {k: used[k] for k in (*DEFAULT_FILTER_SETTINGS, *spec.settings)}
    if "tune" in s:
        s["tune"] = False
    if s.get("period_samples") == "measure":
        s["period_samples"] = used["period_samples_used"]
    return s


def cost_core(method: str, used: dict, fs: float, pickoff: np.ndarray | None, z: np.ndarray):
    """The C core of the configuration a result reports (its ``settings[0]``, ``used``), built again
    without the yardstick FIR, which the method itself does not need: what the cost column times
    (and bench/bench_core_instructions.py counts instructions of), fed ``z[:COST_SAMPLES]``."""
    spec = _methods.get(method)
    s = _settings_as_used(spec, used)
    design = design_filters(fs, **{k: s[k] for k in DEFAULT_FILTER_SETTINGS})
    own = method_settings(spec, s, 0)
    m = min(z.size, COST_SAMPLES)
    ctx = _methods.AxisContext(fs=fs, design=design, settings={**design.settings, **own},
                               precision=used["precision"], fir_combination=used["fir_combination"],
                               pickoff=pickoff is not None, yardstick=False, first_chunk=z[:m])
    return spec.build(ctx)


def _cost_ns(method: str, used: dict, fs: float, pickoff: np.ndarray | None,
             z: np.ndarray) -> float:
    """Best-of wall time of :func:`cost_core` over the record's start, ns per sample."""
    core = cost_core(method, used, fs, pickoff, z)
    m = min(z.size, COST_SAMPLES)
    zz = np.ascontiguousarray(z[:m])
    pk = None if pickoff is None else np.ascontiguousarray(pickoff[:m], dtype=np.float64)
    out = [np.empty(m), np.empty(m), np.empty(m), np.empty((m, 2))]
    best = math.inf
    for _ in range(COST_REPEATS):
        core.reset()
        t0 = time.perf_counter()
        core.process(zz, pk, *out)
        best = min(best, time.perf_counter() - t0)
    return 1e9 * best / m


def _applicable(settings: dict, method: str) -> dict:
    own = set(_methods.get(method).settings)
    return {k: v for k, v in settings.items()
            if k in DEFAULT_FILTER_SETTINGS or k in own or k == "counter_bits"}


def compare(record, truth=None, fs: float | None = None, methods=None, *, pickoff=None,
            counter_bits: int | None = None, gyro: int | None = None,
            pulse_arcsec: float | None = None, settle_s: float | None = None,
            time_cost: bool = True, t=None, **settings) -> ComparisonTable:
    """Run every method on one record and score each the same way.

    Parameters
    ----------
    record : Record or array_like
        A :class:`rlgdemod.sim.simulator.Record` (its counts, truth, fs, counter width, pulse size and
        dither frequency are used unless given here), or the counts, pulses, shape ``(n,)`` or
        ``(n, axes)``.
    truth : array_like, optional
        True angle, pulses, same shape as the counts. Without one, errors and lags are measured
        against the time-aligned FIR ``fir[k + D]`` (the record's last D samples are dropped).
    fs : float, optional
        Sample rate, Hz: the Record's unless given here; required with an array.
    methods : sequence of str, optional
        Row labels (see the module docstring); default :data:`DEFAULT_ROWS` (+ pickoff rows).
    pickoff : array_like, optional
        An external dither pickoff, same shape as the counts (pulses of dither angle).
    counter_bits : int, optional
        The counts wrap at this width (a Record's own width by default).
    gyro : int
        Which gyro (column) of a record of several to compare (default 0). (``axis=``: its
        deprecated name.)
    pulse_arcsec : float, optional
        Arcsec per pulse (the Record's, else 0.466).
    settle_s : float, optional
        Skipped at the start, s (default: evaluate's, 0.25 s at the defaults).
    time_cost : bool
        Measure the C core's cost per sample (a few extra passes over the record's start).
    t : array_like, optional
        Each sample's time or sample number, for a record with missing samples (a Record's
        ``sample_numbers`` by default); passed to every method (see ``demodulate``).
    **settings
        Filter and method settings, passed to each method that has them (``dither_hz`` to all).

    Returns
    -------
    ComparisonTable
    """
    if "axis" in settings:
        warnings.warn("compare(axis=) is deprecated: use gyro=", DeprecationWarning, stacklevel=2)
        if gyro is not None:
            raise InputError("axis= and gyro= are the same thing: give gyro= only")
        gyro = settings.pop("axis")
    gyro = 0 if gyro is None else gyro
    source = "counts"
    if hasattr(record, "counts") and hasattr(record, "truth"):
        source = f"simulated {record.params.get('scenario', 'record')}" \
            if isinstance(getattr(record, "params", None), dict) else "record"
        counts = np.asarray(record.counts)
        truth = record.truth if truth is None else truth
        fs = record.fs if fs is None else fs
        counter_bits = getattr(record, "counter_bits", None) if counter_bits is None else counter_bits
        t = getattr(record, "sample_numbers", None) if t is None else t
        params = getattr(record, "params", {}) or {}
        if pulse_arcsec is None and "pulse_arcsec" in params:
            pulse_arcsec = params["pulse_arcsec"]
        if "dither_hz" not in settings and params.get("dither_hz") is not None:
            fd = params["dither_hz"]
            settings["dither_hz"] = fd[gyro] if isinstance(fd, (list, tuple)) else fd
    else:
        counts = np.asarray(record)
    fs = check_sample_rate(fs)
    pulse_arcsec = 0.466 if pulse_arcsec is None else float(pulse_arcsec)
    if counts.ndim == 2:
        if not 0 <= gyro < counts.shape[1]:
            raise InputError(f"gyro {gyro} out of range: the record has {counts.shape[1]} gyros")
        counts = counts[:, gyro]
        truth = None if truth is None else np.asarray(truth)[:, gyro]
        pickoff = None if pickoff is None else np.asarray(pickoff)[:, gyro]
    elif counts.ndim != 1:
        raise InputError(f"counts must be (samples,) or (samples, axes), got shape {counts.shape}")
    z = as_counts(counts)
    if counter_bits is not None and counter_bits < 64:
        z = CounterUnwrapper(counter_bits).process(z)
    if truth is not None:
        truth = np.asarray(truth, dtype=np.float64)
        if truth.shape != z.shape:
            raise InputError(f"truth has shape {truth.shape}, the counts {z.shape}")
        truth = truth_on_counter_scale(truth, z[:1], counter_bits)
    if pickoff is not None:
        pickoff = np.asarray(pickoff, dtype=np.float64)
        if pickoff.shape != z.shape:
            raise InputError(f"pickoff has shape {pickoff.shape}, the counts {z.shape}")
    if methods is None:
        methods = list(DEFAULT_ROWS)
        if pickoff is not None:
            methods += [f"{m}/pickoff" for m in ("kalman", "lms", "rls")]
    elif isinstance(methods, str):
        methods = [m.strip() for m in methods.split(",") if m.strip()]
    parsed = [(label, *parse_label(label)) for label in methods]
    if not parsed:
        raise InputError("no methods to compare")
    valid = set(DEFAULT_FILTER_SETTINGS)
    for spec in _methods.REGISTRY.values():
        valid |= set(spec.settings)
    unknown = sorted(set(settings) - valid)
    if unknown:
        raise InputError(f"unknown setting(s) {', '.join(unknown)}; valid: {', '.join(sorted(valid))}")

    if "dither_hz" not in settings:
        # Configure once from the data, so that every method sees the same dither and filters.
        found = _autoconfig.detect_dither(z, fs)[0]["dither_hz"]
        settings = {**_autoconfig.filter_settings(fs, found), **settings}

    results = {}
    for label, method, zero_lag, with_pickoff in parsed:
        if with_pickoff and pickoff is None:
            raise InputError(f"row {label!r} needs a pickoff (pickoff=...)")
        results[label] = demodulate(z, fs=fs, method=method, fir_combination=zero_lag,
                                    pickoff=pickoff if with_pickoff else None, t=t,
                                    **_applicable(settings, method))
    delay = next(iter(results.values())).delay
    if truth is not None:
        reference, ref, n_eval = "truth", truth, z.size
    else:
        fir = next(iter(results.values())).fir
        reference, ref, n_eval = "aligned_fir", fir[delay:], z.size - delay

    rows, errors = [], {}
    settle_used = None
    dither_hz = settings["dither_hz"]
    for label, method, zero_lag, with_pickoff in parsed:
        res = results[label]
        view = _Trimmed(res, n_eval)
        m = evaluate(view, ref[:n_eval], counts=z[:n_eval].astype(np.float64),
                     pulse_arcsec=pulse_arcsec, settle_s=settle_s, dither_hz=dither_hz)
        settle_used = m["settle_s"]
        ax = m["axes"][0]
        vt, dith = ax["vs_truth"], ax.get("dither", {})
        s0 = m["settle_samples"]
        err = res.zero_lag[:n_eval] - ref[:n_eval]
        errors[label] = np.where(np.arange(n_eval) < s0, np.nan, err)
        row: dict[str, Any] = {
            "method": label,
            "err_rms_pulses": vt["zero_lag_err_rms_pulses"],
            "err_rms_arcsec": vt["zero_lag_err_rms_arcsec"],
            "err_max_pulses": vt["zero_lag_err_max_abs_pulses"],
            "err_max_arcsec": vt["zero_lag_err_max_abs_arcsec"],
            "lag_samples": vt["zero_lag_lag_samples"],
            "lag_ms": vt["zero_lag_lag_ms"],
            "residual_dither_db": dith.get("zero_lag_residual_dither_db"),
            "cost_ns_per_sample": (_cost_ns(method, res.settings[0], fs,
                                            pickoff if with_pickoff else None, z)
                                   if time_cost else None),
            "summary": _methods.REGISTRY[method].summary,
            "rejected": sum(res.n_rejected),  # samples the read-error guard held
        }
        rows.append(row)
    meta = {"fs_hz": fs, "n_samples": int(z.size), "settle_s": settle_used,
            "pulse_arcsec": pulse_arcsec, "dither_hz": float(dither_hz), "source": source}
    return ComparisonTable(rows=rows, reference=reference, meta=meta, errors=errors,
                           results=results, counts=z, truth=truth)


class _Trimmed:
    """A DemodResult's first n samples, for evaluate (against the aligned FIR the last D go)."""

    def __init__(self, res, n):
        self.zero_lag, self.fir, self.stripped = res.zero_lag[:n], res.fir[:n], res.stripped[:n]
        self.delay, self.fs, self.method, self.settings = res.delay, res.fs, res.method, res.settings
