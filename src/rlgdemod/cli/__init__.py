"""The ``rlgdemod`` command: one module per sub-command, :mod:`rlgdemod.cli.main` dispatches."""

from rlgdemod.cli.main import main

__all__ = ["main"]
