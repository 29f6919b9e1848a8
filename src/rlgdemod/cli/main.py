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

#: Settings that take a value on the command line, with their help text (units included).
_SETTING_HELP = {
    "dither_hz": "dither frequency, Hz (centre of the reference band-pass); default 343",
    "fir_taps": "FIR low-pass length, odd; delay (taps-1)/2 samples; default 81",
    "fir_pass_hz": "FIR pass-band edge, Hz; default 30",
    "fir_stop_hz": "FIR stop-band edge, Hz; default 310",
    "bp_pass_width_hz": "band-pass pass band width (-3 dB), Hz; default 10",
    "bp_stop_width_hz": "band-pass distance between stop edges, Hz; default 60",
    "bp_pass_db": "band-pass loss at its pass edges, dB; default 3",
    "bp_stop_db": "band-pass attenuation at its stop edges, dB; default 60",
    "bp_order": "band-pass Butterworth order; default: the smallest meeting the spec",
    "q1": "Kalman: random-walk std of w1 per sample; default 3e-4",
    "q2": "Kalman: random-walk std of w2 per sample; default 3e-4",
    "q3": "Kalman: random-walk std of the angle's 2nd difference per sample, pulses; default 0.05",
    "r": "Kalman: measurement noise variance, pulses^2; default 0.1",
    "p_gain": "Kalman: initial variance of w1, w2; default 1",
    "p3": "Kalman: initial variance of theta_k, pulses^2; default 1e4",
    "p4": "Kalman: initial variance of theta_k-1, pulses^2; default 1e4",
    "lms_mu": "LMS: step size, 1/pulses^2; default 3e-6",
    "hp_hz": "LMS, RLS: corner of the high-pass on the increments, Hz; default 70",
    "rls_lambda": "RLS: forgetting factor, (0, 1]; default 0.95",
    "rls_p0": "RLS: initial covariance, 1/pulses^2; default 1e-2",
    "notch_bandwidth_hz": "notch: -3 dB width, Hz; default 20",
    "notch_mu": "notch: frequency-tracking step, [0, 1); default 0.01",
    "notch_track_hz": "notch: how far it may move from dither_hz, Hz; default 20",
    "period_samples": "integer-period: samples per dither period; default fs/dither_hz",
    "iq_body_order": "kalman-iq: body states (angle, rate, acceleration, jerk), 2 to 4; default 4",
    "iq_q_body": "kalman-iq: random-walk std of the highest body derivative; default: tuned",
    "iq_q_phasor": "kalman-iq: random-walk std of the dither phasor, pulses; default: tuned",
    "iq_q_envelope": "kalman-iq: random-walk std of the envelope rate, pulses/sample; default: tuned",
    "iq_q_tone": "kalman-iq: random-walk std of each harmonic or coupled tone, pulses; default 0.005",
    "iq_r": "kalman-iq: measurement noise variance, pulses^2; default 1/12 (quantisation)",
    "iq_max_harmonic": "kalman-iq: highest odd dither harmonic modelled (1: none); default 5",
    "iq_track_gain": "kalman-iq: dither-frequency tracking loop gain, 0 (off) to 1; default 0.05",
    "iq_track_block": "kalman-iq: samples between frequency updates; default 32",
    "iq_track_limit_hz": "kalman-iq: how far the tracker may move, Hz; default 20",
    "tune": "kalman-iq: 1 = pick iq_q_body, iq_q_envelope, iq_q_phasor from the record (default), 0 = off",
    "iq_agile": "kalman-iq: 1 = a full Kalman filter for a while after a shock (default), 0 = off",
    "iq_agile_sigma": "kalman-iq: innovation that starts agility, in sigma; default 5",
}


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
    g = parser.add_argument_group("demodulator settings (a comma list gives each axis its own)")
    for name, help_text in _SETTING_HELP.items():
        g.add_argument("--" + name.replace("_", "-"), dest="setting_" + name, metavar="V",
                       help=help_text)


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """How to read a recording and which method: shared by ``demod`` and ``report``."""
    parser.add_argument("--fs", type=float, default=None, help="sample rate, Hz (default: from "
                        "the file (.npz fs, a CSV's '# fs=' comment), else 4000)")
    parser.add_argument("--format", choices=["npy", "npz", "csv", "int16", "int32", "int64"],
                        help="input format (default: from the extension)")
    parser.add_argument("--column", help="CSV column(s) by name or 0-based index, or the "
                        ".npy/.npz array's columns (axes) by index; a comma list for several axes "
                        "(default: a CSV's 'counts', or counts_0, counts_1... or counts_x..., else "
                        "its first column; an array's every column)")
    parser.add_argument("--counter-bits", type=int, default=None,
                        help="the counts wrap at this width: unwrap them (default for raw dumps "
                        "and .npy/.npz integers narrower than 64 bits: their samples' width)")
    parser.add_argument("--method", default=None, help="demodulation method: kalman-iq "
                        "(default), kalman-paper (the seed paper's, alias kalman), fir, "
                        "integer-period, lms, rls, notch")
    parser.add_argument("--zero-lag", choices=["default", "on", "off"], default="default",
                        help="strippers: on = inside the FIR combination, off = the stripper alone")


def method_from_args(args) -> tuple[str, bool | None]:
    """The method and its zero_lag choice, defaults filled in."""
    from rlgdemod.api import DEFAULT_METHOD

    method = args.method if args.method is not None else DEFAULT_METHOD
    return method, {"default": None, "on": True, "off": False}[args.zero_lag]


def fs_from_args(args, src) -> float:
    """The sample rate: ``--fs``, else the file's, else 4000 Hz; checked (finite, > 0), and the
    file named when its own ``fs`` is the bad one."""
    from rlgdemod.api import check_sample_rate

    if args.fs is not None:
        return check_sample_rate(args.fs)
    if src.fs is None:
        return 4000.0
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
        demod = Demodulator(fs=fs, method=method, n_axes=src.n_axes, zero_lag=zero_lag,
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
                          method=method, input_path=src.path,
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
        print(f"{args.output}: {done} samples x {src.n_axes} axis(es) demodulated "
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
