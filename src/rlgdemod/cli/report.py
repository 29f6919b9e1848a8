"""The ``rlgdemod report`` subcommand: demodulate a recording and write its HTML report.

``rlgdemod report INPUT [--truth FILE] [--fs HZ] [--format ...] [--column ...] -o DIR [settings]``
reads INPUT as ``rlgdemod demod`` does, demodulates it with the given settings and writes
``DIR/report.html`` (self-contained: the figures are embedded) and ``DIR/metrics.json``. A ``.npz``
written by ``rlgdemod simulate`` carries its truth (and its pulse size): it is used unless
``--truth`` names another. The command chooses matplotlib's Agg backend; without matplotlib it
says how to install it.

The main command line builds the subparser and calls :func:`add_arguments` on it, then :func:`run`.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rlgdemod.api import demodulate
from rlgdemod.cli.args import (add_input_arguments, add_setting_arguments, check_dither_found,
                               fir_combination_choice, open_input, record_warnings,
                               fs_from_args, method_from_args,
                               settings_from_args)
from rlgdemod.core.counter import truth_on_counter_scale
from rlgdemod.errors import InputError
from rlgdemod.io.npz import npz_metadata
from rlgdemod.io.readers import load_signal, match_shape
from rlgdemod.report.html import MISSING_MATPLOTLIB, check_out_dir, write_report

__all__ = ["add_arguments", "run"]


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
    parser.add_argument("--title", default=None, help="the report's title")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    add_setting_arguments(parser)


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod report`` with parsed arguments; returns the exit status (0).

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
    counts = src.read()
    fs = fs_from_args(args, src)
    settings = settings_from_args(args)
    method, fir_combination = method_from_args(args)
    try:
        result = demodulate(counts, fs=fs, method=method, fir_combination=fir_combination,
                            **settings)
    except InputError as exc:  # e.g. no dither found: say in which file
        raise InputError(f"{src.where}: {exc}") from None
    check_dither_found(src, result.settings)
    record_warnings(src, result.settings)

    truth, truth_from, truth_path, pulse_arcsec = None, None, src.path, args.pulse_arcsec
    if src.fmt == "npz":
        # the file's truth is read only when no --truth replaces it
        extras = npz_metadata(src.path, read_truth=args.truth is None)
        if pulse_arcsec is None:
            pulse_arcsec = extras.pulse_arcsec
        if extras.truth is not None:
            truth, truth_from = extras.truth, f"{src.path} (array 'truth')"
    shape = counts.shape
    if args.truth is not None:
        path = Path(args.truth)
        truth = load_signal(path, "truth", src.n_axes)
        truth_from, truth_path = str(path), path
    if truth is not None:
        truth = match_shape(truth_path, truth, src.path, shape)
        truth = truth_on_counter_scale(truth, counts[:1], src.counter_bits)

    extra = {"input": str(src.path), "input_format": src.fmt,
             "input_columns": ", ".join(map(str, src.columns)) or "-",
             "input_counter_bits": src.counter_bits, "fs_source": (
                 "--fs" if args.fs is not None else "file"),
             "truth": truth_from or "none", "method": method,
             "fir_combination": fir_combination_choice(args),
             "command_line_settings": settings or "none (defaults)"}
    title = args.title or f"rlgdemod report: {src.path.name}"
    try:
        path = write_report(args.output, counts, result, truth, title=title, extra_settings=extra,
                            pulse_arcsec=0.466 if pulse_arcsec is None else pulse_arcsec,
                            settle_s=args.settle_s)
    except InputError as exc:
        raise InputError(f"{src.path}: {exc}") from None
    if not args.quiet:
        print(f"wrote {path}: {src.n_samples} samples x {src.n_axes} gyro(s), method "
              f"{method}, {'with' if truth is not None else 'without'} truth")
    return 0
