"""Exports of a configured demodulator for other targets: C tables for firmware."""

from rlgdemod.export.c_config import CExport, export_c, export_c_from_demodulator

__all__ = ["CExport", "export_c", "export_c_from_demodulator"]
