"""The ``rlgdemod report`` subcommand: demodulate a recording and write its HTML report.

``rlgdemod report INPUT [--truth FILE] [--fs HZ] [--format ...] [--column ...] -o DIR [settings]``
reads INPUT as ``rlgdemod demod`` does, demodulates it with the given settings and writes
``DIR/report.html`` (self-contained: the figures are embedded) and ``DIR/metrics.json``. A ``.npz``
written by ``rlgdemod simulate`` carries its truth (and its pulse size): it is used unless
``--truth`` names another. The command chooses matplotlib's Agg backend; without matplotlib it
says how to install it.

A record of any length is reported in bounded memory: it is read and demodulated in chunks (the
demodulator configured as ``rlgdemod demod`` configures it: from the whole record up to
``CONFIGURE_MAX_SAMPLES``, so that a record that fits gives one ``demodulate()`` call's output)
into a working copy on disk (:class:`rlgdemod.report.stored.RecordStore`, in the temporary folder,
``TMPDIR``: 56 bytes per sample and gyro with a truth; removed afterwards), which the metrics and
the figures then read a block at a time. A truth streams from a ``.npy`` or an ``.npz`` member;
of a ``.csv``, ``.mat`` or ``.h5`` it is read whole. Two cores are used: each chunk is written to
the working copy on a second thread while the next is demodulated, and the metrics' and figures'
passes run two at a time (:mod:`rlgdemod.metrics.passes`; the numbers do not depend on it).

The main command line builds the subparser and calls :func:`add_arguments` on it, then :func:`run`.
"""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

import itertools

import numpy as np

from rlgdemod.api import Demodulator
from rlgdemod.cli.args import (add_input_arguments, add_setting_arguments, check_dither_found,
                               fir_combination_choice, open_input, record_warnings,
                               fs_from_args, method_from_args,
                               settings_from_args)
from rlgdemod.cli.demod import add_time_arguments, first_chunk_samples, open_times, times_for
from rlgdemod.core.counter import counter_turns
from rlgdemod.errors import InputError
from rlgdemod.io.output_names import gyro_names
from rlgdemod.io.npz import npz_metadata
from rlgdemod.io.readers import load_signal, match_shape
from rlgdemod.metrics.gaps import gap_starts
from rlgdemod.metrics.passes import Passes
from rlgdemod.report.html import MISSING_MATPLOTLIB, check_out_dir, write_report
from rlgdemod.report.stored import RecordStore, StoredResult, stream_truth
from rlgdemod.viz.drawing import DRAW_APART_FROM_SAMPLES, Drawer

__all__ = ["add_arguments", "run"]

#: Samples demodulated and stored per step (the first chunk, which configures, is longer).
_CHUNK = 1 << 18


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``report`` arguments to ``parser``.

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(prog="rlgdemod report")
    >>> add_arguments(p)
    >>> a = p.parse_args(["rec.npz", "-o", "out", "--truth", "t.npy", "--q1", "1e-4"])
    >>> a.input, a.output, a.truth, a.method, a.setting_q1
    ('rec.npz', 'out', 't.npy', None, '1e-4')
    """
    parser.add_argument("input", metavar="INPUT", help=".npy, .npz (e.g. from rlgdemod simulate: "
                        "its truth is used), .csv, .mat, .h5, or a raw counter dump (.i16, .u32... "
                        "or --format)")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="folder for report.html and metrics.json (created if needed)")
    parser.add_argument("--truth", metavar="FILE",
                        help="true angle, pulses: .npy, .npz (array 'truth') or .csv (column "
                             "'truth', or truth_0.. / truth_x..)")
    add_input_arguments(parser)
    parser.add_argument("--pulse-arcsec", type=float, default=None, metavar="ARCSEC",
                        help="angle of one pulse, arcsec (default: from a simulate .npz, else "
                             "0.466)")
    parser.add_argument("--settle-s", type=float, default=None, metavar="S",
                        help="initial span the metrics skip, s (default max(0.25 s, "
                             "4 x delay / fs))")
    add_time_arguments(parser)
    parser.add_argument("--title", default=None, help="the report's title")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    add_setting_arguments(parser)


def _demodulate_to(store: RecordStore, src, fs: float, method: str, fir_combination,
                   settings: dict, truth_path: Path | None = None, times=None, args=None):
    """Stream the input through the demodulator into ``store`` (counts, outputs, gains, and the
    truth at ``truth_path``, stored on the second thread while the record is demodulated); the
    demodulator. Configured as ``rlgdemod demod`` configures (from the whole record up to
    CONFIGURE_MAX_SAMPLES, else from its start): a record that fits gives one demodulate() call's
    output, bit for bit. ``times`` (``--time-column``, read in step with the counts) bridges a
    record's missing samples as ``demod`` does; the store holds the given samples."""
    n = src.n_samples
    first = first_chunk_samples(n, fs, _CHUNK)
    demod = Demodulator(fs=fs, method=method, n_gyros=src.n_axes, fir_combination=fir_combination,
                        whole_record=first >= n, **settings)
    if not demod.needs_data:
        first = _CHUNK
    chunks = src.chunks(_CHUNK, first_samples=first)
    head = next(chunks, None)
    if head is None:
        raise InputError(f"{src.where}: the record is empty")
    t_head = times_for(times, args, len(head))
    if demod.needs_data:
        demod.configure(head, where=src.where, t=t_head)
    done = 0
    gaps, last_number = [], None  # the samples after each gap (times given), for the metrics
    # a chunk is written to the store on a second thread while the next one is demodulated
    # (the C core releases the GIL): at most one chunk is being written at a time
    with Passes() as passes:
        writing = None
        truth = None
        if truth_path is not None:  # the first count (as stored) places the truth on its scale
            first = np.asarray(head[:1], dtype=np.float64).reshape(-1)
            truth = passes.submit(_store_truth, store, truth_path, src, first)
        for chunk in itertools.chain([head], chunks):
            tt, t_head = times_for(times, args, len(chunk), t_head), None
            for i in range(0, chunk.shape[0], _CHUNK):  # the long first chunk too: bounded
                part = chunk[i:i + _CHUNK]
                res = demod.process(part, where=src.where,
                                    t=None if tt is None else tt[i:i + _CHUNK])
                if res.sample_numbers is not None and res.sample_numbers.size:
                    found = gap_starts(res.sample_numbers, last_number)
                    gaps.extend((found + done + i).tolist())
                    last_number = int(res.sample_numbers[-1])
                if writing is not None:
                    writing.result()
                # the counts copied here: a reader may reuse its buffer for the next chunk
                writing = passes.submit(_store_chunk, store, part.astype(np.float64), res,
                                        src.n_axes)
            done += chunk.shape[0]
        if writing is not None:
            writing.result()
        if truth is not None:
            try:
                truth.result()
            except InputError as exc:  # anything else is raised as it is
                raise _TruthError(str(exc)) from None
    if done != n:  # a file that changed under us: say so rather than report on less
        raise InputError(f"{src.path}: read {done} samples, expected {n}")
    return demod, np.asarray(gaps, dtype=np.int64)


def _store_chunk(store: RecordStore, part: np.ndarray, res, n_axes: int) -> None:
    """One chunk's counts (float64, the caller's copy), outputs and gains appended to ``store``,
    gyro by gyro."""
    gains = res.gains.reshape(part.shape[0], n_axes, 2)
    for j in range(n_axes):
        col = (lambda a: a if a.ndim == 1 else a[:, j])
        store.append("counts", j, col(part))
        for name in ("zero_lag", "fir", "stripped"):
            store.append(name, j, col(getattr(res, name)))
        store.append("gain_0", j, gains[:, j, 0])
        store.append("gain_1", j, gains[:, j, 1])


class _TruthError(InputError):
    """The truth file's own error (it names that file), raised as it is, not as the input's."""


def _store_truth(store: RecordStore, path: Path, src, first_counts: np.ndarray) -> None:
    """The truth in ``store``, a block at a time from a .npy or .npz member (else read whole),
    its shape checked against the counts' and shifted onto the unwrapped counts' scale."""
    shape = (src.n_samples,) if src.n_axes == 1 else (src.n_samples, src.n_axes)
    streamed = stream_truth(path)
    if streamed is None:
        whole = match_shape(path, load_signal(path, "truth", src.n_axes), src.path, shape)
        streamed = (whole.shape, lambda: iter([whole]))
    got, blocks = streamed
    # the shape rules of match_shape, checked on the shape alone (an array of no memory)
    match_shape(path, np.broadcast_to(np.zeros((), np.uint8), got), src.path, shape)
    shift = None
    for block in blocks():
        block = block.reshape(block.shape[0], -1)
        if shift is None:  # truth_on_counter_scale's whole turns, from the first sample
            shift = counter_turns(block[:1], first_counts, src.counter_bits)
        block = block - shift
        for j in range(src.n_axes):
            store.append("truth", j, block[:, j])


def _time_column_note(column, settings, delay: int) -> str:
    """What ``--time-column`` did, for the report's settings: the samples bridged and what of the
    metrics that leaves approximate."""
    if column is None:
        return "none"
    bridged = int(settings[0].get("read_error_guard", {}).get("bridged", 0)) if settings else 0
    if not bridged:
        return f"{column} (no missing samples)"
    return (f"{column}: {bridged} missing samples bridged; the FIR comparison (vs_fir) leaves "
            f"out the {delay} samples before each gap, whose FIR partner it lies between; the "
            f"other metrics take the given samples as evenly spaced")


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod report`` with parsed arguments; returns the exit status (0).

    The record streams through: read and demodulated in chunks into a working copy on disk
    (:class:`rlgdemod.report.stored.RecordStore`, in the system's temporary folder: 56 bytes per
    sample and gyro), from which the metrics and the figures are computed a block at a time, so
    memory stays bounded whatever the record's length.

    Raises
    ------
    InputError
        matplotlib missing, an unreadable input or truth, lengths that do not match (both are
        named), bad settings, a record too short for the metrics, or a folder that cannot be
        written.
    """
    try:
        import matplotlib
    except ImportError:
        raise InputError(MISSING_MATPLOTLIB) from None
    matplotlib.use("Agg")

    check_out_dir(args.output)  # before any work, and named once
    src = open_input(args)
    fs = fs_from_args(args, src)
    settings = settings_from_args(args)
    method, fir_combination = method_from_args(args)

    truth_from, truth_path, pulse_arcsec = None, None, args.pulse_arcsec
    if src.fmt == "npz":
        extras = npz_metadata(src.path, read_truth=False)
        if pulse_arcsec is None:
            pulse_arcsec = extras.pulse_arcsec
        if args.truth is None and stream_truth(src.path) is not None:
            truth_from, truth_path = f"{src.path} (array 'truth')", src.path
        elif args.truth is None:  # a truth the stream cannot read (e.g. Fortran order)
            whole = npz_metadata(src.path, read_truth=True).truth
            if whole is not None:
                truth_from, truth_path = f"{src.path} (array 'truth')", src.path
    if args.truth is not None:
        truth_path = Path(args.truth)
        truth_from = str(truth_path)

    times = open_times(args, src)
    # a long record's drawing processes start now, importing matplotlib while it is demodulated
    with times if times is not None else contextlib.nullcontext(), \
            Drawer(apart=src.n_samples >= DRAW_APART_FROM_SAMPLES) as drawer, \
            RecordStore(n_gyros=src.n_axes) as store:
        try:
            demod, gaps = _demodulate_to(store, src, fs, method, fir_combination, settings,
                                         truth_path, times, args)
        except _TruthError as exc:
            raise InputError(str(exc)) from None
        except InputError as exc:  # e.g. no dither found: say in which file
            text = str(exc)
            raise InputError(text if text.startswith(str(src.path)) else
                             f"{src.where}: {text}") from None
        check_dither_found(src, demod.settings)
        record_warnings(src, demod.settings)
        result = StoredResult(store, fs=fs, delay=demod.delay, method=demod.method,
                              settings=demod.settings, gain_names=demod.gain_names, gaps=gaps)
        truth = store.table("truth") if truth_path is not None else None
        extra = {"input": str(src.path), "input_format": src.fmt,
                 "input_columns": ", ".join(map(str, src.columns)) or "-",
                 "input_counter_bits": src.counter_bits, "fs_source": (
                     "--fs" if args.fs is not None else "file"),
                 "truth": truth_from or "none", "method": method,
                 "time_column": _time_column_note(args.time_column, demod.settings,
                                                  demod.delay),
                 "fir_combination": fir_combination_choice(args),
                 "command_line_settings": settings or "none (defaults)"}
        title = args.title or f"rlgdemod report: {src.path.name}"
        try:
            path = write_report(args.output, store.table("counts"), result, truth, title=title,
                                extra_settings=extra,
                                pulse_arcsec=0.466 if pulse_arcsec is None else pulse_arcsec,
                                settle_s=args.settle_s,
                                gyro_names=gyro_names(src.columns, src.n_axes),
                                drawer=drawer)
        except InputError as exc:
            raise InputError(f"{src.path}: {exc}") from None
    if not args.quiet:
        print(f"wrote {path}: {src.n_samples} samples x {src.n_axes} gyro(s), method "
              f"{method}, {'with' if truth is not None else 'without'} truth")
    return 0
