"""The parser class of the command and its sub-commands, apart from :mod:`rlgdemod.cli.args` so that
``rlgdemod --help`` imports argparse and nothing of the package's numerical side.

>>> CommandParser(prog="rlgdemod").parse_args([])
Namespace()
"""

from __future__ import annotations

import argparse

__all__ = ["CommandParser"]


class CommandParser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage too by default)
        self.exit(2, f"{self.prog}: error: {message}\n")
