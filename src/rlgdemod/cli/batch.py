"""``rlgdemod batch INPUT... -o OUTDIR``: a fleet of recordings demodulated on Dask.

Each input (files, folders, globs) goes through ``demod``'s own code path (every ``demod`` option
applies to all of them) into ``OUTDIR/NAME.npz``, then its metrics (``evaluate`` without truth) into
``OUTDIR/NAME.metrics.json``; then the fleet summary: ``OUTDIR/summary.csv`` (one row per file, the
first line its header) and ``OUTDIR/summary.html`` (the table and the fleet's distributions).

Every file is written under a temporary name and renamed: an output exists whole or not at all,
and a file is done when its metrics record says so (written last). A second run into the same
OUTDIR resumes (``--resume``, the default): files done, whose input has not changed since (size and
modification time), are kept; the others are redone. ``--force`` redoes everything. A file that
fails is listed in the summary with its one-line error while the others go on; the exit status is
1 when any failed. A worker that dies costs its task a retry (Dask reschedules it); each file's
``attempts`` column counts the starts, written atomically by the task itself.

Without Dask the files run one at a time in this process (and ``batch`` says so).
"""

from __future__ import annotations

import argparse
import base64
import csv
import glob
import html
import io
import json
import math
import os
import shutil
import sys
import time
import uuid
import zipfile
from pathlib import Path

import numpy as np

from rlgdemod.api import check_sample_rate
from rlgdemod.cli import cluster as cli_cluster
from rlgdemod.cli.cluster import add_cluster_arguments, dask_client
from rlgdemod.cli import demod as cli_demod
from rlgdemod.cli.demod import run as demod_run
from rlgdemod.errors import InputError
from rlgdemod.io.npz import npy_header
from rlgdemod.io.readers import FORMAT_EXTENSIONS, RAW_EXTENSIONS
from rlgdemod.metrics.evaluation import evaluate_with_curves
from rlgdemod.metrics.gaps import gaps_of_times
from rlgdemod.metrics.kernels import STATIC_RATE_STD_DEG_PER_H, rate_spread_deg_per_h
from rlgdemod.result import DemodResult

#: Inputs a folder contributes (with --format, every file): every format demod reads, but for
#: ``.txt``, which beside a fleet's recordings is more often a note (name them, or a glob).
INPUT_EXTENSIONS = tuple(e for e in (*FORMAT_EXTENSIONS, *RAW_EXTENSIONS) if e != ".txt")

#: Samples of each output the metrics read at most (2^24: 70 min at 4 kHz), memory-mapped.
METRICS_MAX_SAMPLES = 1 << 24


_STATE = ".rlgdemod-batch"  # OUTDIR's folder of attempt counters

#: Options of ``demod`` that do not carry to a fleet (one file's pickoff, its own engine).
_NOT_COPIED = {"help", "input", "output", "pickoff", "workers", "scheduler", "segment_samples",
               "csv_columns", "save_settings"}  # a fleet writes NAME.npz, its settings inside


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("inputs", nargs="+", metavar="INPUT",
                   help="recordings: files, folders (their .npy .npz .csv .mat .h5 .hdf5 and raw "
                   ".i16 .u32... files) or globs (quoted, e.g. 'runs/**/*.npy')")
    p.add_argument("-o", "--output", required=True, metavar="OUTDIR",
                   help="where each NAME.npz, NAME.metrics.json and summary.csv/.html go")
    # demod's options, the same definitions (so that a new one applies here too)
    demod_parser = argparse.ArgumentParser(add_help=False)
    cli_demod.add_arguments(demod_parser)
    for action in demod_parser._actions:
        if action.dest not in _NOT_COPIED:
            p._add_action(action)
    add_cluster_arguments(p, "demodulate the files")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--resume", action="store_true",
                   help="keep the files already done in OUTDIR (the default when it exists)")
    g.add_argument("--force", action="store_true", help="redo every file")
    p.add_argument("--pulse-arcsec", type=float, default=0.466,
                   help="arcsec per pulse, for the metrics (default 0.466)")


# --------------------------------------------------------------------------------------------------
# inputs and jobs


def expand_inputs(inputs: list[str], outdir: Path, any_extension: bool) -> list[Path]:
    """Files, folders and globs as a list of paths in the order given (folders and globs sorted),
    each once; OUTDIR's own files are never inputs. A path that does not exist stays in the list:
    it fails as a file, with its error, like any other."""
    out, seen = [], set()
    out_root = outdir.resolve()

    def add(path: Path):
        r = path.resolve()
        if r in seen or out_root in r.parents:
            return
        seen.add(r)
        out.append(r)

    for text in inputs:
        path = Path(text)
        if path.is_dir():
            for f in sorted(path.iterdir()):
                if f.is_file() and not f.name.startswith(".") and \
                        (any_extension or f.suffix.lower() in INPUT_EXTENSIONS):
                    add(f)
        elif not path.exists() and glob.has_magic(text):
            for f in sorted(glob.glob(text, recursive=True)):
                if Path(f).is_file():
                    add(Path(f))
        else:
            add(path)
    if not out:
        raise InputError(f"no recordings in {' '.join(inputs)}")
    return out


def job_names(paths: list[Path]) -> list[str]:
    """One output name per input: its stem, or where stems collide, its path (from the inputs'
    common folder) with '__' for '/'."""
    stems = [p.stem for p in paths]
    clash = {s for s in stems if stems.count(s) > 1}
    if not clash:
        return stems
    root = Path(os.path.commonpath([str(p.parent) for p in paths]))
    return [str(p.relative_to(root)).replace(os.sep, "__") if p.stem in clash else p.stem
            for p in paths]


def _signature(path: Path) -> list | None:
    try:
        st = path.stat()
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns]


def _write_json_atomic(path: Path, data) -> None:
    """Whole or not at all for a killed process (a temporary name, renamed). Not fsynced: the
    output it vouches for is not either (a power cut could lose both), and a synchronous write
    to the disk cost each file 8 to 25 ms of waiting here."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    with open(tmp, "w") as fh:
        json.dump(data, fh, indent=1, default=str)
    os.replace(tmp, path)


def _bump_attempts(path: Path) -> int:
    """One more start of this file's task, counted in its own file (atomically replaced)."""
    try:
        n = int(path.read_text())
    except (OSError, ValueError):
        n = 0
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    tmp.write_text(str(n + 1))
    os.replace(tmp, path)
    return n + 1


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


# --------------------------------------------------------------------------------------------------
# one file (a task: runs on a worker)


def process_file(options: dict, job: dict) -> dict:
    """Demodulate ``job["input"]`` into ``job["output"]`` through demod's code path, with
    ``options`` (the batch's parsed demod options); then its metrics. Never raises for the file's
    own faults: the record says ``failed`` and the one-line error."""
    t0 = time.monotonic()
    attempts = _bump_attempts(Path(job["attempts"]))
    record = {"file": job["input"], "name": job["name"], "output": job["output"],
              "input_signature": job["signature"]}
    try:
        ns = argparse.Namespace(**options)
        ns.input, ns.output, ns.quiet, ns.pickoff = job["input"], job["output"], True, None
        ns.workers = ns.scheduler = None
        demod_run(ns)
        record.update(status="ok", error="", **file_metrics(job["output"], options["pulse_arcsec"]))
    except InputError as e:
        record.update(status="failed", error=_one_line(e))
    except (OSError, MemoryError) as e:
        record.update(status="failed", error=_one_line(f"{type(e).__name__}: {e}"))
    except Exception as e:  # a bug: still one line, and the fleet goes on
        record.update(status="failed", error=_one_line(f"internal error: {type(e).__name__}: {e}"))
    record["attempts"] = attempts
    record["seconds"] = time.monotonic() - t0
    if record["status"] != "ok":
        Path(job["output"]).unlink(missing_ok=True)  # never an output without its record
    _write_json_atomic(Path(job["record"]), record)
    return record


def _npz_member(path: Path, name: str) -> np.ndarray:
    """Array ``name`` of an uncompressed .npz (ResultWriter's), memory-mapped in place."""
    with zipfile.ZipFile(path) as zf:
        info = zf.getinfo(name + ".npy")
        if info.compress_type != zipfile.ZIP_STORED:
            return np.load(path)[name]
    with open(path, "rb") as fh:
        fh.seek(info.header_offset)
        local = fh.read(30)
        name_len = int.from_bytes(local[26:28], "little")
        extra_len = int.from_bytes(local[28:30], "little")
        fh.seek(info.header_offset + 30 + name_len + extra_len)
        header = npy_header(fh)
        if header is None:
            return np.load(path)[name]
        shape, fortran, dtype = header
        offset = fh.tell()
    if dtype.hasobject or math.prod(shape) == 0:
        return np.load(path)[name]
    return np.memmap(path, dtype=dtype, mode="r", offset=offset, shape=shape,
                     order="F" if fortran else "C")


def file_metrics(output, pulse_arcsec: float = 0.466) -> dict:
    """The summary's numbers for one demodulated file (``evaluate`` without truth, on its first
    METRICS_MAX_SAMPLES samples at most): per axis the dither frequency found, the residual
    dither, the zero-lag error against the aligned FIR, the samples the read-error guard rejected
    (the whole record), whether the record is static and then its Allan deviation at 1 s and ARW."""
    path = Path(output)
    with np.load(path, allow_pickle=False) as z:
        fs, delay = float(z["fs"]), int(z["delay"])
        method = str(z["method"])
        settings = json.loads(str(z["settings"])) if "settings" in z.files else []
    arr = {k: _npz_member(path, k) for k in ("zero_lag", "fir", "stripped", "gains", "counts")}
    n = arr["zero_lag"].shape[0]
    m = min(n, METRICS_MAX_SAMPLES)
    res = DemodResult(zero_lag=arr["zero_lag"][:m], fir=arr["fir"][:m],
                      stripped=arr["stripped"][:m], gains=arr["gains"][:m], fs=fs, delay=delay,
                      method=method, settings=settings)
    out = {"n_samples": n, "n_axes": res.n_gyros, "fs_hz": fs, "duration_s": n / fs,
           "method": method, "metrics_samples": m}
    with zipfile.ZipFile(path) as zf:
        has_rejected, has_times = ("rejected.npy" in zf.namelist(), "time_s.npy" in zf.namelist())
    rejected = _npz_member(path, "rejected") if has_rejected else None
    gaps = gaps_of_times(_npz_member(path, "time_s")[:m], fs) if has_times else None
    try:
        ev = evaluate_with_curves(res, counts=arr["counts"][:m], pulse_arcsec=pulse_arcsec,
                                  gaps=gaps)[0]
    except InputError as e:  # e.g. a record too short for the metrics: the output stands
        out["metrics_note"] = _one_line(e)
        ev = None
    for j in range(res.n_gyros):
        sfx = "" if j == 0 else f"_axis{j}"
        s = settings[j] if j < len(settings) and isinstance(settings[j], dict) else {}
        auto = s.get("autoconfig") or {}
        row = {"dither_hz": s.get("dither_hz"), "dither_hz_found": auto.get("dither_hz_found"),
               "dither_amplitude_pulses": auto.get("dither_amplitude_pulses"),
               "dither_hz_tracked": s.get("dither_hz_tracked")}
        if rejected is not None:  # the read-error guard's rejected samples (the whole record)
            r = rejected if rejected.ndim == 1 else rejected[:, j]
            row["rejected_samples"] = int(np.count_nonzero(r))
        if ev is not None:
            ax = ev["axes"][j]
            d, vf, al = ax.get("dither", {}), ax["vs_fir"], ax["allan"]
            row.update({
                "residual_dither_db": d.get("zero_lag_residual_dither_db"),
                "stripped_residual_dither_db": d.get("stripped_residual_dither_db"),
                "zero_lag_err_std_pulses": vf.get("zero_lag_err_std_pulses"),
                "zero_lag_err_max_abs_pulses": vf.get("zero_lag_err_max_abs_pulses")})
            col = (lambda a: a[:, j]) if res.n_gyros > 1 else (lambda a: a)
            rate_std, mean_rate = rate_spread_deg_per_h(col(res.fir), fs, delay, pulse_arcsec)
            static = None if rate_std is None else rate_std < STATIC_RATE_STD_DEG_PER_H
            row.update({"static": static, "mean_rate_deg_per_h": mean_rate,
                        "rate_std_1s_deg_per_h": rate_std})
            if static:
                taus = al["tau_s"]
                one = taus.index(1.0) if 1.0 in taus else None
                row.update({
                    "zero_lag_oadev_1s_deg_per_h":
                        None if one is None else al["zero_lag_oadev_deg_per_h"][one],
                    "zero_lag_arw_deg_per_sqrt_h": al.get("zero_lag_arw_deg_per_sqrt_h"),
                    "fir_arw_deg_per_sqrt_h": al.get("fir_arw_deg_per_sqrt_h")})
        out.update({k + sfx: v for k, v in row.items()})
    return out



# --------------------------------------------------------------------------------------------------
# the summary


_FIRST = ["name", "status", "error", "attempts", "file", "output", "n_samples", "n_axes", "fs_hz",
          "duration_s", "method", "seconds"]
_PLOTTED = ["dither_hz_found", "residual_dither_db", "zero_lag_err_std_pulses",
            "rate_std_1s_deg_per_h", "zero_lag_arw_deg_per_sqrt_h", "seconds"]


def summary_columns(records: list[dict]) -> list[str]:
    cols = list(_FIRST)
    for r in records:
        for k in r:
            if k not in cols and k != "input_signature":
                cols.append(k)
    return cols


def write_summary(outdir: Path, records: list[dict],
                  figures: tuple | None = None) -> tuple[Path, Path, str | None]:
    """summary.csv and summary.html, atomically; returns their paths and the HTML's note.
    ``figures``: :func:`draw_figures`'s, else drawn here."""
    cols = summary_columns(records)
    csv_path = outdir / "summary.csv"
    tmp = outdir / f".summary.csv.tmp-{os.getpid()}"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for r in records:
            w.writerow(["" if r.get(c) is None else r.get(c) for c in cols])
    os.replace(tmp, csv_path)
    html_path = outdir / "summary.html"
    page, note = _summary_html(records, cols, figures)
    tmp = outdir / f".summary.html.tmp-{os.getpid()}"
    tmp.write_text(page, encoding="utf-8")
    os.replace(tmp, html_path)
    return csv_path, html_path, note


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


_NO_MATPLOTLIB = ("matplotlib is not installed (pip install \"rlgdemod[plot]\"): the fleet's "
                  "distributions are not drawn, the table is complete")


def histogram_png(key: str, vals: list[float]) -> str:
    """Task: the summary's plot of one column (a histogram over the files), a base64 PNG."""
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    # a Figure of its own (no pyplot: no global state), fixed margins: a tight layout draws
    # every figure twice
    fig = Figure(figsize=(4.2, 2.8), dpi=90)
    fig.subplots_adjust(left=0.16, right=0.94, bottom=0.18, top=0.9)
    ax = fig.add_subplot()
    ax.hist(vals, bins=min(30, max(5, len(vals))))
    ax.xaxis.set_major_locator(MaxNLocator(4))  # a few values that fit side by side
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))  # files are counted
    ax.set_xlabel(key)
    ax.set_ylabel("files")
    ax.set_title(f"{key} ({len(vals)} files)", fontsize=9)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return base64.b64encode(buf.getvalue()).decode()


def draw_figures(records: list[dict], client=None) -> tuple[list[str], str | None]:
    """The summary's plots as ``<img>`` tags, and a note when they cannot be drawn. With a Dask
    ``client`` each plot is a task (they are the batch's last serial work: drawn side by side on
    the workers rather than one after another here); where the workers have no matplotlib, here."""
    ok = [r for r in records if r.get("status") == "ok"]
    data = []
    for key in _PLOTTED:
        vals = [float(r[key]) for r in ok if isinstance(r.get(key), (int, float))
                and not isinstance(r.get(key), bool) and math.isfinite(float(r[key]))]
        if vals:
            data.append((key, vals))
    pngs = None
    if client is not None and data:
        try:
            pngs = client.gather(client.map(histogram_png, *zip(*data), pure=False))
        except Exception:  # no matplotlib there, a worker lost: the files are done, draw here
            pngs = None
    if pngs is None:
        try:
            pngs = [histogram_png(key, vals) for key, vals in data]
        except ImportError:
            return [], _NO_MATPLOTLIB
    return [f'<img alt="{html.escape(key)}" src="data:image/png;base64,{png}">'
            for (key, _), png in zip(data, pngs)], None


def _summary_html(records: list[dict], cols: list[str],
                  figures: tuple | None = None) -> tuple[str, str | None]:
    imgs, note = draw_figures(records) if figures is None else figures
    n_ok = sum(r.get("status") == "ok" for r in records)
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    rows = []
    for r in records:
        cls = "" if r.get("status") == "ok" else ' class="failed"'
        rows.append(f"<tr{cls}>" + "".join(f"<td>{html.escape(_fmt(r.get(c)))}</td>" for c in cols)
                    + "</tr>")
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>rlgdemod batch</title>",
             "<style>body{font-family:sans-serif;font-size:13px}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 5px;white-space:nowrap}"
             "tr.failed td{background:#fdd}img{margin:4px}</style></head><body>",
             f"<h1>rlgdemod batch: {len(records)} files, {n_ok} ok, {len(records) - n_ok} failed"
             f"</h1>"]
    if note:
        parts.append(f"<p><b>Note:</b> {html.escape(note)}</p>")
    if imgs:
        parts.append("<h2>The fleet's distributions</h2><div>" + "".join(imgs) + "</div>")
    parts.append("<h2>One row per file</h2><table><tr>" + head + "</tr>" + "".join(rows)
                 + "</table></body></html>")
    return "\n".join(parts), note


# --------------------------------------------------------------------------------------------------
# the command


def _clean_scratch(outdir: Path) -> None:
    """What a killed writer leaves: ResultWriter's scratch folders and .partial files, our own
    temporary records. Only while no batch runs into OUTDIR (one at a time)."""
    for p in outdir.glob(".*.rlgdemod-tmp-*"):
        shutil.rmtree(p, ignore_errors=True)
    for p in list(outdir.glob("*.partial")) + list(outdir.glob(".*.tmp-*")) + \
            list((outdir / _STATE).glob(".*.tmp-*")):
        p.unlink(missing_ok=True)


def _done(record_path: Path, job: dict) -> dict | None:
    try:
        r = json.loads(record_path.read_text())
    except (OSError, ValueError):
        return None
    if r.get("status") == "ok" and Path(job["output"]).exists() and \
            r.get("input_signature") == job["signature"]:
        return r
    return None


class _FleetProgress:
    """Files and samples done, on stderr when it is a terminal."""

    def __init__(self, total_files: int, enabled: bool):
        self.total, self.enabled, self.t0 = total_files, enabled, time.monotonic()
        self.files = self.samples = 0

    def update(self, record: dict) -> None:
        self.files += 1
        self.samples += int(record.get("n_samples") or 0)
        if self.enabled:
            frac = self.files / max(self.total, 1)
            rate = self.samples / max(time.monotonic() - self.t0, 1e-9)
            sys.stderr.write(f"\r[{'#' * int(30 * frac):<30}] {self.files}/{self.total} files  "
                             f"{self.samples:,} samples  {rate / 1e6:.1f} M samples/s")
            sys.stderr.flush()

    def close(self) -> None:
        if self.enabled and self.files:
            sys.stderr.write("\n")


def run(args) -> int:
    outdir = Path(args.output)
    if outdir.exists() and not outdir.is_dir():
        raise InputError(f"{outdir}: exists and is not a folder (the batch's OUTDIR)")
    if args.fs is not None:
        check_sample_rate(args.fs)
    paths = expand_inputs(args.inputs, outdir, any_extension=args.format is not None)
    resume = not args.force
    outdir.mkdir(parents=True, exist_ok=True)
    (outdir / _STATE).mkdir(exist_ok=True)
    _clean_scratch(outdir)
    options = {k: v for k, v in vars(args).items() if k not in ("func", "inputs")}
    jobs, records, todo = [], {}, []
    figures = None  # the summary's plots, drawn by the cluster when there is one
    for path, name in zip(paths, job_names(paths)):
        job = {"input": str(path), "name": name, "output": str((outdir / f"{name}.npz").resolve()),
               "record": str((outdir / f"{name}.metrics.json").resolve()),
               "attempts": str((outdir / _STATE / f"{name}.attempts").resolve()),
               "signature": _signature(path)}
        jobs.append(job)
        kept = _done(Path(job["record"]), job) if resume else None
        if kept is not None:
            records[name] = {**kept, "status": "ok", "resumed": True}
        else:
            Path(job["attempts"]).unlink(missing_ok=True)
            todo.append(job)
    progress = _FleetProgress(len(todo), sys.stderr.isatty() and not args.quiet)
    if not args.quiet and len(todo) < len(jobs):
        print(f"rlgdemod batch: {len(jobs) - len(todo)} of {len(jobs)} files already done in "
              f"{outdir} (--force redoes them)", file=sys.stderr)
    if todo and not cli_cluster.have_dask():
        print("rlgdemod batch: dask is not installed (pip install \"rlgdemod[dask]\"): one file at "
              "a time in this process", file=sys.stderr)
        for job in todo:
            r = process_file(options, job)
            records[job["name"]] = r
            progress.update(r)
    elif todo:
        from distributed import as_completed

        with dask_client(args.workers, args.scheduler) as client:
            # one task group for the whole batch (Dask groups tasks by their key's leading
            # words, up to the first with a digit: the uuid), so that the scheduler queues the
            # files and hands them out as workers free up, whatever the files are called
            futures = {client.submit(process_file, options, job, pure=False, retries=1,
                                     key=f"rlgdemod-batch-{uuid.uuid4().hex}-{job['name']}"): job
                       for job in todo}
            for fut in as_completed(futures):
                job = futures[fut]
                try:
                    r = fut.result()
                except Exception as e:  # the task itself lost (e.g. its workers died too often)
                    r = {"file": job["input"], "name": job["name"], "status": "failed",
                         "error": _one_line(f"{type(e).__name__}: {e}"),
                         "attempts": _read_int(job["attempts"])}
                    Path(job["output"]).unlink(missing_ok=True)
                records[job["name"]] = r
                progress.update(r)
            figures = draw_figures([records[j["name"]] for j in jobs], client)
    progress.close()
    _clean_scratch(outdir)
    for job in todo:  # a task whose first start died: its count says so
        r = records[job["name"]]
        r["attempts"] = max(int(r.get("attempts") or 0), _read_int(job["attempts"]))
    ordered = [records[j["name"]] for j in jobs]
    csv_path, html_path, note = write_summary(outdir, ordered, figures)
    failed = [r for r in ordered if r.get("status") != "ok"]
    retried = [r for r in ordered if not r.get("resumed") and int(r.get("attempts") or 0) > 1]
    if not args.quiet:
        for r in failed:
            err = r["error"] if r["error"].startswith(str(r["file"])) else f"{r['file']}: {r['error']}"
            print(f"rlgdemod batch: failed: {err}", file=sys.stderr)
        for r in retried:
            print(f"rlgdemod batch: retried: {r['file']} ({r['attempts']} attempts)",
                  file=sys.stderr)
        if note:
            print(f"rlgdemod batch: {note}", file=sys.stderr)
        print(f"{outdir}: {len(ordered) - len(failed)} of {len(ordered)} files ok, "
              f"{len(failed)} failed, {len(retried)} retried, "
              f"{sum(1 for r in ordered if r.get('resumed'))} resumed; summary {csv_path.name}, "
              f"{html_path.name}")
    return 1 if failed else 0


def _read_int(path) -> int:
    try:
        return int(Path(path).read_text())
    except (OSError, ValueError):
        return 0
