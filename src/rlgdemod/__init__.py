"""rlgdemod: zero-latency demodulation of mechanically dithered ring laser gyroscopes.

The API, at a glance:

* :func:`demodulate` (counts, fs, method, zero_lag, pickoff, **settings) -> :class:`DemodResult`:
  one record; :data:`METHODS` lists the methods (docs/methods.md: their equations).
* :class:`Demodulator`: the same, streaming: ``.process(chunk)``, ``.reset()``.
* :mod:`rlgdemod.design.filters`: the FIR low-pass and band-pass dither reference, with their reports.
* :mod:`rlgdemod.methods.reference`: plain NumPy implementations, for cross-checks.
* :mod:`rlgdemod.sim.simulator`: a dithered-RLG simulator with ground truth and named scenarios.
* :mod:`rlgdemod.metrics.evaluation`: the paper's figures of merit and error against truth.
* :mod:`rlgdemod.metrics.comparison`: every method on the same record, side by side (``rlgdemod compare``).
* :mod:`rlgdemod.io`: reading counter recordings (.npy, .npz, .csv, raw int16/32/64) and writing results.
* :mod:`rlgdemod.viz`: the seed paper's figures 2-6 and more: ``figure_data`` (NumPy) and ``figures``
  (matplotlib).
* :mod:`rlgdemod.report.html`: ``write_report`` / ``write_compare_report``, a self-contained HTML report.

Units: angles in pulses (one pulse = 0.466 arcsec on the seed paper's 90-type gyro), rates in Hz.
"""

from __future__ import annotations

import importlib
import sys
from typing import TYPE_CHECKING

__version__ = "0.1.0"

__all__ = ["METHODS", "CoreError", "DemodResult", "Demodulator", "InputError", "demodulate",
           "__version__"]

if TYPE_CHECKING:  # for readers and type checkers; at run time the names come from __getattr__
    from rlgdemod.api import METHODS, Demodulator, demodulate
    from rlgdemod.errors import CoreError, InputError
    from rlgdemod.result import DemodResult

#: where each name of the API lives
_API = {"METHODS": "rlgdemod.api", "Demodulator": "rlgdemod.api", "demodulate": "rlgdemod.api",
        "DemodResult": "rlgdemod.result", "CoreError": "rlgdemod.errors",
        "InputError": "rlgdemod.errors"}


def _importing_rlgdemod() -> bool:
    """Whether a module of the package is being imported now (a ``from rlgdemod import settings``
    inside one asks this module for the attribute before it imports the sub-module)."""
    return any(getattr(getattr(m, "__spec__", None), "_initializing", False)
               for name, m in list(sys.modules.items()) if name.startswith("rlgdemod."))


def __getattr__(name: str):
    """The API, imported at its first use (PEP 562): ``import rlgdemod`` costs only itself, so that
    ``rlgdemod --help`` and a program that imports the package but demodulates later do not wait for
    numpy and the core. A sub-package named (``rlgdemod.design``) is imported then; from outside
    the package, the API is imported first, and with it every sub-package it uses, so that
    ``rlgdemod.methods.kalman_iq`` and the like are there as they were when ``import rlgdemod``
    imported the API."""
    if name.startswith("__"):
        raise AttributeError(f"module 'rlgdemod' has no attribute {name!r}")
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value  # read once: later reads are plain attributes
        return value
    if "rlgdemod.api" not in sys.modules and not _importing_rlgdemod():
        importlib.import_module("rlgdemod.api")
        if name in globals():  # a sub-package that importing the API has set on the package
            return globals()[name]
    try:
        return importlib.import_module(f"rlgdemod.{name}")
    except ModuleNotFoundError as e:
        if e.name != f"rlgdemod.{name}":
            raise  # the sub-package exists but something it imports does not
        raise AttributeError(f"module 'rlgdemod' has no attribute {name!r}") from None


def __dir__():
    return sorted(set(globals()) | set(__all__))
