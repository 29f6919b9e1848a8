"""``rlgdemod demod INPUT -o OUTPUT``: demodulate a recording of counter samples, streaming it in
chunks from the file to the output (one output sample for every input sample).

The main command line adds the sub-command with :func:`add_arguments` and calls :func:`run`.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import sys
import time
from pathlib import Path

import numpy as np

from rlgdemod.api import MAX_GAP_SAMPLES, Demodulator, check_sample_rate
from rlgdemod.cli.args import (add_input_arguments, add_output_arguments, add_setting_arguments,
                               check_dither_found, fs_from_args, method_from_args, open_input,
                               record_warnings, save_settings_from_run, saved_settings_from_args,
                               settings_from_args, writer_options)
from rlgdemod.cli import cluster as cli_cluster
from rlgdemod.errors import InputError
from rlgdemod.io.output_names import gyro_label
from rlgdemod.io.writers import ResultWriter
from rlgdemod.io.samplerate import time_column_kind
from rlgdemod.io.pickoff import open_pickoff_column, open_pickoff_file, open_time_column
from rlgdemod.methods import registry as _methods

__all__ = ["add_arguments", "run", "guard_summary", "CONFIGURE_SECONDS", "CONFIGURE_MAX_SAMPLES",
           "first_chunk_samples"]

#: Seconds at the start of a record that configuration from the data reads (tuning reads 4 s).
CONFIGURE_SECONDS = 4.0

#: Samples at most that configuration from the data may read at the start of a file (8.4 M: 35 min
#: at 4 kHz, 67 MB of int64 counts).
CONFIGURE_MAX_SAMPLES = 1 << 23


def first_chunk_samples(n_samples: int, fs: float, chunk_samples: int,
                        configure_samples: int = CONFIGURE_MAX_SAMPLES) -> int:
    """Samples of the first chunk, which configures from the data: the whole record up to
    ``configure_samples``, at least CONFIGURE_SECONDS (and 512 samples more) and one chunk."""
    return max(chunk_samples, int(CONFIGURE_SECONDS * fs) + 512, min(n_samples, configure_samples))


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


def add_time_arguments(parser: argparse.ArgumentParser) -> None:
    """``--time-column`` and ``--time-unit``: a record with missing samples (demod, report)."""
    parser.add_argument("--time-column", metavar="NAME",
                        help="a record with missing samples: the CSV column (.npz array, .mat or "
                        "HDF5 variable) holding each sample's time, in seconds or sample numbers "
                        f"(--time-unit); gaps of up to {MAX_GAP_SAMPLES} samples are bridged by "
                        "prediction, the output is at the input's own times; irregular sampling "
                        "beyond that is an error naming the sample. Without it a column named as "
                        "a time (time_s, t, sample...) still gives the sample rate, and gaps in it "
                        "are a warning")
    parser.add_argument("--time-unit", choices=["auto", "s", "samples"], default="auto",
                        help="what --time-column holds (default auto, by its name: sample numbers "
                        "for sample, index..., milliseconds for time_ms, microseconds for "
                        "time_us..., else seconds)")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``demod`` arguments to ``parser``."""
    parser.add_argument("input", metavar="INPUT", help=".npy, .npz, .csv (.tsv, .txt), .mat, .h5, "
                   "or a raw counter dump (.i16, .u32... or --format)")
    parser.add_argument("-o", "--output", required=True, metavar="OUTPUT",
                        help=".csv (with its JSON sidecar OUTPUT.json), .npz or .mat (MATLAB)")
    add_input_arguments(parser)
    add_output_arguments(parser)
    parser.add_argument("--pickoff", metavar="FILE",
                   help="the dither pickoff sampled with the counts, pulses of dither angle: .npy, "
                   ".npz (array 'pickoff') or .csv (column 'pickoff', else the first); the same "
                   "samples and axes as INPUT; the reference of the methods that take one "
                   "(kalman-paper, lms, rls) instead of the band-pass of the counts")
    parser.add_argument("--pickoff-column", metavar="NAME|INDEX",
                   help="CSV INPUT: the column holding the dither pickoff, pulses of dither angle "
                   "(name or 0-based index, a comma list for several axes)")
    add_time_arguments(parser)
    parser.add_argument("--chunk-samples", type=int, default=1 << 18, help=argparse.SUPPRESS)
    parser.add_argument("--configure-samples", type=int, default=CONFIGURE_MAX_SAMPLES,
                   help=argparse.SUPPRESS)
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")
    cli_cluster.add_cluster_arguments(parser, "demodulate the record in parallel segments (.npy, "
                                  "raw dumps)")
    parser.add_argument("--segment-samples", type=int, default=None, help=argparse.SUPPRESS)
    add_setting_arguments(parser)


def _open_pickoff(args, src, method: str):
    """The pickoff that ``--pickoff`` or ``--pickoff-column`` gives, checked against the counts
    ``src``, the method and the output."""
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


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod demod`` with parsed arguments; returns the exit status (0)."""
    if args.pickoff is not None and args.pickoff_column is not None:
        raise InputError(f"--pickoff {args.pickoff} and --pickoff-column {args.pickoff_column}: "
                         f"give the pickoff one way, not both")
    # A bad --fs and the output (its extension, its folder, not the input) fail before the input
    # is read or anything configured; fs_from_args then checks a file's own fs.
    if args.fs is not None:
        check_sample_rate(args.fs)
    ResultWriter.check_path(args.output, input_path=args.input)
    saved = saved_settings_from_args(args)  # --settings FILE: a saved run's, checked early
    writer_opts = writer_options(args)
    src = open_input(args)
    fs = fs_from_args(args, src)
    settings = settings_from_args(args)
    method, fir_combination = method_from_args(args, saved)
    pickoff = None
    if args.pickoff is not None or args.pickoff_column is not None:
        pickoff = _open_pickoff(args, src, method)
    times = open_times(args, src)
    parallel = (getattr(args, "workers", None) is not None
                or getattr(args, "scheduler", None) is not None)
    if parallel and times is not None:
        # a time column lives in a .csv/.npz/.mat/HDF5 file, which the workers cannot read at an
        # offset anyway: one stream bridges the gaps, as the other inputs that cannot go parallel
        print("rlgdemod demod: --workers: --time-column's gaps are bridged in one stream; one "
              "process", file=sys.stderr)
    elif parallel:
        # in parallel segments on Dask, when the input allows; configured as below
        first = first_chunk_samples(src.n_samples, fs, args.chunk_samples, args.configure_samples)
        progress = _Progress(src.n_samples, enabled=sys.stderr.isatty() and not args.quiet)
        status = cli_cluster.run_demod(args, src, fs, settings, method, fir_combination, pickoff,
                                       first, progress)
        if status is not None:
            return status
    with pickoff if pickoff is not None else contextlib.nullcontext(), \
            times if times is not None else contextlib.nullcontext():
        # Configuration from the data (the dither frequency, kalman-iq's tuning, which also looks
        # for manoeuvres over the whole record) reads the first chunk: it holds the whole record
        # up to CONFIGURE_MAX_SAMPLES, so that the output equals one demodulate() call; a longer
        # record is configured from its first CONFIGURE_MAX_SAMPLES and streams on in chunks.
        # When the settings say everything (needs_data false), any split gives that output: the
        # record streams in chunks from its start, in bounded memory.
        first = first_chunk_samples(src.n_samples, fs, args.chunk_samples, args.configure_samples)
        try:
            demod = Demodulator(fs=fs, method=method, n_gyros=src.n_axes,
                                fir_combination=fir_combination,
                                pickoff=pickoff is not None, whole_record=first >= src.n_samples,
                                settings=saved, **settings)
        except InputError as e:
            if saved is None:
                raise
            raise InputError(f"--settings {args.settings}: {e}") from None
        if not demod.needs_data:
            first = args.chunk_samples
        progress = _Progress(src.n_samples, enabled=sys.stderr.isatty() and not args.quiet)
        done = 0
        chunks = src.chunks(args.chunk_samples, first_samples=first)
        head = next(chunks)
        t_head = times_for(times, args, len(head))
        if demod.needs_data:
            demod.configure(head, where=src.where, t=t_head)
            check_dither_found(src, demod.settings)
        with ResultWriter(args.output, src.n_samples, src.n_axes, fs=fs, delay=demod.delay,
                          method=method, gain_names=demod.gain_names, input_path=src.path,
                          input_counter_bits=src.counter_bits,
                          **writer_opts(src)) as out:
            for chunk in itertools.chain([head], chunks):
                # as many pickoff samples as this chunk has counts: the two stay in step
                pk = None if pickoff is None else pickoff.read(len(chunk)).reshape(chunk.shape)
                tt, t_head = times_for(times, args, len(chunk), t_head), None
                res = demod.process(chunk, pickoff=pk, t=tt, where=str(src.path))
                out.write(res, chunk)
                done += len(chunk)
                progress.update(done)
            record_warnings(src, demod.settings)
            out.set_settings(demod.settings)  # with what the data configured (tuning, tracking)
            save_settings_from_run(args, demod.settings, out.gyro_names)
        progress.close()
    if done != src.n_samples:  # a file that changed under us: say so rather than write less
        raise InputError(f"{src.path}: read {done} samples, expected {src.n_samples}")
    if not args.quiet:
        reference = "" if pickoff is None else f", pickoff {pickoff.description}"
        print(f"{args.output}: {done} samples x {src.n_axes} gyro(s) demodulated "
              f"(method {method}{reference}, fs {fs:g} Hz, FIR delay {demod.delay} samples"
              f"{src.unwrap_note}){guard_summary(demod.settings, out.gyro_names)}")
        for note in (untuned_note(demod.settings), recoveries_note(demod.settings, out.gyro_names)):
            if note:
                print(f"{args.output}: {note}")
    return 0


def untuned_note(settings) -> str:
    """What the summary says when tuning was wanted and the record was too short for it, or ""."""
    skipped = [s["tuning"]["skipped"] for s in settings
               if isinstance(s, dict) and isinstance(s.get("tuning"), dict)
               and "skipped" in s["tuning"]]
    return f"note: not tuned, the record is too short: {skipped[0]}" if skipped else ""


def _labels(settings, names) -> list[str]:
    """Each gyro as messages name it: "gyro x" (the input's name), else "gyro 0", "gyro 1"..."""
    n = len(settings)
    return [gyro_label(None if names is None else names[i], i, max(n, 2)) for i in range(n)]


def recoveries_note(settings, names=None) -> str:
    """What the summary says when a stripper blew up and was re-initialised (settings'
    "recoveries"), or ""; ``names``: the gyros' names (the input's)."""
    labels = _labels(settings, names)
    parts = [f"{labels[i]}: {s['recoveries']} time(s)" for i, s in enumerate(settings)
             if isinstance(s, dict) and s.get("recoveries")]
    if not parts:
        return ""
    return ("note: the stripper's state blew up (its dither estimate beyond 2^30 pulses or not "
            "finite: a sample far outside the rest, e.g. a counter glitch, or settings unstable "
            "for this record) and was re-initialised from the data, " + ", ".join(parts) +
            "; the output around those samples is not stripped (settings['recoveries'])")


def guard_summary(settings, names=None) -> str:
    """What the read-error guard did, for the summary line: '; read-error guard: ...'.

    Examples
    --------
    >>> guard_summary([{"read_error_guard": {"enabled": True, "rejected": 3, "read_errors": 2,
    ...                 "jumps": 1, "released": 0, "bridged": 40}}])
    '; read-error guard: 3 samples rejected (2 read errors, 1 jump followed, 0 released), 40 missing samples bridged'
    """
    stats = [s.get("read_error_guard", {}) for s in settings]
    bridged = sum(int(g.get("bridged", 0)) for g in stats[:1])
    bridge = f", {bridged} missing samples bridged" if bridged else ""
    if not any(g.get("enabled", "rejected" in g) for g in stats):
        return "; read-error guard off" + bridge

    def one(g):
        return (f"{g.get('rejected', 0)} samples rejected ({g.get('read_errors', 0)} read errors, "
                f"{g.get('jumps', 0)} jump{'' if g.get('jumps', 0) == 1 else 's'} followed, "
                f"{g.get('released', 0)} released)")
    labels = _labels(settings, names)
    text = one(stats[0]) if len(stats) == 1 else "; ".join(
        f"{labels[i]}: {one(g)}" for i, g in enumerate(stats))
    return f"; read-error guard: {text}" + bridge


def open_times(args, src):
    """The samples' times that ``--time-column`` names, checked against the counts ``src``."""
    if args.time_column is None:
        return None
    times = open_time_column(src.path, args.time_column, src.fmt)
    try:
        if args.column is not None and args.time_column in str(args.column).split(","):
            raise InputError(f"{src.path}: column {args.time_column!r} would be both the counts "
                             f"and the times")
        if times.n_axes != 1 or times.n_samples != src.n_samples:
            raise InputError(f"{src.path}: --time-column {args.time_column}: {times.n_samples} "
                             f"samples x {times.n_axes}, the counts {src.n_samples} samples: one "
                             f"time per sample")
    except BaseException:
        times.close()
        raise
    return times


def times_for(times, args, n: int, ahead=None):
    """The next ``n`` samples' ``t=`` from ``--time-column`` (``times``; None without one):
    ``ahead`` when the caller read them already (the first chunk's, which configured)."""
    if times is None:
        return None
    return ahead if ahead is not None else _time_values(times.read(n), args, times)


def _time_values(block, args, times):
    """A block of ``--time-column`` values as ``t=``: seconds (float) or sample numbers (int)."""
    block = np.asarray(block).reshape(-1)
    unit, scale = args.time_unit, 1.0
    if unit == "auto":  # by its name, as the rate is read (io.samplerate): time_ms, sample...
        unit, scale = time_column_kind(args.time_column) or (
            "samples" if str(args.time_column).lower().startswith("sample") else "s", 1.0)
    if unit == "s":
        return block.astype(np.float64) * scale
    whole = np.isfinite(block) & (block == np.round(block))
    if not whole.all():
        raise InputError(f"{times.path}: --time-column {args.time_column}: value "
                         f"{float(block[int(np.argmax(~whole))]):.9g} is not a whole sample number "
                         f"(--time-unit s for seconds)")
    return block.astype(np.int64)
