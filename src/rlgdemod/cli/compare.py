"""``rlgdemod compare``: every demodulation method on the same record, as one table.

    rlgdemod compare SCENARIO [--seconds 4] [--seed 0] [--pickoff-sim] [--plot FILE]
    rlgdemod compare FILE [--truth FILE] [--pickoff FILE] [--fs HZ] [--counter-bits N] [--plot FILE]

SCENARIO is one of :func:`rlgdemod.sim.simulator.list_scenarios` (simulated with its truth); FILE a counter
recording as ``rlgdemod demod`` reads it. Without a truth, errors are measured against the
time-aligned FIR. The main command line adds the sub-command with :func:`add_arguments` and calls
:func:`run`; user errors are :class:`~rlgdemod.errors.InputError` (one line, exit status 2).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from rlgdemod.cli.args import add_setting_arguments, fs_from_args, open_input, settings_from_args
from rlgdemod.core.counter import truth_on_counter_scale
from rlgdemod.errors import InputError
from rlgdemod.io.readers import load_signal
from rlgdemod.metrics.comparison import compare, simulated_pickoff
from rlgdemod.report.html import write_compare_report
from rlgdemod.sim.simulator import list_scenarios, simulate

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``compare`` arguments to ``parser``.

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(prog="rlgdemod compare")
    >>> add_arguments(p)
    >>> a = p.parse_args(["radar_scan", "--seed", "3", "--methods", "fir,kalman"])
    >>> a.source, a.seed, a.methods, a.seconds
    ('radar_scan', 3, 'fir,kalman', 4.0)
    """
    parser.add_argument("source", metavar="SCENARIO|FILE",
                        help="a simulator scenario (see `rlgdemod simulate --list`) or a counter "
                             "recording (.npy, .npz, .csv, .mat, .h5, raw .i16/.i32/.i64...)")
    parser.add_argument("--truth", metavar="FILE",
                        help="true angle of FILE, pulses: .npy, .npz (array 'truth') or .csv")
    parser.add_argument("--pickoff", metavar="FILE",
                        help="a dither pickoff sampled with the counts (pulses of dither angle): "
                             ".npy, .npz (array 'pickoff') or .csv; adds the /pickoff rows")
    parser.add_argument("--pickoff-sim", action="store_true",
                        help="scenario: simulate a pickoff (the dither 0.3 sample late + 0.3 "
                             "pulse noise) and add the /pickoff rows")
    parser.add_argument("--seconds", type=float, default=4.0, help="scenario length, s (default 4)")
    parser.add_argument("--seed", type=int, default=0, help="scenario seed (default 0)")
    parser.add_argument("--fs", type=float, default=None,
                        help="sample rate, Hz (a scenario: simulated at it, default 4000; a FILE: "
                        "default its own, required when it has none)")
    parser.add_argument("--counter-bits", type=int, default=None,
                        help="FILE: the counts wrap at this width")
    parser.add_argument("--column", help="FILE: CSV column of the counts (default: the first)")
    parser.add_argument("--methods", metavar="LIST",
                        help="comma list of rows: NAME, NAME+zl (FIR + stripper), NAME-zl "
                             "(stripper alone), NAME/pickoff; default: every method")
    parser.add_argument("--settle-s", type=float, default=None, metavar="S",
                        help="initial span skipped, s (default 0.25)")
    parser.add_argument("--no-cost", action="store_true", help="skip timing the C core")
    parser.add_argument("--plot", metavar="FILE", help="draw the errors over time (.png/.pdf/.svg; "
                        "needs the [plot] extra)")
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    parser.add_argument("--report", metavar="DIR", help="also write an HTML report overlaying the "
                        "methods to DIR (needs matplotlib)")
    add_setting_arguments(parser)


def _load_array(path: Path, name: str) -> np.ndarray:
    return np.asarray(load_signal(path, name, 1), dtype=np.float64)


def run(args: argparse.Namespace) -> int:
    settings = settings_from_args(args)
    scenarios = list_scenarios()
    if args.plot or args.report:  # fail before the work, not after it
        try:
            import matplotlib
        except ImportError:
            raise InputError(f'--{"plot" if args.plot else "report"} needs matplotlib: pip install '
                             '"rlgdemod[plot]"') from None
        matplotlib.use("Agg")  # the command chooses the backend; the library uses Figure only
    if args.source in scenarios:
        if args.truth or args.pickoff:
            raise InputError("--truth and --pickoff are for a FILE; a scenario has its own")
        kw = {} if args.fs is None else {"fs": args.fs}
        rec = simulate(args.source, args.seconds, seed=args.seed, **kw)
        pickoff = simulated_pickoff(rec, seed=args.seed) if args.pickoff_sim else None
        table = compare(rec, methods=args.methods, pickoff=pickoff, settle_s=args.settle_s,
                        time_cost=not args.no_cost, **settings)
        table.meta["source"] = f"scenario {args.source} ({args.seconds:g} s, seed {args.seed})"
    else:
        path = Path(args.source)
        if not path.exists() and path.suffix == "":
            raise InputError(f"{args.source!r} is neither a scenario ({', '.join(scenarios)}) nor "
                             f"a file")
        if args.pickoff_sim:
            raise InputError("--pickoff-sim is for a scenario; give a FILE's pickoff with --pickoff")
        src = open_input(args, path)
        if src.n_axes != 1:
            raise InputError(f"{path}: {src.n_axes} axes; compare one at a time (--column)")
        counts = src.read()
        truth = None if args.truth is None else _load_array(Path(args.truth), "truth")
        pickoff = None if args.pickoff is None else _load_array(Path(args.pickoff), "pickoff")
        for what, arr, name in (("truth", truth, args.truth), ("pickoff", pickoff, args.pickoff)):
            if arr is not None and arr.shape != counts.shape:
                raise InputError(f"{name}: {what} has shape {arr.shape}, {path} has "
                                 f"{counts.shape}")
        fs = fs_from_args(args, src)  # the rule of every command (io.samplerate)
        if truth is not None:  # a simulated truth is not wrapped: onto the unwrapped counts' scale
            truth = truth_on_counter_scale(truth, counts[:1], src.counter_bits)
        table = compare(counts, truth=truth, fs=fs, methods=args.methods, pickoff=pickoff,
                        settle_s=args.settle_s, time_cost=not args.no_cost, **settings)
        table.meta["source"] = str(path)
    if args.json:
        print(json.dumps({"reference": table.reference, "meta": table.meta, "rows": table.rows},
                         indent=2))
    else:
        print(table.format())
    if args.plot:
        from rlgdemod.viz import figures  # the plot extra, checked above

        figures.save_figure(figures.plot_comparison_errors(table), args.plot)
        if not args.json:
            print(f"{args.plot}: errors over time")
    if args.report:
        path = write_compare_report(args.report, table.counts, table.results, table.truth,
                                    title=f"rlgdemod compare: {table.meta['source']}",
                                    pulse_arcsec=table.meta["pulse_arcsec"],
                                    settle_s=args.settle_s)
        if not args.json:
            print(f"report: {path}")
    return 0
