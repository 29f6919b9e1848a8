"""Heavy dependencies imported when first used, not when rlgdemod is.

``import scipy.signal`` takes over a second (it pulls in scipy.stats, optimize, interpolate...), so
that ``import rlgdemod`` and ``rlgdemod --help`` would wait for it while only a filter design, the
simulator or kalman-iq's Riccati solution needs it. This module is the package's one way of
deferring such an import (the architecture keeps imports at the top of a module otherwise):

>>> from rlgdemod.lazy import lazy_module
>>> sig = lazy_module("scipy.signal")     # nothing imported yet
>>> round(float(sig.remez(5, [0, 0.1, 0.2, 0.5], [1, 0]).sum()), 6) > 0   # imported here
True

``tests/test_api.py`` checks that ``import rlgdemod`` leaves scipy.signal unimported.
"""

from __future__ import annotations

import importlib
import types

__all__ = ["lazy_module"]


class _LazyModule(types.ModuleType):
    """A stand-in for module ``name``: the first attribute read imports it; every read after that
    is the module's own attribute (one dictionary look-up more than a plain import)."""

    def __init__(self, name: str):
        super().__init__(name)
        self.__dict__["_lazy_target"] = None

    def _load(self) -> types.ModuleType:
        target = self.__dict__["_lazy_target"]
        if target is None:
            target = importlib.import_module(self.__name__)
            self.__dict__["_lazy_target"] = target
        return target

    def __getattr__(self, attr: str):
        return getattr(self._load(), attr)

    def __repr__(self) -> str:
        state = "imported" if self.__dict__["_lazy_target"] is not None else "not yet imported"
        return f"<lazy module {self.__name__!r} ({state})>"


def lazy_module(name: str) -> types.ModuleType:
    """Module ``name``, imported on the first attribute access (``sig.remez`` imports scipy.signal)."""
    return _LazyModule(name)
