"""What the sub-commands share: the parser class, the input and method arguments, the demodulator
settings as flags, and reading them back (:func:`settings_from_args`, :func:`fs_from_args`,
:func:`method_from_args`).
"""

from __future__ import annotations

import argparse
import sys

from rlgdemod import __version__
from rlgdemod.api import DEFAULT_METHOD, check_sample_rate
from rlgdemod.cli.parser import CommandParser
from rlgdemod.errors import InputError
from rlgdemod.io.checks import dither_findings
from rlgdemod.io.rawfile import BYTE_ORDERS
from rlgdemod.io.readers import INPUT_FORMATS, RAW_FORMATS, open_counts
from rlgdemod.io.output_names import (DEFAULT_CSV_QUANTITIES, QUANTITIES, gyro_names,
                                      parse_csv_quantities)
from rlgdemod.io.samplerate import gap_warning, resolve_sample_rate
from rlgdemod.settings import SETTINGS, cli_help
from rlgdemod.settings_file import SavedSettings, load_settings, save_settings

__all__ = ["CommandParser", "add_setting_arguments", "add_input_arguments", "method_from_args",
           "fir_combination_choice", "fs_from_args", "settings_from_args", "SETTING_HELP",
           "add_output_arguments", "writer_options", "saved_settings_from_args",
           "save_settings_from_run", "open_input", "warn", "check_dither_found", "record_warnings"]

#: Settings that take a value on the command line, with their help text (units and defaults
#: included): generated from the settings registry (rlgdemod.settings), so they cannot disagree.
SETTING_HELP = {s.name: cli_help(s) for s in SETTINGS.values() if s.cli}


def _numbers(text: str, what: str) -> list:
    """'343,379' -> [343.0, 379.0] (a whole number as an int); an InputError saying ``what``."""
    vals = []
    for p in (p.strip() for p in text.split(",")):
        try:
            vals.append(int(p) if p.lstrip("-").isdigit() else float(p))
        except ValueError:
            raise InputError(f"{what} {text!r} is not a number (or a comma list of numbers)") from None
    return vals


def _setting_value(text: str, name: str | None = None):
    """'343' -> 343.0, '343,379,411' -> [343.0, 379.0, 411.0] (one value per gyro); 'measure'.
    A setting whose value is a list (``iq_vibration_hz``): '150' -> [150.0], '60,140' -> [60.0,
    140.0] (every gyro's lines), '150;none;60,140' -> one list per gyro, 'none' -> [] (no lines).

    >>> _setting_value("343,379"), _setting_value("150", "iq_vibration_hz")
    ([343, 379], [150])
    >>> _setting_value("150; none; 60,140.5", "iq_vibration_hz")
    [[150], [], [60, 140.5]]
    """
    if text.strip() == "measure":  # period_samples measured on the data
        return "measure"
    if name is not None and SETTINGS[name].listed:
        flag = SETTINGS[name].flag

        def one(part: str) -> list:
            return [] if part.strip().lower() in ("", "none") else _numbers(part, flag)
        parts = text.split(";")
        return one(parts[0]) if len(parts) == 1 else [one(p) for p in parts]
    vals = _numbers(text, "setting value")
    return vals[0] if len(vals) == 1 else vals


def add_setting_arguments(parser: argparse.ArgumentParser) -> None:
    """A ``--flag`` for every setting of the registry that has one (rlgdemod.settings)."""
    g = parser.add_argument_group("demodulator settings (a comma list gives each gyro its own)")
    for name, help_text in SETTING_HELP.items():
        g.add_argument(SETTINGS[name].flag, dest="setting_" + name, metavar="V", help=help_text)


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """How to read a recording and which method: shared by ``demod`` and ``report``."""
    parser.add_argument("--fs", type=float, default=None, help="sample rate, Hz (default: the "
                        "file's: an .npz's or .mat's fs, a CSV's '# fs=' comment, an HDF5 'fs' "
                        "attribute, else the step of its time column (time_s, t...); required "
                        "for other files; a file's rate that disagrees is a warning)")
    parser.add_argument("--format", choices=list(INPUT_FORMATS), metavar="FORMAT",
                        help="input format: " + ", ".join(INPUT_FORMATS) + " (default: from the "
                        "extension: .npy .npz .csv .mat .h5 .hdf5, raw .i8 .i16 .i32 .i64 .u8 "
                        ".u16 .u32 .u64)")
    if "--axes" not in parser._option_string_actions:  # export-c has its own, used the same way
        parser.add_argument("--axes", type=int, default=None, metavar="N",
                            help="a raw dump holds N axes interleaved, one word of each per "
                            "sample (default 1)")
    parser.add_argument("--byte-order", choices=list(BYTE_ORDERS), default=None,
                        help="a raw dump's words (default little)")
    parser.add_argument("--variable", metavar="NAME",
                        help="the array of a .mat, .h5 (a dataset's path) or .npz file that holds "
                        "the counts (default: 'counts'; in a .mat or .h5, else the only numeric "
                        "array that is not a time; the ones there are listed when it is missing "
                        "or unclear)")
    parser.add_argument("--column", help="CSV column(s) by name or 0-based index, or an array's "
                        "columns (gyros) by index; a comma list for several gyros (default: a "
                        "CSV's 'counts', or counts_0, counts_1... or counts_x..., else its first "
                        "column that is not a time; an array's every column)")
    parser.add_argument("--counter-bits", type=int, default=None,
                        help="the counts wrap at this width: unwrap them; 64: they never wrap "
                        "(default for raw dumps and integer arrays narrower than 64 bits: their "
                        "samples' width; other counts are taken as unwrapped, and jumps of a "
                        "counter's width in them are an error)")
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


def fir_combination_choice(args) -> str:
    """``--fir-combination`` (or its old name ``--zero-lag``): "default", "on" or "off"."""
    if args.fir_combination is not None and args.zero_lag is not None:
        raise InputError("--zero-lag is the old name of --fir-combination: give one of them")
    return args.fir_combination or args.zero_lag or "default"


def method_from_args(args, saved: SavedSettings | None = None) -> tuple[str, bool | None]:
    """The method (``--method``, else a ``--settings`` file's, else the default) and its
    fir_combination choice (None: the method's default, or the settings file's)."""
    method = args.method if args.method is not None else (
        saved.method if saved is not None else DEFAULT_METHOD)
    return method, {"default": None, "on": True, "off": False}[fir_combination_choice(args)]


def open_input(args, path=None):
    """The recording ``path`` (default ``args.input``) opened as the input flags say: every
    command reads its input through here."""
    return open_counts(args.input if path is None else path, fmt=getattr(args, "format", None),
                       column=getattr(args, "column", None),
                       counter_bits=getattr(args, "counter_bits", None),
                       axes=getattr(args, "axes", None),
                       byte_order=getattr(args, "byte_order", None),
                       variable=getattr(args, "variable", None),
                       time_column=getattr(args, "time_column", None),
                       time_unit=getattr(args, "time_unit", None))


def warn(src, messages=()) -> None:
    """New warnings kept in ``src.warnings`` (for the result's settings), and every one not yet
    shown (the reader's too) printed on stderr, one line each."""
    for text in messages:
        if text and text not in src.warnings:
            src.warnings.append(text)
    for text in src.warnings[src.warnings_shown:]:
        print(f"rlgdemod: warning: {text}", file=sys.stderr)
    src.warnings_shown = len(src.warnings)


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """What ``demod`` writes besides OUTPUT, and the settings it saves or takes."""
    parser.add_argument("--csv-columns", metavar="LIST", default=None,
                        help=f"a .csv OUTPUT's columns, a comma list of {', '.join(QUANTITIES)} "
                        f"(gains: the method's, by name), or all (default time,zero_lag: each "
                        f"sample's time_s and each gyro's zero-lag angle, to 0.001 pulse; from a "
                        f"CSV INPUT without a time or sample column, zero_lag alone, as its "
                        f"layout is; .npz and .mat hold them all)")
    parser.add_argument("--save-settings", metavar="FILE", default=None,
                        help="write what configuration and tuning found (each gyro's dither "
                        "frequency, its filters, kalman-iq's tuned noise and vibration modes) as "
                        "JSON to FILE, for "
                        "--settings or Demodulator(settings=...) to give exactly this run's output")
    parser.add_argument("--settings", metavar="FILE", default=None,
                        help="demodulate with the settings a --save-settings run wrote, or that "
                        "an output .npz (or a CSV output's .json sidecar) holds (nothing "
                        "is found or tuned again; its method, unless --method, which must agree; "
                        "a setting flag may not repeat one of the file's)")


def saved_settings_from_args(args) -> SavedSettings | None:
    """``--settings FILE``, read and checked; None without it."""
    if getattr(args, "settings", None) is None:
        return None
    return load_settings(args.settings)


def writer_options(args):
    """The ResultWriter keywords of the output flags: a function of the opened input (its
    columns name the gyros)."""
    output = str(getattr(args, "output", ""))
    text = getattr(args, "csv_columns", None)
    if text is not None and not output.lower().endswith(".csv"):
        raise InputError(f"--csv-columns: {output} is not a .csv (an .npz or .mat holds every "
                         f"quantity)")
    chosen = parse_csv_quantities(text)  # a bad list fails before the input is read

    def options(src) -> dict:
        quantities = chosen
        if text is None and src.fmt == "csv" and getattr(src, "timebase", None) is None:
            # the input's layout kept: a CSV of counts alone gives the angles alone (its row is
            # the sample number, fs is in the sidecar), at most twice its size
            quantities = tuple(q for q in DEFAULT_CSV_QUANTITIES if q != "time")
        return {"gyro_names": gyro_names(src.columns, src.n_axes), "csv_quantities": quantities,
                "metadata": {"rlgdemod_version": __version__, "input": str(src.path),
                             "input_format": src.fmt, "input_columns": list(src.columns)}}
    return options


def save_settings_from_run(args, settings: list, names) -> None:
    """``--save-settings FILE``: what the run configured, written to FILE."""
    path = getattr(args, "save_settings", None)
    if path is not None:
        save_settings(path, SavedSettings.from_run(settings, gyro_names=names))


def fs_from_args(args, src) -> float:
    """The sample rate by the one rule of :func:`rlgdemod.io.samplerate.resolve_sample_rate`
    (``--fs``, the file's ``fs``, its time column), checked (finite, > 0), the file named when its
    own ``fs`` is the bad one; the warnings it gives are printed (:func:`warn`)."""
    if args.fs is not None:
        check_sample_rate(args.fs)
    stored = src.fs
    if stored is not None and args.fs is None:
        try:
            check_sample_rate(stored)
        except InputError as e:
            raise InputError(f"{src.path}: {e} (the file's own fs; give the right one with --fs "
                             f"HZ)") from None
    fs, notes, _ = resolve_sample_rate(src.path, args.fs, stored, src.timebase)
    fs = check_sample_rate(fs)
    if getattr(args, "time_column", None) is None:
        notes.append(gap_warning(src.path, src.timebase, fs))
    warn(src, notes)
    return fs


def check_dither_found(src, settings) -> None:
    """The detected dither checked against real gyros' (:func:`~rlgdemod.io.checks.dither_findings`:
    an error for an amplitude no gyro has, warnings printed), after configuration."""
    warn(src, dither_findings(settings, str(src.where), raw_dump=src.fmt in RAW_FORMATS))


def record_warnings(src, settings) -> None:
    """The input's warnings into each gyro's ``settings["warnings"]`` (a list of lines), once the
    record is demodulated: those kept till then (``src.warnings_after``) printed first."""
    warn(src, getattr(src, "warnings_after", ()))
    for s in settings:
        if isinstance(s, dict) and src.warnings:
            have = s.setdefault("warnings", [])
            have.extend(w for w in src.warnings if w not in have)


def settings_from_args(args) -> dict:
    out = {}
    for name in SETTING_HELP:
        v = getattr(args, "setting_" + name, None)
        if v is not None:
            out[name] = _setting_value(v, name)
    return out
