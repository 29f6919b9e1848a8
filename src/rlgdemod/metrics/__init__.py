"""Figures of merit: error against truth and against the time-aligned FIR, residual dither, Allan
deviation, and every method compared on one record.
"""

from rlgdemod.metrics.evaluation import evaluate, format_table, oadev

__all__ = ["evaluate", "format_table", "oadev"]
