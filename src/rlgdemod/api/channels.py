"""One gyro's part of a Demodulator: the user's settings split per gyro (:func:`split_per_gyro`),
what the first chunk configures (:class:`Configurator`: the dither frequency found, the filters
for it) and each gyro's filters, compiled core and counter unwrapper (:class:`GyroChannel`)."""

from __future__ import annotations

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod.api.checks import API_KEYWORDS
from rlgdemod.core.counter import MAX_AXES, CounterUnwrapper
from rlgdemod.design import autoconfig as _autoconfig
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS, FilterDesign, design_filters
from rlgdemod.errors import CoreError, InputError
from rlgdemod.methods import registry as _methods

# A stripper that keeps blowing up for this long (recoveries never more than ~1 s apart) has
# settings unstable for the record: an error, not a note. One glitch makes a shorter burst, while
# the band-pass reference rings down below what the stripper can follow (with the default
# settings at 4 kHz: a 2^20-pulse jump 0.2 s, 2^30 0.8 s, 2^40 1.4 s).
UNSTABLE_BURST_S = 2.0

#: What asking for the design before the first chunk gets, when the first chunk designs it.
NO_DITHER_YET = ("without dither_hz the dither frequency is found in the first chunk: call "
                  "process() (or configure()) first, or give dither_hz")


# --------------------------------------------------------------------------------------------------
# settings, per gyro


def is_per_gyro(value, name: str | None = None) -> bool:
    """Whether ``value`` (of setting ``name``) gives each gyro its own: a list, but for a setting
    whose value is a list itself (iq_vibration_hz) a list of lists (rlgdemod.settings.per_gyro)."""
    if name is not None:
        return _settings.per_gyro(name, value)
    return isinstance(value, (list, tuple, np.ndarray)) and not isinstance(value, str)


def split_per_gyro(settings: dict, n_gyros: int, method: str) -> list[dict]:
    """One complete settings dict per gyro (defaults filled in); a list/tuple value gives each gyro
    its own. An unknown setting is an InputError naming it and its close matches."""
    spec = _methods.get(method)
    own = {k: v[0] for k, v in spec.settings.items()}
    common = {**DEFAULT_FILTER_SETTINGS, **_settings.defaults(_settings.InputSettings)}
    _settings.check_known(settings, method, valid=(*common, *own), extra=API_KEYWORDS)
    per_gyro = []
    for gyro in range(n_gyros):
        s = {**DEFAULT_FILTER_SETTINGS, **own, **_settings.defaults(_settings.InputSettings)}
        for key, value in settings.items():
            if is_per_gyro(value, key):
                if len(value) != n_gyros:
                    raise InputError(f"setting {key} has {len(value)} values for {n_gyros} gyros")
                value = value[gyro]
                if isinstance(value, np.generic):
                    value = value.item()
            s[key] = value
        per_gyro.append(s)
    return per_gyro


def method_settings(method: _methods.Method, s: dict, gyro: int) -> dict:
    """The method's own settings of ``s`` (one gyro's), each checked."""
    return {key: check(key, s[key], gyro) for key, (_, check) in method.settings.items()}


class Configurator:
    """The user's settings, and what the first chunk configures: each gyro's dither frequency
    (found in its first second when ``dither_hz`` is not given) and the filters designed for it;
    the other gyros' frequencies as each one's coupled tones."""

    def __init__(self, fs: float, method: str, settings: dict):
        self.fs, self.method = fs, method
        self.settings = settings
        self.given = frozenset(settings)

    @property
    def finds_dither(self) -> bool:
        return "dither_hz" not in self.given

    def per_gyro(self, n_gyros: int) -> list[dict]:
        return split_per_gyro(self.settings, n_gyros, self.method)

    def configure(self, n_gyros: int, counts: np.ndarray | None = None):
        """``[(settings, autoconfig report or None, coupled_hz)]``, one per gyro."""
        if not 1 <= n_gyros <= MAX_AXES:
            raise InputError(f"n_gyros must be 1 to {MAX_AXES}, got {n_gyros} (counts are samples "
                             f"x gyros)")
        per_gyro = self.per_gyro(n_gyros)
        autos: list[dict] = [{} for _ in range(n_gyros)]
        if self.finds_dither:
            if counts is None:
                raise InputError(NO_DITHER_YET)
            autos = self._find_dither(per_gyro, counts)
        hz = [float(s["dither_hz"]) for s in per_gyro]
        coupled = [tuple(h for j, h in enumerate(hz) if j != i) for i in range(n_gyros)]
        if n_gyros > 1:  # the other gyros' dither, seen through the mechanical coupling
            for a, c in zip(autos, coupled):
                a["coupled_hz"] = list(c)
        return [(s, a or None, c) for s, a, c in zip(per_gyro, autos, coupled)]

    def _find_dither(self, per_gyro: list[dict], counts: np.ndarray) -> list[dict]:
        """Fill each gyro's dither_hz and the filter settings not given from its first second."""
        z = counts if counts.ndim == 2 else counts[:, None]
        # only the detection's first second is read: not a copy of the whole first chunk (2^23
        # samples from the command line); unwrapping a prefix gives the same prefix
        z = z[:max(int(round(_autoconfig.DETECT_SECONDS * self.fs)), 2)]
        z = np.stack([z[:, i] if s["counter_bits"] is None else
                      CounterUnwrapper(s["counter_bits"]).process(z[:, i])
                      for i, s in enumerate(per_gyro)], axis=1)
        autos = []
        for s, found in zip(per_gyro, _autoconfig.detect_dither(z, self.fs)):
            f = found["dither_hz"]
            for key, value in _autoconfig.filter_settings(self.fs, f).items():
                if key not in self.given:
                    s[key] = value
            autos.append({"dither_hz_found": f,
                          "dither_amplitude_pulses": found["amplitude_pulses"],
                          "dither_peak_db": found["peak_db"],
                          "detect_samples": found["samples_used"],
                          "fs_notes": _autoconfig.check_fs(self.fs, f),
                          **_autoconfig.integer_period_samples(self.fs, f)})
        return autos

    def needs_data(self, n_gyros: int) -> bool:
        """Whether the first chunk configures something (see :attr:`Demodulator.needs_data`)."""
        if self.finds_dither:
            return True
        spec = _methods.get(self.method)
        return any(spec.needs_data({k: s[k] for k in spec.settings}, self.given)
                   for s in self.per_gyro(n_gyros))

    def delay(self, n_gyros: int) -> int:
        """The FIR's delay from the settings alone (``dither_hz`` given)."""
        s = self.per_gyro(n_gyros)[0]
        return design_filters(self.fs, **{k: s[k] for k in DEFAULT_FILTER_SETTINGS}).delay_samples


# --------------------------------------------------------------------------------------------------
# one gyro


class GyroChannel:
    """Everything one gyro needs: its filter design, its compiled core (built now, or from the first
    chunk when a setting is measured or tuned on the data), its counter unwrapper, and every
    setting it uses (``settings``)."""

    def __init__(self, fs: float, s: dict, gyro: int, method: _methods.Method,
                 fir_combination: bool, pickoff: bool, given: frozenset = frozenset(),
                 coupled_hz: tuple = (), auto: dict | None = None, tuned_before: bool = False):
        filt = {k: s[k] for k in DEFAULT_FILTER_SETTINGS}
        try:
            self.design: FilterDesign = design_filters(fs, **filt)
        except InputError as e:
            raise InputError(f"gyro {gyro}: {e}" if gyro else str(e)) from None
        own = method_settings(method, s, gyro)
        precision = s["precision"]
        if precision not in ("double", "float"):
            raise InputError(f"precision must be 'double' or 'float', got {precision!r}")
        guard = s["guard"]
        if not isinstance(guard, (bool, np.bool_)):
            raise InputError(f"guard must be True or False, got {guard!r}")
        self.ctx = _methods.AxisContext(fs=fs, design=self.design,
                                        settings={**self.design.settings, **own}, precision=precision,
                                        fir_combination=fir_combination, pickoff=pickoff,
                                        coupled_hz=tuple(coupled_hz), given=frozenset(given),
                                        guard=bool(guard), tuned_before=bool(tuned_before),
                                        gyro=gyro)
        self.method = method
        self.built_from_data = method.needs_data(own, frozenset(given))
        self.core = None if self.built_from_data else self._build_core()
        self.unwrapper = CounterUnwrapper(s["counter_bits"]) if s["counter_bits"] is not None else None
        self.settings = {**self.design.settings, **own, "counter_bits": s["counter_bits"],
                         "precision": precision, "guard": bool(guard), "fs_hz": fs,
                         "delay_samples": self.design.delay_samples,
                         "method": method.name, "fir_combination": fir_combination,
                         "pickoff": pickoff, "gain_names": list(method.gain_names),
                         "fir_report": self.design.fir_report,
                         "bandpass_report": self.design.bandpass_report}
        self.settings["recoveries"] = 0  # a blown-up stripper re-initialised (count_recoveries)
        if auto:
            self.settings["autoconfig"] = auto
        self._report()

    def _build_core(self):
        """The method's compiled core; a configuration the core or the design refuses is the
        user's settings' fault: an InputError that names the method."""
        try:
            return self.method.build(self.ctx)
        except (CoreError, ArithmeticError, ValueError, np.linalg.LinAlgError) as e:
            if isinstance(e, InputError):
                if str(e).startswith("setting "):  # one the core refused (binding._blame)
                    raise InputError(f"method {self.method.name!r} cannot run with these "
                                     f"settings: {e}") from None
                raise
            raise InputError(f"method {self.method.name!r} cannot run with these settings "
                             f"({type(e).__name__}: {e}); check the values given") from None

    def _report(self) -> None:
        """Merge what the core chose or measured (tuning, the tracked frequency) into settings."""
        if self.core is not None:
            self.settings.update(getattr(self.core, "report", {}))

    def reset(self) -> None:
        if self.core is not None:
            self.core.reset()
        if self.unwrapper is not None:
            self.unwrapper.reset()
        self.settings["recoveries"] = 0

    def _build_from(self, z: np.ndarray, gaps: np.ndarray | None = None) -> None:
        """Build the core from the record's first chunk ``z`` (unwrapped counts; ``gaps``: the
        samples missing before each, or None)."""
        self.ctx.first_chunk = z
        self.ctx.first_chunk_gaps = gaps
        self.core = self._build_core()
        self.ctx.first_chunk = None
        self.ctx.first_chunk_gaps = None
        if "period_samples_used" in self.ctx.settings:
            self.settings["period_samples_used"] = self.ctx.settings["period_samples_used"]
        self._report()

    def configure(self, counts: np.ndarray, gaps: np.ndarray | None = None) -> None:
        """Build the core from the record's start ``counts`` as :meth:`process` would from them,
        leaving the stream's unwrapper where it is (at the start)."""
        if self.core is None:
            bits = self.settings["counter_bits"]
            z = CounterUnwrapper(bits).process(counts) if bits is not None else counts
            self._build_from(np.ascontiguousarray(z, dtype=np.int64), gaps)

    def process(self, counts: np.ndarray, pickoff: np.ndarray | None,
                gaps: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        z = self.unwrapper.process(counts) if self.unwrapper is not None else counts
        z = np.ascontiguousarray(z, dtype=np.int64)
        if self.core is None:
            self._build_from(z, gaps)
        n = z.shape[0]
        zl, fir, st = np.empty(n), np.empty(n), np.empty(n)
        gains = np.empty((n, 2))
        rejected = np.zeros(n, dtype=np.uint8)
        pk = None if pickoff is None else np.ascontiguousarray(pickoff, dtype=np.float64)
        if getattr(self.core, "guarded", False):
            self.core.process(z, pk, zl, fir, st, gains, gaps=gaps, rejected=rejected)
        elif gaps is not None and gaps.any():
            raise InputError(f"method {self.method.name!r} cannot bridge missing samples (its core "
                             f"takes no gaps)")
        else:  # a registered method of its own, without the guard
            self.core.process(z, pk, zl, fir, st, gains)
        self._report()
        self.count_recoveries()
        return zl, fir, st, gains, rejected.astype(bool)

    def count_recoveries(self) -> None:
        """The core's count of a stripper (or estimator) that blew up and was re-initialised from
        the data (rlgd_*_step: a dither estimate not finite or beyond 2^30 pulses, from one absurd
        sample or settings unstable for the data), kept in settings["recoveries"]."""
        count = self.core.recoveries() if hasattr(self.core, "recoveries") else 0
        self.settings["recoveries"] = int(count)

    def unstable_since(self, record_samples: int | None = None) -> int | None:
        """The sample from which the stripper keeps blowing up (a burst of recoveries longer than
        UNSTABLE_BURST_S, or than half of a whole record of ``record_samples``: settings unstable
        for the data, not one bad sample), or None."""
        if not self.settings.get("recoveries") or not hasattr(self.core, "recovery_burst"):
            return None
        first, last = self.core.recovery_burst()
        limit = UNSTABLE_BURST_S * self.settings["fs_hz"]
        if record_samples is not None:
            limit = min(limit, 0.5 * record_samples)
        return first if first >= 0 and last - first >= limit else None




