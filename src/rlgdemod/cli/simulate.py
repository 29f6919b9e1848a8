"""The ``rlgdemod simulate`` subcommand: write a simulated gyro record and its truth to a file.

The main command line builds the subparser and calls :func:`add_arguments` on it, then :func:`run`
with the parsed arguments; an :class:`~rlgdemod.errors.InputError` from :func:`run` is the user's
mistake, which the main command line prints as one line (exit status 2).

Output by extension of ``-o FILE``:

* ``.npz``: arrays ``counts``, ``truth``, ``dither``, ``fs`` (Hz), ``counter_bits`` and
  ``params_json`` (every parameter used, a JSON string); with dropped samples also
  ``sample_numbers`` (``rlgdemod demod --time-column sample_numbers``); with lock-in also
  ``lock_error`` (the lock-in error in the counts, pulses) and ``sensed`` (``truth`` plus its part
  below the dither: :meth:`rlgdemod.sim.simulator.Record.sensed`, what a demodulator can follow).
* ``.npy``: the counts (as ``int8``, ``int16``, ``int32`` for a counter of that width, which
  ``rlgdemod demod`` unwraps modulo it; else ``int64``); the truth beside it as
  ``<stem>.truth.npy``.
* ``.csv``: the counts, under a comment line ``# fs=4000 counter_bits=32`` (which ``rlgdemod demod``
  reads) and a header line (``counts``, or ``counts_x,counts_y,counts_z``); the truth beside it as
  ``<stem>.truth.csv`` (``truth`` or ``truth_x,...``, pulses). With dropped samples a first column
  ``sample`` numbers the kept samples (``rlgdemod demod --time-column sample``); ``.npy`` and raw
  dumps cannot carry them, and are refused for such a record.

What an ``.npy`` or a raw dump cannot carry (a sample rate other than 4000 Hz, an odd counter
width, a ``.bin``'s width) is printed as the flags to give ``rlgdemod demod``.
* ``.i16``, ``.i32``, ``.i64``: raw little-endian counter dumps of that width (the counts wrapped to
  it, axes interleaved sample by sample); ``.bin``: the same at the smallest of 16/32/64 bits that
  holds ``counter_bits``. The truth beside it as ``<stem>.truth.npy``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from rlgdemod.errors import InputError
from rlgdemod.sim.simulator import list_scenarios, simulate, wrap_counts

#: Raw dump extension -> counter width in bits (None: from counter_bits).
RAW_WIDTHS = {".i16": 16, ".i32": 32, ".i64": 64, ".bin": None}
EXTENSIONS = (".npz", ".npy", ".csv") + tuple(RAW_WIDTHS)

# direct flags: (flag, parameter name)
_FLAGS = (("--dither-hz", "dither_hz"), ("--dither-pulses", "dither_pulses"),
          ("--arw-deg-rth", "arw_deg_rth"), ("--pulse-arcsec", "pulse_arcsec"),
          ("--counter-bits", "counter_bits"))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``simulate`` subcommand's arguments to ``parser``.

    Examples
    --------
    >>> import argparse
    >>> from rlgdemod.cli import simulate as cli_simulate
    >>> p = argparse.ArgumentParser(prog="rlgdemod simulate")
    >>> cli_simulate.add_arguments(p)
    >>> args = p.parse_args(["radar_scan", "--seconds", "1", "--set", "sector_deg=60"])
    >>> args.scenario, args.seconds, args.set
    ('radar_scan', 1.0, ['sector_deg=60'])
    """
    parser.add_argument("scenario", nargs="?", metavar="SCENARIO",
                        help="named scenario (see --list)")
    parser.add_argument("--list", action="store_true", help="list the scenarios and exit")
    parser.add_argument("--seconds", type=float, default=2.0, help="record length, s (default 2)")
    parser.add_argument("--fs", type=float, default=4000.0, help="sample rate, Hz (default 4000)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="override a simulator parameter; VALUE is a JSON number or list, else "
                             "a string (repeatable), e.g. --set noise_injection=0.43")
    parser.add_argument("--dither-hz", metavar="HZ",
                        help="dither frequency, Hz (one number, or one per axis: 343,379,411)")
    parser.add_argument("--dither-pulses", metavar="PULSES", help="peak dither amplitude, pulses")
    parser.add_argument("--arw-deg-rth", metavar="ARW", help="angle random walk, deg/sqrt(h)")
    parser.add_argument("--pulse-arcsec", metavar="ARCSEC", help="angle of one pulse, arcsec")
    parser.add_argument("--counter-bits", metavar="BITS", help="counter width, bits (16, 32, 64)")
    parser.add_argument("-o", "--output", metavar="FILE",
                        help=f"output file: {', '.join(EXTENSIONS)} (by extension)")


def parse_value(text: str):
    """A ``--set`` value: a JSON number or list, a comma-separated list of numbers, else the string.

    Examples
    --------
    >>> from rlgdemod.cli.simulate import parse_value
    >>> parse_value("0.43"), parse_value("[50, 90]"), parse_value("343,379,411"), parse_value("sine")
    (0.43, [50, 90], [343, 379, 411], 'sine')
    """
    try:
        return json.loads(text)
    except ValueError:
        pass
    if "," in text:
        try:
            return [json.loads(part) for part in text.split(",")]
        except ValueError:
            pass
    return text


def _overrides(args) -> dict:
    out: dict = {}
    for item in args.set:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise InputError(f"--set expects NAME=VALUE, got {item!r}")
        if name in out:
            raise InputError(f"--set {name} given twice")
        if name in ("scenario", "seconds", "fs", "seed"):
            raise InputError(f"--set {name}=... is not a simulator parameter: give "
                             f"{'the SCENARIO argument' if name == 'scenario' else '--' + name}")
        out[name] = parse_value(value.strip())
    for flag, name in _FLAGS:
        value = getattr(args, name)
        if value is None:
            continue
        if name in out:
            raise InputError(f"{name} given both as {flag} and as --set {name}=...")
        out[name] = parse_value(value)
    return out


#: Counter widths an .npy stores as an integer type of that width (others: int64).
_NPY_TYPES = {8: np.int8, 16: np.int16, 32: np.int32}


def demod_flags(rec, path) -> list[str]:
    """What ``rlgdemod demod`` needs to be told to read ``path`` as written (an .npy or a raw dump
    has no room for the sample rate; an .npy of an odd counter width none for counter_bits).

    Examples
    --------
    >>> from rlgdemod.sim.simulator import simulate
    >>> rec = simulate("static", seconds=0.1, fs=8000.0, counter_bits=20)
    >>> demod_flags(rec, "s.npy"), demod_flags(rec, "s.csv"), demod_flags(rec, "s.bin")
    (['--fs 8000', '--counter-bits 20'], [], ['--fs 8000', '--format int32'])
    """
    ext = Path(path).suffix.lower()
    if ext in (".npz", ".csv"):
        return []
    flags = [f"--fs {rec.fs:.17g}"] if rec.fs != 4000.0 else []
    if ext == ".npy" and rec.counter_bits < 64 and rec.counter_bits not in _NPY_TYPES:
        flags.append(f"--counter-bits {rec.counter_bits}")
    if ext == ".bin":
        flags.append(f"--format int{_raw_width(ext, rec.counter_bits)}")
    return flags


def _raw_width(ext: str, counter_bits: int) -> int:
    return RAW_WIDTHS[ext] or next(w for w in (16, 32, 64) if w >= counter_bits)


def _stem(path: Path) -> Path:
    return path.with_suffix("")


def _columns(prefix: str, axes: int) -> str:
    return prefix if axes == 1 else ",".join(f"{prefix}_{c}" for c in "xyz"[:axes])


def write_record(rec, path) -> list[Path]:
    """Write a :class:`~rlgdemod.sim.simulator.Record` to ``path`` by its extension; return the files."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in EXTENSIONS:
        raise InputError(f"output {str(path)!r}: unknown extension {ext or '(none)'!r}; use one of "
                         f"{', '.join(EXTENSIONS)}")
    if not path.parent.is_dir():
        raise InputError(f"output {str(path)!r}: directory {str(path.parent)!r} does not exist")
    axes = rec.n_axes
    try:
        numbers = getattr(rec, "sample_numbers", None)  # dropped samples: the kept ones' numbers
        if ext == ".npz":
            extra = {} if numbers is None else {"sample_numbers": numbers}
            if getattr(rec, "lock_error", None) is not None:  # the gyro's, in the counts
                extra.update(lock_error=rec.lock_error, sensed=rec.sensed())
            np.savez(path, counts=rec.counts, truth=rec.truth, dither=rec.dither,
                     fs=np.float64(rec.fs), counter_bits=np.int64(rec.counter_bits),
                     params_json=np.array(json.dumps(rec.params)), **extra)
            return [path]
        if numbers is not None and ext != ".csv":
            raise InputError(f"output {str(path)!r}: this record has dropped samples, and "
                             f"{ext} has no room for their sample numbers; write .npz or .csv")
        if ext == ".npy":
            truth_path = Path(f"{_stem(path)}.truth.npy")
            # a counter of 8, 16 or 32 bits as that integer type, which a reader unwraps modulo
            # its width (an .npy has no room for counter_bits)
            np.save(path, rec.counts.astype(_NPY_TYPES.get(rec.counter_bits, np.int64)))
            np.save(truth_path, rec.truth)
            return [path, truth_path]
        if ext == ".csv":
            truth_path = Path(f"{_stem(path)}.truth.csv")
            # the comment line carries what an .npz does: `rlgdemod demod` reads fs and
            # counter_bits from it
            body, names = rec.counts.reshape(len(rec), axes), _columns("counts", axes)
            if numbers is not None:  # `rlgdemod demod --time-column sample` reads them
                body, names = np.column_stack([numbers, body]), "sample," + names
            np.savetxt(path, body, fmt="%d", delimiter=",",
                       header=f"# fs={rec.fs:.17g} counter_bits={rec.counter_bits}\n"
                              f"{names}", comments="")
            np.savetxt(truth_path, rec.truth.reshape(len(rec), axes), fmt="%.6f", delimiter=",",
                       header=_columns("truth", axes), comments="")
            return [path, truth_path]
        if axes > 1:  # a raw dump is one counter: the axes would interleave into one long record
            raise InputError(f"output {str(path)!r}: a raw counter dump holds one gyro, this record "
                             f"has {axes}; write .npy, .npz or .csv")
        width = _raw_width(ext, rec.counter_bits)
        # The file's own width is the counter's: wrap the unwrapped counts to it, so that a reader
        # unwrapping modulo the sample width recovers them (a 16-bit counter in a 32-bit dump would
        # otherwise wrap where the file's width says it cannot).
        raw = wrap_counts(rec.unwrapped(), width) if width < 64 else rec.unwrapped()
        truth_path = Path(f"{_stem(path)}.truth.npy")
        raw.astype(f"<i{width // 8}").tofile(path)
        np.save(truth_path, rec.truth)
        return [path, truth_path]
    except OSError as exc:
        raise InputError(f"output {str(path)!r}: cannot write ({exc.strerror or exc})") from exc


def run(args) -> int:
    """Run ``rlgdemod simulate`` with parsed arguments; return the exit status.

    Examples
    --------
    >>> import argparse, tempfile, pathlib
    >>> from rlgdemod.cli import simulate as cli_simulate
    >>> p = argparse.ArgumentParser()
    >>> cli_simulate.add_arguments(p)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = pathlib.Path(d) / "rec.npz"
    ...     status = cli_simulate.run(p.parse_args(["static", "--seconds", "0.1", "-o", str(out)]))
    ...     print(status, out.exists())  # doctest: +ELLIPSIS
    wrote ...rec.npz: 400 samples x 1 axis at 4000 Hz (0.1 s), scenario static, seed 0
    0 True
    """
    if args.list:
        scenarios = list_scenarios()
        width = max(map(len, scenarios))
        for name, desc in scenarios.items():
            print(f"{name:<{width}}  {desc}")
        return 0
    if not args.scenario:
        raise InputError(f"simulate: give a SCENARIO ({', '.join(list_scenarios())}) or --list")
    rec = simulate(args.scenario, seconds=args.seconds, fs=args.fs, seed=args.seed,
                   **_overrides(args))
    axes = rec.n_axes
    what = (f"{len(rec)} samples x {axes} {'axis' if axes == 1 else 'axes'} at {rec.fs:g} Hz "
            f"({rec.params['seconds']:g} s), scenario {args.scenario}, seed {args.seed}")
    if not args.output:
        print(f"simulated {what}; nothing written (give -o FILE)")
        return 0
    files = write_record(rec, args.output)
    beside = f"; truth in {files[1]}" if len(files) > 1 else ""
    print(f"wrote {files[0]}: {what}{beside}")
    flags = demod_flags(rec, files[0])
    if flags:
        print(f"{files[0]}: pass {' '.join(flags)} when demodulating (the file does not record "
              f"{'it' if len(flags) == 1 else 'them'})")
    return 0
