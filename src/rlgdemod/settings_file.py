"""Settings that travel: what a run's configuration and tuning found (each gyro's dither
frequency, the filters designed for it, kalman-iq's tuned noise and vibration modes), saved as
JSON and given back, so that a real-time loop computes exactly the batch run's output.

``rlgdemod demod --save-settings FILE`` writes one (:func:`save_settings`), ``--settings FILE``
and ``Demodulator(fs, settings=...)`` / ``demodulate(..., settings=...)`` take it back (a
:class:`SavedSettings`, as :func:`load_settings` reads it, or the file's path). With every setting
given, nothing is configured from the data again: any split of a record, in chunks of any size
from its first sample, gives the saved run's output bit for bit.

The file holds, besides the format's name and version: ``method``, ``fs_hz``,
``fir_combination``, ``pickoff``, ``gyro_names`` and, per gyro, ``settings`` (every setting the
method takes, with the value the run used: for kalman-iq the vibration modes its design held,
``iq_vibration_hz`` and ``iq_q_vibration``, too), ``tuned`` (kalman-iq: its ``iq_q_*`` were chosen
by tuning, so the read-error guard treats the design as tuned, as in the run) and ``found`` (what
configuration and tuning reported: the dither found, the tuning's candidates and choice; for the
reader, not read back).

This module sits below :mod:`rlgdemod.api` and :mod:`rlgdemod.io` (both use it); it reads and
writes JSON with the standard library.

Examples
--------
>>> import numpy as np, os, tempfile
>>> from rlgdemod import demodulate, Demodulator
>>> k = np.arange(24000)
>>> counts = np.round(0.3 * k + 400 * np.sin(2 * np.pi * 343 * k / 4000)).astype(np.int64)
>>> batch = demodulate(counts, fs=4000.0)                 # the dither found, the noise tuned
>>> path = os.path.join(tempfile.mkdtemp(), "run.json")
>>> save_settings(path, SavedSettings.from_run(batch.settings))
>>> live = Demodulator(fs=4000.0, settings=load_settings(path))
>>> parts = [live.process(c).zero_lag for c in np.array_split(counts, 6000)]   # 4 samples each
>>> bool(np.array_equal(np.concatenate(parts), batch.zero_lag))
True
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rlgdemod import settings as _settings
from rlgdemod.errors import InputError

__all__ = ["SavedSettings", "save_settings", "load_settings", "as_saved", "FORMAT",
           "FORMAT_VERSION", "TUNED_KEYS"]

#: What the file says it is, and the version of its layout.
FORMAT = "rlgdemod settings"
FORMAT_VERSION = 1

#: kalman-iq's settings that tuning chooses (methods.registry.IQ_TUNED_KEYS).
TUNED_KEYS = ("iq_q_body", "iq_q_envelope", "iq_q_phasor")

# Settings that are how the counts reach the demodulator, not what it found: a batch run's reader
# unwraps the counter itself, so its counter_bits is the reader's (kept in "found").
_NOT_SAVED = ("counter_bits",)

# Settings a run's settings may lack: an output written before kalman-iq's vibration modes were
# settings (its modes, if any, were in iq_vibration_hz alone, at the one iq_q_vibration there was);
# left out of the file, they take their defaults. (tune: saved as False for kalman-iq.)
_MAY_LACK = ("tune", "iq_vibration_hz", "iq_q_vibration")


def _plain(x):
    """Numbers as JSON keeps them (a float's repr round-trips exactly); numpy scalars as Python."""
    if isinstance(x, np.ndarray):
        x = x.tolist()
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


@dataclass(frozen=True)
class SavedSettings:
    """A run's configuration, complete: see the module docstring for the fields."""

    method: str
    fs_hz: float
    gyros: tuple  # one {setting: value} per gyro
    tuned: tuple  # one bool per gyro
    fir_combination: bool = False
    pickoff: bool = False
    gyro_names: tuple | None = None
    found: tuple = field(default=(), compare=False)

    @property
    def n_gyros(self) -> int:
        return len(self.gyros)

    @classmethod
    def from_run(cls, settings: list, gyro_names=None) -> SavedSettings:
        """From a run's settings (``DemodResult.settings`` or ``Demodulator.settings``: one dict
        per gyro, as the demodulator reports them after its first chunk)."""
        if not settings or not all(isinstance(s, dict) for s in settings):
            raise InputError("no settings to save: the run has not configured yet (process a "
                             "chunk first)")
        first = settings[0]
        method = str(first.get("method"))
        names = [n for n in _settings.method_settings(method) if n not in _NOT_SAVED]
        gyros, tuned, found = [], [], []
        for i, s in enumerate(settings):
            missing = [n for n in names if n not in s and n not in _MAY_LACK]
            if missing:
                raise InputError(f"gyro {i}: the run's settings lack {', '.join(missing)}")
            own = {n: _plain(s[n]) for n in names if n in s}
            if "period_samples_used" in s:  # integer-period's "measure": what it measured
                own["period_samples"] = float(s["period_samples_used"])
            tuning = s.get("tuning") or {}
            if method == "kalman-iq":
                own["tune"] = False  # the iq_q_* are given: what tuning chose, or the defaults
            gyros.append(own)
            tuned.append("chosen" in tuning)
            found.append(_plain({k: s[k] for k in ("autoconfig", "tuning", "input_counter_bits",
                                                   "counter_bits") if k in s}))
        return cls(method=method, fs_hz=float(first["fs_hz"]), gyros=tuple(gyros),
                   tuned=tuple(tuned), fir_combination=bool(first.get("fir_combination")),
                   pickoff=bool(first.get("pickoff")),
                   gyro_names=None if gyro_names is None else tuple(str(g) for g in gyro_names),
                   found=tuple(found))

    def keywords(self) -> dict:
        """The settings as ``demodulate`` keywords: a list per setting, one value per gyro (a
        value None is left out: not given)."""
        names = dict.fromkeys(n for g in self.gyros for n in g)
        out = {}
        for n in names:
            values = [g.get(n) for g in self.gyros]
            if all(v is None for v in values):
                continue
            if any(v is None for v in values):
                raise InputError(f"settings file: setting {n} is given for some gyros only")
            out[n] = values
        return out

    def check_run(self, fs: float, method: str | None, fir_combination, pickoff: bool,
                  n_gyros: int | None) -> tuple[str, bool]:
        """The method and fir_combination of a demodulator made with these settings and the
        arguments given (None: the file's); an InputError when they disagree with the file."""
        if not math.isclose(float(fs), self.fs_hz, rel_tol=1e-12):
            raise InputError(f"the settings are for fs {self.fs_hz:g} Hz (their filters are "
                             f"designed for it), the counts are at {float(fs):g} Hz")
        if method is not None and method != self.method and \
                {method, self.method} != {"kalman", "kalman-paper"}:
            raise InputError(f"the settings are for method {self.method!r}, not {method!r}")
        if fir_combination is not None and bool(fir_combination) != self.fir_combination:
            raise InputError(f"the settings are for fir_combination={self.fir_combination}, not "
                             f"{bool(fir_combination)}")
        if bool(pickoff) != self.pickoff:
            raise InputError(f"the settings are for a run {'with' if self.pickoff else 'without'} "
                             f"a pickoff reference (pickoff={self.pickoff})")
        if n_gyros is not None and n_gyros != self.n_gyros:
            raise InputError(f"the settings are for {self.n_gyros} gyro(s), not {n_gyros}")
        return (method or self.method), self.fir_combination

    def to_json(self) -> dict:
        return {"format": FORMAT, "version": FORMAT_VERSION, "method": self.method,
                "fs_hz": self.fs_hz, "n_gyros": self.n_gyros,
                "fir_combination": self.fir_combination, "pickoff": self.pickoff,
                "gyro_names": None if self.gyro_names is None else list(self.gyro_names),
                "gyros": [{"settings": dict(g), "tuned": bool(t), "found": f}
                          for g, t, f in zip(self.gyros, self.tuned,
                                             self.found or [{}] * self.n_gyros)]}

    @classmethod
    def from_json(cls, data, where: str = "settings") -> SavedSettings:
        """From :meth:`to_json`'s dict (a loaded file); an InputError naming ``where`` and what is
        wrong otherwise."""
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise InputError(f"{where}: not an rlgdemod settings file (no \"format\": "
                             f"\"{FORMAT}\"; write one with rlgdemod demod --save-settings)")
        if data.get("version") != FORMAT_VERSION:
            raise InputError(f"{where}: settings file version {data.get('version')!r}, this "
                             f"rlgdemod reads version {FORMAT_VERSION}")
        try:
            gyros = data["gyros"]
            method = str(data["method"])
            fs = float(data["fs_hz"])
            if not isinstance(gyros, list) or not gyros or \
                    not all(isinstance(g.get("settings"), dict) for g in gyros):
                raise ValueError("'gyros' must be a list of {\"settings\": {...}}")
            names = data.get("gyro_names")
            saved = cls(method=method, fs_hz=fs,
                        gyros=tuple(dict(g["settings"]) for g in gyros),
                        tuned=tuple(bool(g.get("tuned", False)) for g in gyros),
                        fir_combination=bool(data.get("fir_combination", False)),
                        pickoff=bool(data.get("pickoff", False)),
                        gyro_names=None if names is None else tuple(str(n) for n in names),
                        found=tuple(g.get("found", {}) for g in gyros))
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise InputError(f"{where}: malformed settings file ({exc})") from None
        try:
            _settings.check_known(saved.keywords(), method)
        except InputError as exc:
            raise InputError(f"{where}: {exc}") from None
        return saved


def save_settings(path, saved: SavedSettings) -> None:
    """Write ``saved`` to ``path`` as JSON (beside it first, then renamed: never half a file)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(saved.to_json(), fh, indent=1, allow_nan=False)
            fh.write("\n")
        os.replace(tmp, path)
    except OSError as exc:
        raise InputError(f"{path}: cannot write the settings ({exc.strerror or exc})") from None
    finally:
        tmp.unlink(missing_ok=True)


#: What an output's metadata says it is (rlgdemod.io.writers: a CSV's sidecar).
OUTPUT_FORMAT = "rlgdemod demodulated output"


def load_settings(path) -> SavedSettings:
    """Read a settings file written by :func:`save_settings` (``demod --save-settings``), or
    take the settings of a run from its output: an ``.npz`` that ``rlgdemod demod`` or
    ``batch`` wrote, or a CSV output's JSON sidecar (``out.csv.json``)."""
    path = Path(path)
    if path.suffix.lower() == ".npz":
        try:
            with np.load(path, allow_pickle=False) as z:
                runs = json.loads(str(z["settings"]))
                names = [str(g) for g in z["gyro_names"]] if "gyro_names" in z.files else None
        except (OSError, ValueError, KeyError) as exc:
            raise InputError(f"{path}: not an rlgdemod output with its settings ({exc})") from None
        return SavedSettings.from_run(runs, gyro_names=names)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"{path}: cannot read the settings ({exc.strerror or exc})") from None
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise InputError(f"{path}: not JSON ({exc})") from None
    if isinstance(data, dict) and data.get("format") == OUTPUT_FORMAT:  # a CSV output's sidecar
        return SavedSettings.from_run(data.get("settings") or [], data.get("gyro_names"))
    return SavedSettings.from_json(data, str(path))


def as_saved(settings) -> SavedSettings | None:
    """``settings=`` as a :class:`SavedSettings` when it is one, its JSON dict or a settings
    file's path; None for anything else (typed settings objects)."""
    if isinstance(settings, SavedSettings):
        return settings
    if isinstance(settings, (str, os.PathLike)):
        return load_settings(settings)
    if isinstance(settings, dict):
        return SavedSettings.from_json(settings)
    return None
