"""The ``rlgdemod export-c`` subcommand: the demodulator's configuration as C tables for firmware.

    rlgdemod export-c -o DIR --dither-hz 343 [--axes 3] [--method kalman-iq] [settings]
    rlgdemod export-c RECORDING -o DIR [--fs 4000] [--format ...] [--column ...] [settings]

From settings (``--dither-hz`` given, ``--axes`` gyros; kalman-iq untuned), or from a recording: configured from its
start exactly as ``rlgdemod demod`` configures (the dither frequency found, kalman-iq tuned, the
moving average's period measured), through the same code. Writes ``<name>.h``, ``<name>.c`` and
``<name>_capacity.h`` into DIR (:mod:`rlgdemod.export.c_config` describes them); the firmware
compiles them with the C core (csrc/). A user error is one line and exit status 2.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rlgdemod.api import Demodulator, check_sample_rate
from rlgdemod.cli.args import (add_input_arguments, add_setting_arguments, check_dither_found,
                               fs_from_args, open_input,
                               method_from_args, settings_from_args)
from rlgdemod.cli.demod import CONFIGURE_MAX_SAMPLES, CONFIGURE_SECONDS
from rlgdemod.errors import InputError
from rlgdemod.export.c_config import export_c_from_demodulator

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``export-c`` subcommand's arguments to ``parser``.

    Examples
    --------
    >>> import argparse
    >>> from rlgdemod.cli import export_c as cli_export_c
    >>> p = argparse.ArgumentParser(prog="rlgdemod export-c")
    >>> cli_export_c.add_arguments(p)
    >>> args = p.parse_args(["-o", "fw", "--dither-hz", "343", "--axes", "3"])
    >>> args.output, args.axes, args.name, args.setting_dither_hz
    ('fw', 3, 'gyros', '343')
    """
    parser.add_argument("input", nargs="?", metavar="RECORDING",
                        help="configure from this recording, as demod would (.npy, .npz, .csv, a "
                        "raw dump); without it the settings say everything (--dither-hz)")
    parser.add_argument("-o", "--output", required=True, metavar="DIR",
                        help="folder for NAME.h, NAME.c and NAME_capacity.h (created)")
    parser.add_argument("--name", default="gyros",
                        help="C identifier the files and symbols are named by (default gyros)")
    parser.add_argument("--axes", type=int, default=None,
                        help="gyro axes without a recording (default 1; a comma-list setting sets "
                        "it too); with a raw dump, its interleaved axes")
    parser.add_argument("--yardstick", action="store_true",
                        help="also compute the FIR output where the method does not need it")
    add_input_arguments(parser)
    add_setting_arguments(parser)


def run(args) -> int:
    """Configure, export, write; print one line saying what was written."""
    settings = settings_from_args(args)
    method, zero_lag = method_from_args(args)
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: exists and is not a folder (export-c's output folder)")
    if args.fs is not None:
        check_sample_rate(args.fs)
    if args.input is None:
        if "dither_hz" not in settings:
            raise InputError("export-c without a recording needs --dither-hz (or give a "
                             "recording to configure from)")
        fs = args.fs if args.fs is not None else 4000.0
        if method == "kalman-iq" and "tune" not in settings:
            settings["tune"] = 0  # no data to tune on: design_iqkf's defaults
        dm = Demodulator(fs=fs, method=method, n_gyros=args.axes, fir_combination=zero_lag, **settings)
        if dm.needs_data:
            raise InputError(f"export-c: method {method!r} with these settings is configured "
                             f"from data (tuning, a measured period): give a recording, or "
                             f"--tune 0 / a period")
        if dm.n_gyros is None:  # neither --axes nor per-gyro settings: one gyro
            dm = Demodulator(fs=fs, method=method, n_gyros=1, fir_combination=zero_lag, **settings)
        where = "settings"
    else:
        src = open_input(args)  # --axes: a raw dump's interleaved axes
        try:
            fs = fs_from_args(args, src)
            first = min(src.n_samples, max(int(CONFIGURE_SECONDS * fs) + 512,
                                           CONFIGURE_MAX_SAMPLES))
            dm = Demodulator(fs=fs, method=method, n_gyros=src.n_axes, fir_combination=zero_lag,
                             whole_record=first >= src.n_samples, **settings)
            head = next(src.chunks(first, first_samples=first))
            dm.configure(head, where=src.where)
            check_dither_found(src, dm.settings)
        finally:
            close = getattr(src, "close", None)
            if close is not None:
                close()
        where = str(src.path)
    paths = export_c_from_demodulator(dm, name=args.name, yardstick=args.yardstick).write(out)
    print(f"{', '.join(str(p) for p in paths)}: method {method}, {len(dm._channels)} axis(es), fs "
          f"{fs:g} Hz, configured from {where}")
    return 0
