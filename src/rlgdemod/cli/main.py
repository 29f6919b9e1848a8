"""The ``rlgdemod`` command.

Sub-commands::

    rlgdemod demod INPUT -o OUTPUT [--fs 4000] [--format ...] [--column ...]
                   [--pickoff FILE | --pickoff-column NAME] [settings]
    rlgdemod demo
    rlgdemod simulate SCENARIO -o FILE | --list
    rlgdemod evaluate OUTPUT [--truth FILE]
    rlgdemod compare SCENARIO | FILE [--truth FILE] [--plot FILE]
    rlgdemod report INPUT -o DIR [--truth FILE] [--fs HZ] [--format ...] [--column ...] [settings]
    rlgdemod export-c [RECORDING] -o DIR [--name gyros] [--axes N] [settings]
    rlgdemod batch INPUT... -o OUTDIR [--workers N | --scheduler ADDRESS] [--force] [demod options]

One module per sub-command (``rlgdemod.cli.demod``, ``.demo``, ``.simulate``, ``.evaluate``,
``.compare``, ``.report``, ``.export_c``, ``.batch``), each with ``add_arguments(parser)`` and ``run(args)``; what they share
is in :mod:`rlgdemod.cli.args`. This module only builds the parser and dispatches, importing only the
module of the command that runs (start-up: ``bench/bench_startup.py``). A user error
prints one line on stderr and exits with status 2; never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
import warnings

from rlgdemod.cli import process  # noqa: F401  (first: BLAS on one thread before NumPy loads)

from rlgdemod import __version__
from rlgdemod.cli.parser import CommandParser
from rlgdemod.errors import InputError, UntunedWarning
from rlgdemod.lazy import lazy_module


#: The sub-commands, in the order ``--help`` lists them: name -> (module with ``add_arguments``
#: and ``run``, one-line help). The modules are lazy (rlgdemod.lazy): a command's module, and
#: through it numpy, the core and the readers, is imported when the command is parsed, so that
#: ``rlgdemod --help`` waits for none of them and ``rlgdemod demod --help`` only for demod's.
COMMANDS = {
    "demod": (lazy_module("rlgdemod.cli.demod"), "demodulate a recording of counter samples"),
    "demo": (lazy_module("rlgdemod.cli.demo"),
             "the main job on a built-in simulated turntable record"),
    "simulate": (lazy_module("rlgdemod.cli.simulate"),
                 "write a simulated dithered-RLG record with its truth"),
    "evaluate": (lazy_module("rlgdemod.cli.evaluate"),
                 "print the figures of merit of a demodulated record"),
    "compare": (lazy_module("rlgdemod.cli.compare"),
                "every demodulation method on the same record, side by side"),
    "report": (lazy_module("rlgdemod.cli.report"), "demodulate a recording and write its HTML "
               "report with the paper's figures (needs the [plot] extra)"),
    "export-c": (lazy_module("rlgdemod.cli.export_c"), "the demodulator's configuration as C "
                 "tables for firmware (from settings or configured from a recording)"),
    "batch": (lazy_module("rlgdemod.cli.batch"), "demodulate a fleet of recordings on Dask, with "
              "each one's metrics and a fleet summary (CSV, HTML)"),
}


def build_parser(commands=None) -> argparse.ArgumentParser:
    """The command's parser. Every sub-command is listed (for ``--help``), but only those in
    ``commands`` (default: all) get their arguments, and so their modules imported: :func:`main`
    passes the one that its arguments name.

    >>> p = build_parser(["simulate"])
    >>> p.parse_args(["simulate", "--list"]).list
    True
    """
    p = CommandParser(prog="rlgdemod", description="Zero-latency demodulation of dithered ring laser "
                "gyroscopes (FIR + Kalman dither stripping).")
    p.add_argument("-V", "--version", action="version", version=f"rlgdemod {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=CommandParser)

    wanted = COMMANDS if commands is None else set(commands)
    for name, (module, help_text) in COMMANDS.items():
        command = sub.add_parser(name, help=help_text)
        if name in wanted:  # here the module is imported
            module.add_arguments(command)
            command.set_defaults(func=module.run)
    return p


def _command_named(argv) -> list[str]:
    """The sub-command that ``argv`` names, as a list (empty when none does: ``--help``,
    ``--version``, nothing, or a name that is no command, which argparse then reports). The
    top-level parser has no option that takes a value, so the first word that is not an option
    is the command."""
    for word in argv:
        if word == "--":
            break
        if not word.startswith("-"):
            return [word] if word in COMMANDS else []
    return []


class _Terminated(BaseException):
    """A termination signal, raised where the main thread is: every ``with`` block unwinds, as on
    Ctrl-C, so that demod's temporary arrays and partial output are removed."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


@contextlib.contextmanager
def _terminate_cleanly():
    """SIGTERM (a job's timeout, ``kill``) and SIGHUP (the terminal gone) raise
    :class:`_Terminated` while the command runs, instead of killing the process where it stands
    (which left a demod's scratch folder of .npy arrays beside its output). A signal someone
    ignores (``nohup``) or handles already is left alone; a second one during the cleanup is
    ignored. Only in the main thread, where Python runs signal handlers."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        for sig in previous:  # the cleanup runs once, uninterrupted
            signal.signal(sig, signal.SIG_IGN)
        raise _Terminated(signum)

    previous = {}
    for name in ("SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) is signal.SIG_DFL:
            previous[sig] = signal.signal(sig, handler)
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


#: every character at which str.splitlines (and so a log reader) breaks a line, as its escape
_LINE_BREAKS = str.maketrans({c: repr(c)[1:-1] for c in "\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029"})


def _one_line(e: BaseException) -> str:
    """An error message on one line whatever it quotes (a CSV header name with a newline, or a
    NEL or line separator, in it)."""
    return str(e).translate(_LINE_BREAKS)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """rlgdemod's own warnings on the command line: one line on stderr, without the source."""
    print(f"rlgdemod: warning: {_one_line(message)}", file=sys.stderr)


def main(argv=None) -> int:
    if argv is None:
        argv = sys.argv[1:]
    parser = build_parser(_command_named(argv))
    try:
        with _terminate_cleanly(), warnings.catch_warnings():
            # what the user should know, said once on stderr (never an exception, even where
            # warnings are errors, as under pytest)
            warnings.filterwarnings("always", category=UntunedWarning)
            warnings.showwarning = _show_warning
            args = parser.parse_args(argv)
            if not getattr(args, "command", None):
                parser.print_help()
                return 2
            return int(args.func(args) or 0)
    except _Terminated as e:
        print(f"rlgdemod: terminated by {signal.Signals(e.signum).name}", file=sys.stderr)
        return 128 + e.signum  # as the shell reports a process the signal killed
    except InputError as e:
        print(f"rlgdemod: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except (OSError, MemoryError) as e:
        print(f"rlgdemod: error: {_one_line(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rlgdemod: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # a bug: still one line, and a way to report it
        print(f"rlgdemod: internal error: {type(e).__name__}: {e} (please report this)",
              file=sys.stderr)
        return 3


if __name__ == "__main__":
    sys.exit(main())
