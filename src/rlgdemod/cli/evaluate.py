"""``rlgdemod evaluate``: print the quality metrics of a demodulated record.

The main command line (:mod:`rlgdemod.cli`) adds a sub-command with :func:`add_arguments` and calls
:func:`run`; every user error is an :class:`~rlgdemod.errors.InputError` naming the file, array or
column, which the main command line prints as one line (exit status 2).

Files read:

* OUTPUT ``.npz`` (as written by ``rlgdemod demod``): arrays ``zero_lag``, ``fir``, ``stripped``
  (pulses, ``(n,)`` or ``(n, axes)``), optional ``gains`` and ``counts``; scalars ``fs`` (Hz) and
  ``delay`` (samples) (also accepted: ``fs_hz``, ``delay_samples``); optional ``method`` and
  ``settings`` (a JSON string, list of per-axis dicts).
* OUTPUT ``.csv`` written by ``rlgdemod demod --csv-columns all`` (its default CSV holds the time
  and the zero-lag angle alone, not the FIR evaluate needs): its JSON sidecar ``OUTPUT.json`` says
  what each column is, fs, the delay, the method and the settings. ``.mat``: as ``demod`` writes it.
* OUTPUT ``.csv`` without a sidecar: a header row with columns ``zero_lag,fir,stripped`` and the method's two gains
  (``w1,w2``; notch ``c,rho``; kalman-iq ``phasor_i,phasor_q``; none for fir and integer-period;
  ``w1,w2`` when the file names no method) (one gyro) or the same names with suffixes ``_0``, ``_1``, ... (several axes), optional ``counts`` / ``counts_0``...;
  optional ``# key=value`` comment lines give ``fs`` and ``delay`` (read as ``rlgdemod demod``
  reads comments: anywhere in the file, ``fs = 8000; counter_bits = 16`` too, the first line giving
  a key wins). ``--fs`` and ``--delay`` supply them otherwise.
* ``--truth`` / ``--counts``: ``.npy``, ``.npz`` (array ``truth`` / ``counts``) or ``.csv``; a CSV
  with a header must have the column ``truth`` / ``counts``, or one per axis ``truth_0``... or
  ``truth_x``... (a one-column file: that column); a CSV without a header gives its columns in
  order. ``--counts`` also takes a raw ``.i16`` / ``.i32`` / ``.i64`` dump. Counts of a wrapping
  counter are unwrapped first, as ``rlgdemod demod`` does: an ``.npz`` or a CSV (``# counter_bits=N``
  comment) with ``counter_bits`` < 64, an ``.npy`` of integers narrower than 64 bits, a raw dump.
* A truth (not wrapped) is shifted by whole counter turns onto the demodulated angles' scale; the
  counter width comes from OUTPUT's settings (``input_counter_bits`` or ``counter_bits``), else the
  truth's file (``counter_bits``), else ``--counts``. An OUTPUT ``.csv`` has no settings but its
  comment's ``counter_bits`` (written by demod since the input's width is known); else give
  ``--counts`` for a wrapped record.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from rlgdemod.core.counter import truth_on_counter_scale
from rlgdemod.errors import InputError
from rlgdemod.io.readers import load_signal_and_bits, match_shape
from rlgdemod.io.results import read_result_arrays, settings_counter_bits
from rlgdemod.metrics import format_table
from rlgdemod.metrics.evaluation import evaluate_with_curves
from rlgdemod.metrics.gaps import gaps_of_times
from rlgdemod.result import DemodResult

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``evaluate`` arguments to ``parser``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The sub-command's parser.

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(prog="rlgdemod evaluate")
    >>> add_arguments(p)
    >>> a = p.parse_args(["out.npz", "--truth", "truth.npy", "--json"])
    >>> a.output, a.truth, a.fs, a.json, a.pulse_arcsec
    ('out.npz', 'truth.npy', None, True, 0.466)
    """
    parser.add_argument("output", metavar="OUTPUT",
                        help="demodulated record: .npz, .mat or .csv (--csv-columns all) written by "
                        "`rlgdemod demod`")
    parser.add_argument("--truth", metavar="FILE",
                        help="true angle, pulses: .npy, .npz (array 'truth') or .csv "
                             "(column 'truth', or truth_0... / truth_x... per axis)")
    parser.add_argument("--counts", metavar="FILE",
                        help="raw counter angle, pulses, for the residual dither, if OUTPUT has "
                             "none: .npy, .npz (array 'counts'), .csv (column 'counts') or a raw "
                             ".i16/.i32/.i64 dump")
    parser.add_argument("--fs", type=float, metavar="HZ",
                        help="sample rate, Hz (needed when OUTPUT does not say)")
    parser.add_argument("--delay", type=int, metavar="SAMPLES",
                        help="FIR group delay, samples (needed when OUTPUT does not say)")
    parser.add_argument("--settle-s", type=float, metavar="S",
                        help="initial span to skip, s (default max(0.25 s, 4 x delay / fs))")
    parser.add_argument("--dither-hz", type=float, metavar="HZ",
                        help="dither frequency, Hz (default: from the settings, else the "
                             "spectral peak)")
    parser.add_argument("--pulse-arcsec", type=float, default=0.466, metavar="ARCSEC",
                        help="angle of one pulse, arcsec (default 0.466)")
    parser.add_argument("--json", action="store_true",
                        help="print the metrics as JSON instead of a table")


# --------------------------------------------------------------------------------------------------
# readers


# --------------------------------------------------------------------------------------------------


def run(args: argparse.Namespace) -> int:
    """Run ``rlgdemod evaluate`` with parsed arguments; print the table (or JSON) to stdout.

    Parameters
    ----------
    args : argparse.Namespace
        From a parser set up by :func:`add_arguments`.

    Returns
    -------
    int
        0 on success.

    Raises
    ------
    InputError
        A missing or unreadable file, a missing array or column, mismatched lengths (both are
        named), a non-finite value (the sample is named), an unknown sample rate or delay, or a
        record too short for the metrics (the number of samples needed is given).
    """
    if args.dither_hz is not None and not (math.isfinite(args.dither_hz) and args.dither_hz > 0):
        raise InputError(f"--dither-hz must be a positive number of Hz, got {args.dither_hz:g}")
    out_path = Path(args.output)
    arrays, fs, delay = read_result_arrays(out_path)
    shape = arrays["zero_lag"].shape
    for name in ("fir", "stripped"):
        if arrays[name].shape != shape:
            raise InputError(f"{out_path}: '{name}' has shape {arrays[name].shape}, "
                             f"'zero_lag' {shape}")
    if args.fs is not None:
        if fs is not None and not math.isclose(fs, args.fs, rel_tol=1e-9):
            raise InputError(f"{out_path} says fs = {fs:g} Hz but --fs {args.fs:g} was given")
        fs = args.fs
    if fs is None:
        raise InputError(f"{out_path}: no sample rate in the file; pass --fs HZ")
    if not fs > 0:
        raise InputError(f"sample rate must be > 0 Hz, got {fs:g}")
    if args.delay is not None:
        if delay is not None and delay != args.delay:
            raise InputError(f"{out_path} says delay = {delay:g} samples but --delay {args.delay} "
                             "was given")
        delay = args.delay
    if delay is None:
        raise InputError(f"{out_path}: no FIR delay in the file; pass --delay SAMPLES")
    if delay != int(delay) or delay < 0:
        raise InputError(f"{out_path}: FIR delay must be a whole number of samples >= 0, "
                         f"got {delay:g}")

    n_axes = 1 if len(shape) == 1 else shape[1]
    counts, counts_bits = arrays["counts"], None
    if args.counts is not None:
        path = Path(args.counts)
        loaded, counts_bits = load_signal_and_bits(path, "counts", n_axes)
        counts = match_shape(path, loaded, out_path, shape)
    elif counts is not None:
        counts = match_shape(out_path, counts, out_path, shape)
    truth = None
    if args.truth is not None:
        path = Path(args.truth)
        loaded, truth_bits = load_signal_and_bits(path, "truth", n_axes)
        truth = match_shape(path, loaded, out_path, shape)
        # A simulated truth is not wrapped; the demodulated angles start at the first (wrapped)
        # reading, which fir[0] holds exactly: put the truth on that scale. The counter's width:
        # what demod unwrapped at (the output's settings), else the truth's file, else --counts.
        bits = settings_counter_bits(arrays["settings"])
        for other in (truth_bits, counts_bits):
            if bits is None:
                bits = other
        truth = truth_on_counter_scale(truth, arrays["fir"][:1], bits)

    gains = arrays["gains"]
    if gains is None:
        gains = np.zeros((*shape, 2))
    result = DemodResult(zero_lag=arrays["zero_lag"], fir=arrays["fir"],
                         stripped=arrays["stripped"], gains=gains, fs=float(fs), delay=int(delay),
                         method=arrays["method"], settings=arrays["settings"])
    try:
        metrics = evaluate_with_curves(result, truth, counts=counts,
                                       pulse_arcsec=args.pulse_arcsec, settle_s=args.settle_s,
                                       dither_hz=args.dither_hz,
                                       gaps=gaps_of_times(arrays.get("time_s"), fs))[0]
    except InputError as exc:
        raise InputError(f"{out_path}: {exc}") from None
    if args.json:
        print(json.dumps(metrics, indent=2, allow_nan=False))
    else:
        print(format_table(metrics))
    return 0
