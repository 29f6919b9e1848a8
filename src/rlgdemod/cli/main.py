"""The ``rlgdemod`` command.

Sub-commands::

    rlgdemod demod INPUT -o OUTPUT [--fs 4000] [--format ...] [--column ...]
                   [--pickoff FILE | --pickoff-column NAME] [settings]
    rlgdemod demo
    rlgdemod simulate SCENARIO -o FILE | --list
    rlgdemod evaluate OUTPUT [--truth FILE]
    rlgdemod compare SCENARIO | FILE [--truth FILE] [--plot FILE]
    rlgdemod report INPUT -o DIR [--truth FILE] [--fs HZ] [--format ...] [--column ...] [settings]

A user error prints one line on stderr and exits with status 2; never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import sys
import time
from pathlib import Path


from rlgdemod import __version__
from rlgdemod.errors import InputError
from rlgdemod.settings import SETTINGS, cli_help

#: Settings that take a value on the command line, with their help text (units and defaults
#: included): generated from the settings registry, so that they cannot disagree with it.
_SETTING_HELP = {s.name: cli_help(s) for s in SETTINGS.values() if s.cli}


#: Seconds at the start of a record that configuration from the data reads (tuning reads 4 s).
CONFIGURE_SECONDS = 4.0

#: Samples at most that configuration from the data may read at the start of a file (8.4 M: 35 min
#: at 4 kHz, 67 MB of int64 counts).
CONFIGURE_MAX_SAMPLES = 1 << 23


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage too by default)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _setting_value(text: str):
    """'343' -> 343.0, '343,379,411' -> [343.0, 379.0, 411.0] (one value per axis); 'measure'."""
    if text.strip() == "measure":  # period_samples measured on the data
        return "measure"
    parts = [p.strip() for p in text.split(",")]
    vals = []
    for p in parts:
        try:
            vals.append(int(p) if p.lstrip("-").isdigit() else float(p))
        except ValueError:
            raise InputError(f"setting value {text!r} is not a number (or a comma list of numbers)")
    return vals[0] if len(vals) == 1 else vals


def add_setting_arguments(parser: argparse.ArgumentParser) -> None:
    """A ``--flag`` for every setting of the registry that has one (rlgdemod.settings)."""
    g = parser.add_argument_group("demodulator settings (a comma list gives each gyro its own)")
    for name, help_text in _SETTING_HELP.items():
        g.add_argument(SETTINGS[name].flag, dest="setting_" + name, metavar="V", help=help_text)


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """How to read a recording and which method: shared by ``demod`` and ``report``."""
    parser.add_argument("--fs", type=float, default=None, help="sample rate, Hz (default: the "
                        "file's: .npz fs, a CSV's '# fs=' comment; required for other files)")
    parser.add_argument("--format", choices=["npy", "npz", "csv", "int16", "int32", "int64"],
                        help="input format (default: from the extension)")
    parser.add_argument("--column", help="CSV column(s) by name or 0-based index, or the "
                        ".npy/.npz array's columns (gyros) by index; a comma list for several gyros "
                        "(default: a CSV's 'counts', or counts_0, counts_1... or counts_x..., else "
                        "its first column; an array's every column)")
    parser.add_argument("--counter-bits", type=int, default=None,
                        help="the counts wrap at this width: unwrap them (default for raw dumps "
                        "and .npy/.npz integers narrower than 64 bits: their samples' width)")
    parser.add_argument("--method", default=None, help="demodulation method: kalman-iq "
                        "(default), kalman-paper (the seed paper's, alias kalman), fir, "
                        "integer-period, lms, rls, notch")
    parser.add_argument("--fir-combination", choices=["default", "on", "off"], default=None,
                        help="strippers (kalman-paper, lms, rls, notch): on = inside the paper's "
                        "FIR combination, off = the stripper alone (default: on for kalman-paper, "
                        "off for the others; kalman-iq, fir and integer-period have no stripper)")
    # its old name, kept working
    parser.add_argument("--zero-lag", choices=["default", "on", "off"], default=None,
                        help=argparse.SUPPRESS)


def method_from_args(args) -> tuple[str, bool | None]:
    """The method and its fir_combination choice (None: the method's default)."""
    from rlgdemod.api import DEFAULT_METHOD

    method = args.method if args.method is not None else DEFAULT_METHOD
    if args.fir_combination is not None and args.zero_lag is not None:
        raise InputError("--zero-lag is the old name of --fir-combination: give one of them")
    choice = args.fir_combination or args.zero_lag or "default"
    return method, {"default": None, "on": True, "off": False}[choice]


def fs_from_args(args, src) -> float:
    """The sample rate: ``--fs``, else the file's; checked (finite, > 0), and the file named when
    its own ``fs`` is the bad one, or when it has none and no ``--fs`` is given."""
    from rlgdemod.api import check_sample_rate

    if args.fs is not None:
        return check_sample_rate(args.fs)
    if src.fs is None:
        raise InputError(f"{src.path}: the file does not say its sample rate (an .npz's fs, a "
                         f"CSV's '# fs=' comment): give it with --fs HZ")
    try:
        return check_sample_rate(src.fs)
    except InputError as e:
        raise InputError(f"{src.path}: {e} (the file's own fs; give the right one with --fs HZ)") \
            from None


def settings_from_args(args) -> dict:
    out = {}
    for name in _SETTING_HELP:
        v = getattr(args, "setting_" + name, None)
        if v is not None:
            out[name] = _setting_value(v)
    return out


class _Progress:
    """A progress bar on stderr when it is a terminal; silent in a pipe or a file."""

    def __init__(self, total: int, enabled: bool):
        self.total, self.enabled, self.t0 = max(total, 1), enabled, time.monotonic()

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        frac = done / self.total
        bar = "#" * int(30 * frac)
        rate = done / max(time.monotonic() - self.t0, 1e-9)
        sys.stderr.write(f"\r[{bar:<30}] {100 * frac:5.1f}%  {done:,}/{self.total:,} samples  "
                         f"{rate / 1e6:.1f} M samples/s")
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")


def _open_pickoff(args, src, method: str):
    """The pickoff that ``--pickoff`` or ``--pickoff-column`` gives, checked against the counts
    ``src``, the method and the output."""
    from rlgdemod.methods import registry as _methods
    from rlgdemod.io.pickoff import open_pickoff_column, open_pickoff_file

    flag = "--pickoff" if args.pickoff is not None else "--pickoff-column"
    if not _methods.get(method).takes_pickoff:
        takers = ", ".join(m.name for m in _methods.REGISTRY.values() if m.takes_pickoff)
        default = " (the default)" if args.method is None else ""
        raise InputError(f"{flag}: method {method!r}{default} takes no pickoff reference; give "
                         f"--method with one that does: {takers}")
    if args.pickoff is not None:
        pickoff = open_pickoff_file(args.pickoff, n_axes=src.n_axes)
    elif src.fmt != "csv":
        raise InputError(f"--pickoff-column {args.pickoff_column}: {src.path} is not a CSV "
                         f"({src.fmt}); give a separate pickoff file with --pickoff FILE")
    else:
        pickoff = open_pickoff_column(src.path, args.pickoff_column)
    try:
        shared = [c for c in pickoff.columns if c in src.columns] if args.pickoff is None else []
        if shared:
            raise InputError(f"{src.path}: column {shared[0]!r} would be both the counts and the "
                             f"pickoff; choose the counts with --column")
        for what, have, want in (("samples", pickoff.n_samples, src.n_samples),
                                 ("axes", pickoff.n_axes, src.n_axes)):
            if have != want:
                raise InputError(f"{pickoff.description}: the pickoff has {have} {what}, the "
                                 f"counts ({src.path}) {want}; they must be sampled together")
        output = Path(args.output)
        if output.exists() and output.samefile(pickoff.path):
            raise InputError(f"{output}: the output would overwrite the pickoff; choose another "
                             f"file")
    except BaseException:
        pickoff.close()
        raise
    return pickoff


def _cmd_demod(args) -> int:
    from rlgdemod.api import Demodulator, check_sample_rate
    from rlgdemod.io.files import ResultWriter, open_counts

    if args.pickoff is not None and args.pickoff_column is not None:
        raise InputError(f"--pickoff {args.pickoff} and --pickoff-column {args.pickoff_column}: "
                         f"give the pickoff one way, not both")
    # A bad --fs and the output (its extension, its folder, not the input) fail before the input
    # is read or anything configured; fs_from_args then checks a file's own fs.
    if args.fs is not None:
        check_sample_rate(args.fs)
    ResultWriter.check_path(args.output, input_path=args.input)
    src = open_counts(args.input, fmt=args.format, column=args.column,
                      counter_bits=args.counter_bits)
    fs = fs_from_args(args, src)
    settings = settings_from_args(args)
    method, zero_lag = method_from_args(args)
    pickoff = None
    if args.pickoff is not None or args.pickoff_column is not None:
        pickoff = _open_pickoff(args, src, method)
    with pickoff if pickoff is not None else contextlib.nullcontext():
        # Configuration from the data (the dither frequency, kalman-iq's tuning, which also looks
        # for manoeuvres over the whole record) reads the first chunk: it holds the whole record
        # up to CONFIGURE_MAX_SAMPLES, so that the output equals one demodulate() call; a longer
        # record is configured from its first CONFIGURE_MAX_SAMPLES and streams on in chunks.
        # When the settings say everything (needs_data false), any split gives that output: the
        # record streams in chunks from its start, in bounded memory.
        first = max(args.chunk_samples, int(CONFIGURE_SECONDS * fs) + 512,
                    min(src.n_samples, args.configure_samples))
        demod = Demodulator(fs=fs, method=method, n_gyros=src.n_axes, fir_combination=zero_lag,
                            pickoff=pickoff is not None, whole_record=first >= src.n_samples,
                            **settings)
        if not demod.needs_data:
            first = args.chunk_samples
        progress = _Progress(src.n_samples, enabled=sys.stderr.isatty() and not args.quiet)
        done = 0
        chunks = src.chunks(args.chunk_samples, first_samples=first)
        head = next(chunks)
        if demod.needs_data:
            demod.configure(head, where=src.where)
        with ResultWriter(args.output, src.n_samples, src.n_axes, fs=fs, delay=demod.delay,
                          method=method, gain_names=demod.gain_names, input_path=src.path,
                          input_counter_bits=src.counter_bits) as out:
            for chunk in itertools.chain([head], chunks):
                # as many pickoff samples as this chunk has counts: the two stay in step
                pk = None if pickoff is None else pickoff.read(len(chunk)).reshape(chunk.shape)
                res = demod.process(chunk, pickoff=pk, where=str(src.path))
                out.write(res, chunk)
                done += len(chunk)
                progress.update(done)
            out.set_settings(demod.settings)  # with what the data configured (tuning, tracking)
        progress.close()
    if done != src.n_samples:  # a file that changed under us: say so rather than write less
        raise InputError(f"{src.path}: read {done} samples, expected {src.n_samples}")
    if not args.quiet:
        reference = "" if pickoff is None else f", pickoff {pickoff.description}"
        print(f"{args.output}: {done} samples x {src.n_axes} gyro(s) demodulated "
              f"(method {method}{reference}, fs {fs:g} Hz, FIR delay {demod.delay} samples"
              f"{src.unwrap_note})")
    return 0


def _cmd_demo(args) -> int:
    from rlgdemod.cli.demo import run_demo

    return run_demo(seconds=args.seconds, seed=args.seed,
                    report_dir=None if args.no_report else args.report)


def build_parser() -> argparse.ArgumentParser:
    from rlgdemod.cli import compare as cli_compare
    from rlgdemod.cli import evaluate as cli_evaluate
    from rlgdemod.cli import report as cli_report
    from rlgdemod.cli import simulate as cli_simulate

    p = _Parser(prog="rlgdemod", description="Zero-latency demodulation of dithered ring laser "
                "gyroscopes (FIR + Kalman dither stripping).")
    p.add_argument("--version", action="version", version=f"rlgdemod {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    d = sub.add_parser("demod", help="demodulate a recording of counter samples")
    d.add_argument("input", metavar="INPUT", help=".npy, .npz, .csv, or a raw counter dump "
                   "(.i16/.i32/.i64 or --format)")
    d.add_argument("-o", "--output", required=True, metavar="OUTPUT", help=".npz or .csv")
    add_input_arguments(d)
    d.add_argument("--pickoff", metavar="FILE",
                   help="the dither pickoff sampled with the counts, pulses of dither angle: .npy, "
                   ".npz (array 'pickoff') or .csv (column 'pickoff', else the first); the same "
                   "samples and axes as INPUT; the reference of the methods that take one "
                   "(kalman-paper, lms, rls) instead of the band-pass of the counts")
    d.add_argument("--pickoff-column", metavar="NAME|INDEX",
                   help="CSV INPUT: the column holding the dither pickoff, pulses of dither angle "
                   "(name or 0-based index, a comma list for several axes)")
    d.add_argument("--chunk-samples", type=int, default=1 << 18, help=argparse.SUPPRESS)
    d.add_argument("--configure-samples", type=int, default=CONFIGURE_MAX_SAMPLES,
                   help=argparse.SUPPRESS)
    d.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    add_setting_arguments(d)
    d.set_defaults(func=_cmd_demod)

    m = sub.add_parser("demo", help="the main job on a built-in simulated turntable record")
    m.add_argument("--seconds", type=float, default=6.0, help="record length, s (default 6)")
    m.add_argument("--seed", type=int, default=0)
    m.add_argument("--report", metavar="DIR", default="rlgdemod-demo",
                   help="where to write the HTML report (default ./rlgdemod-demo; needs the [plot] "
                   "extra, else it is skipped with a note)")
    m.add_argument("--no-report", action="store_true", help="print the table only")
    m.set_defaults(func=_cmd_demo)

    s = sub.add_parser("simulate", help="write a simulated dithered-RLG record with its truth")
    cli_simulate.add_arguments(s)
    s.set_defaults(func=cli_simulate.run)

    e = sub.add_parser("evaluate", help="print the figures of merit of a demodulated record")
    cli_evaluate.add_arguments(e)
    e.set_defaults(func=cli_evaluate.run)

    c = sub.add_parser("compare", help="every demodulation method on the same record, side by side")
    cli_compare.add_arguments(c)
    c.set_defaults(func=cli_compare.run)

    r = sub.add_parser("report", help="demodulate a recording and write its HTML report with the "
                       "paper's figures (needs the [plot] extra)")
    cli_report.add_arguments(r)
    r.set_defaults(func=cli_report.run)
    return p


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
    import signal
    import threading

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


def main(argv=None) -> int:
    parser = build_parser()
    try:
        with _terminate_cleanly():
            args = parser.parse_args(argv)
            if not getattr(args, "command", None):
                parser.print_help()
                return 2
            return int(args.func(args) or 0)
    except _Terminated as e:
        import signal

        print(f"rlgdemod: terminated by {signal.Signals(e.signum).name}", file=sys.stderr)
        return 128 + e.signum  # as the shell reports a process the signal killed
    except InputError as e:
        print(f"rlgdemod: error: {e}", file=sys.stderr)
        return 2
    except (OSError, MemoryError) as e:
        print(f"rlgdemod: error: {e}", file=sys.stderr)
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
