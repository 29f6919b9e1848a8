"""Figures of merit: error against truth and against the time-aligned FIR, residual dither, Allan
deviation, and every method compared on one record.

``kernels`` (the numerical pieces: block statistics, lag search, Allan deviation) is the bottom of
the package, ``spectra`` (the amplitude spectrum) and ``inputs`` (the checks of the inputs) on it;
``evaluation`` assembles the metrics of one record from them, running its passes two at a time with ``passes``; ``table`` prints them,
``comparison`` runs every method on one record.
"""

from rlgdemod.metrics.evaluation import evaluate
from rlgdemod.metrics.kernels import oadev
from rlgdemod.metrics.table import format_table

__all__ = ["evaluate", "format_table", "oadev"]
