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

from rlgdemod.api import METHODS, Demodulator, demodulate
from rlgdemod.result import DemodResult
from rlgdemod.errors import CoreError, InputError

__version__ = "0.1.0"

__all__ = ["METHODS", "CoreError", "DemodResult", "Demodulator", "InputError", "demodulate",
           "__version__"]
