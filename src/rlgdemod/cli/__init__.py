"""The ``rlgdemod`` command: one module per sub-command, :mod:`rlgdemod.cli.main` dispatches.

Every command module has the same two functions, ``add_arguments(parser)`` (its docstring a doctest
of the parser) and ``run(args)``: that shape repeats by design. A flag that commands share with one
meaning is declared once in :mod:`rlgdemod.cli.args`; one whose file means something else in each
command (``--truth``, ``--pickoff``, ``--counts``) is declared, with its own help, in each.
"""

from rlgdemod.cli.main import main

__all__ = ["main"]
