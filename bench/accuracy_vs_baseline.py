"""The accuracy table beside an older commit's, and every figure more than 5 % worse, in one run.

    python bench/accuracy_vs_baseline.py [--baseline 1e753dd] [--seeds 1 2 3] [--limit 0.05]
    python bench/accuracy_vs_baseline.py --baseline-tree DIR --baseline-core DIR ...

Issue 10 asks that no figure of the accuracy table be more than 5 % worse than before its work
(commit ``1e753dd``, the default ``--baseline``, built in a temporary git worktree as
:mod:`bench_default_cost` builds it). Each tree's own ``bench/accuracy_table.py --seed N`` runs in
its own process; the rows both tables have (scenario and overrides) are compared figure by figure
(each method's RMS and max, pulses), and every figure of this tree above ``(1 + --limit)`` times
the baseline's is listed, with the row's other figures beside it. The baseline's table has fewer
rows (the field-fault rows came with issue 10); those are left out, and said so.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_default_cost import ROOT, add_baseline_arguments, baseline, tree_env

#: a figure of the table: "RMS / max", or a block's "a b c / x y z"
FIGURE = re.compile(r"((?:\d+\.\d+ )*\d+\.\d+) / ((?:\d+\.\d+ )*\d+\.\d+)")


def table(tree: Path, env: dict, seed: int) -> tuple[list[str], dict]:
    """``(method columns, {row key: [(rms list, max list) per method]})`` of ``tree``'s
    accuracy_table.py for ``seed``."""
    proc = subprocess.run([sys.executable, str(tree / "bench" / "accuracy_table.py"), "--seed",
                           str(seed)], env=env, capture_output=True, text=True,
                          cwd=tempfile.gettempdir())
    if proc.returncode != 0:
        raise SystemExit(f"accuracy_vs_baseline.py: {tree}'s accuracy_table.py failed: "
                         f"{proc.stderr.strip()[-400:]}")
    lines = proc.stdout.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("scenario"))
    methods = re.split(r"\s{2,}", lines[head].strip())[2:]
    rows = {}
    for ln in lines[head + 1:]:
        found = list(FIGURE.finditer(ln))
        if not found:
            continue
        key = " ".join(ln[:found[0].start()].split())  # scenario and overrides
        rows[key] = [([float(v) for v in m.group(1).split()],
                      [float(v) for v in m.group(2).split()]) for m in found]
    return methods, rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_baseline_arguments(ap)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--limit", type=float, default=0.05, help="worse by more than this: listed")
    args = ap.parse_args()
    with baseline(args, ap) as (base_tree, core, label):
        worse, compared, left_out = [], 0, set()
        for seed in args.seeds:
            methods, mine = table(ROOT, tree_env(None, None), seed)
            _, base = table(base_tree, tree_env(base_tree / "src", core), seed)
            left_out |= set(mine) - set(base)
            for key in base:
                if key not in mine:
                    continue
                for method, (b, m) in zip(methods, zip(base[key], mine[key])):
                    for what, old, new in (("RMS", b[0], m[0]), ("max", b[1], m[1])):
                        for o, n in zip(old, new):
                            compared += 1
                            if o > 0 and n > (1 + args.limit) * o:
                                worse.append((seed, key, method, what, o, n, b, m))
    print(f"accuracy_table.py, seeds {' '.join(map(str, args.seeds))}: this tree against "
          f"{label}, {compared} figures of the rows both have; "
          f"{len(worse)} more than {args.limit:.0%} worse")
    for seed, key, method, what, o, n, b, m in worse:
        print(f"  seed {seed}  {key:<45} {method:<22} {what} {o:g} -> {n:g} "
              f"({n / o - 1:+.0%}; the row {_row(b)} -> {_row(m)})")
    if left_out:
        print(f"rows the baseline's table does not have (not compared): "
              f"{', '.join(sorted(left_out))}")


def _row(figure) -> str:
    """A cell as the table prints it: RMS (3 decimals) / max (2), a block's axes side by side."""
    return (" ".join(f"{v:.3f}" for v in figure[0]) + " / "
            + " ".join(f"{v:.2f}" for v in figure[1]))

if __name__ == "__main__":
    main()
