"""The configuration of a demodulator as C source for firmware: ``const`` tables per gyro axis.

The desktop designs (scipy, the Riccati solution, the data's dither frequency and tuning), the
target runs: :func:`export_c` configures a :class:`~rlgdemod.Demodulator` exactly as ``demod`` does
(from settings, or from a recording's start) and writes, per axis, the ``rlgd_demod_config`` of the
chosen method (C core, ``csrc/rlgd_demod.h``), its FIR taps, band-pass sections and kalman-iq gain,
tones and agility, the read-error guard in front of it (``csrc/rlgd_guard.h``: its threshold, the
step detector of a tuned kalman-iq, the kalman-iq predictor beside any other method), with the
sample rate and dither frequency, and the core build it was made for. The C side then needs no
design code at all::

    #include "gyros.h"                 /* written by rlgdemod export-c --name gyros */
    static rlgd_demod demod[GYROS_NUM_AXES];
    static rlgd_guard guard[GYROS_NUM_AXES];
    rlgd_status st = gyros_init_axis(&demod[0], 0);
    if (st == RLGD_OK) st = gyros_init_guard(&guard[0], 0);
    /* in the ISR: rlgd_guard_demod_step(&guard[0], &demod[0], count, 0, 0, &out) */

Three files: ``<name>.h`` (declarations, the capacities the tables need, an ``init`` helper),
``<name>.c`` (the tables) and ``<name>_capacity.h`` (the smallest capacity macros that hold them:
compile the core and the tables with ``-DRLGD_CONFIG_HEADER='"<name>_capacity.h"'`` for the least
memory, or with the defaults, which are larger). Numbers are written with 17 significant digits
(``repr``), so a conforming compiler reads back the exact doubles Python computed with.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import ctypes

from rlgdemod import __version__
from rlgdemod.api import Demodulator
from rlgdemod.core.binding import (ABI_VERSION, C_METHODS, demod_config, iq_config,
                                   iq_demod_config)
from rlgdemod.errors import InputError
from rlgdemod.methods.registry import demod_settings

#: ``rlgd_method`` codes (csrc/rlgd_demod.h); kalman-paper is the C core's KALMAN.
C_METHOD_CODES = {**C_METHODS, "kalman-paper": C_METHODS["kalman"]}
_C_METHOD_NAMES = {0: "RLGD_METHOD_FIR", 1: "RLGD_METHOD_INTEGER_PERIOD", 2: "RLGD_METHOD_KALMAN",
                   3: "RLGD_METHOD_LMS", 4: "RLGD_METHOD_RLS", 5: "RLGD_METHOD_NOTCH",
                   6: "RLGD_METHOD_KALMAN_IQ"}
#: The part of rlgd_demod_config each method reads (the others are left zero in the tables).
_PARTS = ("kalman", "lms", "rls", "notch", "moving_average", "iqkf")
_OWN_PART = {0: None, 1: "moving_average", 2: "kalman", 3: "lms", 4: "rls", 5: "notch", 6: "iqkf"}
_KALMAN_KEYS = ("q1", "q2", "q3", "r", "p_gain", "p3", "p4")


@dataclass
class CExport:
    """The generated files: ``header`` (<name>.h), ``source`` (<name>.c), ``capacity``
    (<name>_capacity.h), their ``name``, and per axis the numbers written (``axes``)."""

    name: str
    header: str
    source: str
    capacity: str
    axes: list

    def write(self, out_dir) -> list[Path]:
        """Write the three files into ``out_dir`` (created); return their paths."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = [out / f"{self.name}.h", out / f"{self.name}.c", out / f"{self.name}_capacity.h"]
        for path, text in zip(paths, (self.header, self.source, self.capacity)):
            path.write_text(text)
        return paths


def _num(x: float) -> str:
    x = float(x)
    if not np.isfinite(x):
        raise InputError(f"export-c: a non-finite number ({x!r}) in the configuration")
    s = repr(x)
    return s if ("." in s or "e" in s or "inf" in s) else s + ".0"


def _axis_config(method: str, ax, yardstick: bool) -> dict:
    """The C configuration of one axis of a built Demodulator: the ``rlgd_demod_config`` (the
    binding's own mirror, filled as the binding fills it for the package), taps, sections and the
    dither frequency."""
    ctx, core = ax.ctx, ax.core
    code = C_METHOD_CODES[method]
    s = ctx.settings
    if code == C_METHODS["kalman-iq"]:
        cfg = iq_demod_config(core.design, ctx.fs, s["iq_track_limit_hz"], yardstick)
    else:
        d = demod_settings(ctx)
        d.update(fs_hz=float(ctx.fs), yardstick=yardstick, pickoff=False)
        if code == C_METHODS["integer-period"]:
            d["period_samples"] = float(s["period_samples_used"])
        name = "kalman" if method == "kalman-paper" else method
        cfg = demod_config(name, d)
    needs_fir = bool(yardstick) or code == C_METHODS["fir"] or (
        code in (C_METHODS["kalman"], C_METHODS["lms"], C_METHODS["rls"], C_METHODS["notch"])
        and (ctx.fir_combination or code == C_METHODS["notch"]))
    needs_sos = code in (C_METHODS["kalman"], C_METHODS["lms"], C_METHODS["rls"])
    taps = np.asarray(ax.design.fir_taps, dtype=np.float64) if needs_fir else None
    sos = np.asarray(ax.design.bandpass_sos, dtype=np.float64) if needs_sos else None
    period = cfg.moving_average.period_s * cfg.fs_hz if code == C_METHODS["integer-period"] else 0.0
    if code == C_METHODS["integer-period"] and period == 0.0:
        period = cfg.fs_hz / cfg.dither_hz
    agility = getattr(core.design, "agility", None) if code == C_METHODS["kalman-iq"] else None
    guard = getattr(getattr(core, "_p", None), "guard", None)
    return {"config": cfg, "taps": taps, "sos": sos, "dither_hz": float(s["dither_hz"]),
            "period": period, "num_tones": int(cfg.iqkf.num_tones), "agility": agility,
            "guard": guard}


#: The agility's scalars in the exported ``<name>_agility`` struct, in its order (the setters'
#: arguments: rlgd_iqkf_set_agility, _onset, _hold, _dither, _refit): (field, C type).
_AGILITY_SCALARS = (("r", "double"), ("sigma", "double"), ("tol", "double"),
                    ("max_len", "int"), ("holdoff", "int"), ("max_triggers", "int"),
                    ("twin_sigma", "double"), ("window", "int"), ("spike_sigma", "double"),
                    ("onset_sigma", "double"), ("provisional_sigma", "double"),
                    ("hold_sigma", "double"), ("episode_len", "int"), ("refit_ratio", "double"),
                    ("refit_after", "int"), ("quiet_spike_sigma", "double"))


def _double_table(ref: str, values, comment: str) -> str:
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    return (f"/* {comment} */\nstatic const double {ref}[{v.size}] = {{\n"
            + _wrap([_num(x) for x in v]) + "};\n")


def _agility_tables(name: str, i: int, ag: dict) -> tuple[list[str], str]:
    """The const tables of axis ``i``'s agility (the covariance and the noise variances) and its
    ``<name>_agility`` initializer's name, as the binding hands them to the core
    (``IQPipeline``): the same numbers, so the firmware's episodes are the package's."""
    n = int(np.asarray(ag["q"]).size)
    arrays = {"p_quiet": ag["p_quiet"], "q": ag["q"], "inflate": ag["inflate"],
              "manoeuvre": ag["manoeuvre"], "q_episode": ag["q_episode"]}
    tables = [_double_table(f"{name}_axis{i}_{key}", v, f"axis {i}: the agility's {key}")
              for key, v in arrays.items()]
    scalars = [f".{k} = {_num(ag[k]) if t == 'double' else int(ag[k])}"
               for k, t in _AGILITY_SCALARS]
    ref = f"{name}_axis{i}_agility"
    fields = ([f".num_states = {n}"] + [f".{k} = {name}_axis{i}_{k}" for k in arrays]
              + scalars)
    tables.append(f"/* axis {i}: kalman-iq's agility (shocks: docs/zero_latency_estimator.md "
                  f"5.2) */\nstatic const {name}_agility {ref} = {{\n" + _wrap(fields) + "};\n")
    return tables, "&" + ref


def _guard_tables(name: str, i: int, guard) -> tuple[list[str], str]:
    """The const tables of axis ``i``'s read-error guard (its ``rlgd_guard_config``, the kalman-iq
    predictor of its own where the method has no dither-aware prediction, the step detector's
    signature and nuisance) and its ``<name>_guard`` initializer's name: what the binding hands the
    core (``Guard``), so that the firmware holds, releases and follows what the package does."""
    pre = f"{name}_axis{i}_guard"
    tables = [f"/* axis {i}: the read-error guard (csrc/rlgd_guard.h) */\n"
              f"static const rlgd_guard_config {pre}_config = {_c_block(guard.config)};\n"]
    fields = [f".config = &{pre}_config"]
    if guard.predictor is not None:
        gain = np.asarray(guard.predictor.gain, dtype=np.float64)
        tables.append(f"/* axis {i}: the guard's kalman-iq predictor (the untuned design) */\n"
                      f"static const rlgd_iqkf_config {pre}_predictor = "
                      f"{_c_block(iq_config(guard.predictor))};\n")
        tables.append(_double_table(f"{pre}_gain", gain, f"axis {i}: its steady-state gain"))
        fields += [f".predictor = &{pre}_predictor", f".num_predictor_gains = {gain.size}",
                   f".predictor_gain = {pre}_gain"]
    if guard.step is not None:
        sig, mark, nuisance = guard.step
        tables.append(_double_table(f"{pre}_step", sig, f"axis {i}: the step detector's "
                                    f"signature (slips below the threshold)"))
        fields += [f".step_window = {len(sig)}", f".step_signature = {pre}_step",
                   f".step_mark = {int(mark)}"]
        if nuisance is not None:
            tables.append(_double_table(f"{pre}_nuisance", nuisance, f"axis {i}: the step "
                                        f"detector's nuisance, {nuisance.shape[0]} row(s)"))
            fields += [f".num_step_nuisance = {nuisance.shape[0]}",
                       f".step_nuisance = {pre}_nuisance"]
    tables.append(f"static const {name}_guard {pre} = {{\n" + _wrap(fields) + "};\n")
    return tables, "&" + pre


def _c_block(value) -> str:
    """:func:`_c_struct` of a structure, its fields wrapped one line after another."""
    return "{\n" + _wrap(_split_fields(_c_struct(value)[1:-1])) + "}"


def _c_struct(value) -> str:
    """A C99 designated initializer of a ctypes mirror (every field, nested)."""
    if isinstance(value, ctypes.Structure):
        parts = []
        for fname, ftype in value._fields_:
            v = getattr(value, fname)
            parts.append(f".{fname.rstrip('_')} = {_c_struct(v)}")
        return "{" + ", ".join(parts) + "}"
    if isinstance(value, ctypes.Array):
        vals = list(value)
        while vals and vals[-1] == 0:  # trailing zeros: C fills them
            vals.pop()
        return "{" + ", ".join(_c_struct(v) for v in vals) + "}" if vals else "{0}"
    if isinstance(value, float):
        return _num(value)
    return str(int(value))


def _split_fields(body: str) -> list[str]:
    """The top-level ``.field = value`` items of an initializer body."""
    out, depth, cur = [], 0, ""
    for ch in body:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def _wrap(items: list[str], indent: str = "    ", width: int = 100) -> str:
    lines, cur = [], indent
    for i, it in enumerate(items):
        piece = it + ("," if i < len(items) - 1 else "")
        if len(cur) + len(piece) + 1 > width and cur.strip():
            lines.append(cur.rstrip())
            cur = indent
        cur += piece + " "
    lines.append(cur.rstrip())
    return "\n".join(lines)


def export_c_from_demodulator(dm: Demodulator, name: str = "gyros",
                              yardstick: bool = False) -> CExport:
    """The C tables of a configured :class:`~rlgdemod.Demodulator` (every axis built).

    ``yardstick`` also computes the FIR output where the method does not need it (off: only what
    the method needs, the firmware's choice).
    """
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name or ""):
        raise InputError(f"export-c: the name must be a C identifier, got {name!r}")
    if dm.pickoff:
        raise InputError("export-c: a pickoff reference is not exported (the firmware would pass "
                         "its own pickoff to rlgd_demod_step); export without --pickoff")
    if dm._channels is None or any(a.core is None for a in dm._channels):
        raise InputError("export-c: the demodulator is not configured yet (give dither_hz and "
                         "n_axes, or a recording to configure it from)")
    method = dm.method
    if method not in C_METHOD_CODES:
        raise InputError(f"export-c: method {method!r} has no C configuration; those that do: "
                         f"{', '.join(C_METHOD_CODES)}")
    axes = [_axis_config(method, ax, yardstick) for ax in dm._channels]
    fs = float(dm.fs)
    up = name.upper()
    need_taps = max([7] + [a["taps"].size for a in axes if a["taps"] is not None])
    need_sos = max([1] + [a["sos"].shape[0] for a in axes if a["sos"] is not None])
    need_period = max([2] + [int(np.floor(a["period"])) + 1 for a in axes if a["period"]])
    # every kalman-iq model the target runs: the method's, and the guard's own predictor beside
    # another method: (body order, tones, of them the body's)
    models = [(int(c.body_order), int(c.num_tones), int(c.num_body_tones)) for c in
              [a["config"].iqkf for a in axes if method == "kalman-iq"]
              + [iq_config(a["guard"].predictor) for a in axes
                 if a["guard"] is not None and a["guard"].predictor is not None]]
    need_tones = max([0] + [a["num_tones"] for a in axes] + [t for _, t, _ in models])
    # kalman-iq's step runs these designs' shapes unrolled (RLGD_IQ_SHAPES, csrc/rlgd_iqkf.c): the
    # exported ones only, for the least code (any other design runs on run-time sizes, slower)
    shapes = sorted({(t, b) for order, t, b in models if order == 4 and t <= 4})
    shapes_line = ("" if not shapes else
                   "/* kalman-iq's step unrolled for these designs only (tones, of them the body's) */\n"
                   "#define RLGD_IQ_SHAPES(DO) " + " ".join(f"DO({t}, {b})" for t, b in shapes)
                   + "\n")

    tables, entries = [], []
    for i, a in enumerate(axes):
        body = _c_struct(a["config"])[1:-1].split(", ", 1)[1]  # all but .method
        own = _OWN_PART[a["config"].method]
        fields = [f".method = {_C_METHOD_NAMES[a['config'].method]}"] + [
            f for f in _split_fields(body)
            if f.split(" =")[0].lstrip(".") not in _PARTS or f.startswith(f".{own} ")]
        taps_ref, ntaps, sos_ref, nsos = "0", 0, "0", 0
        if a["taps"] is not None:
            taps_ref, ntaps = f"{name}_axis{i}_taps", a["taps"].size
            tables.append(f"/* axis {i}: FIR low-pass, {ntaps} taps (h_0 .. h_N-1) */\n"
                          f"static const double {taps_ref}[{ntaps}] = {{\n"
                          + _wrap([_num(v) for v in a["taps"]]) + "};\n")
        if a["sos"] is not None:
            sos_ref, nsos = f"&{name}_axis{i}_sos[0][0]", a["sos"].shape[0]
            rows = ["{" + ", ".join(_num(v) for v in row) + "}" for row in a["sos"]]
            tables.append(f"/* axis {i}: band-pass, {nsos} second-order sections "
                          f"(b0 b1 b2 a0 a1 a2) */\n"
                          f"static const double {name}_axis{i}_sos[{nsos}][6] = {{\n"
                          + ",\n".join("    " + r for r in rows) + "};\n")
        agility_ref, guard_ref = "0", "0"
        if a["agility"] is not None:
            more, agility_ref = _agility_tables(name, i, a["agility"])
            tables.extend(more)
        if a["guard"] is not None:
            more, guard_ref = _guard_tables(name, i, a["guard"])
            tables.extend(more)
        cfg_text = ",\n            ".join(fields)
        entries.append(f"    {{ /* axis {i} */\n        {_num(fs)}, {_num(a['dither_hz'])},\n"
                       f"        {{{cfg_text}}},\n"
                       f"        {ntaps}, {taps_ref}, {nsos}, {sos_ref}, {agility_ref}, "
                       f"{guard_ref}\n    }}")

    guard = f"{up}_H"
    agility_struct = "\n".join(f"    {t} {k};" for k, t in _AGILITY_SCALARS)
    header = f"""/* {name}.h: rlgdemod's configuration of {len(axes)} gyro axis/axes for the C core, method
 * {method!r} at {fs:g} Hz. Written by `rlgdemod export-c`: do not edit, export again.
 *
 * Usage (the tables in {name}.c, the core from csrc/):
 *     static rlgd_demod demod[{up}_NUM_AXES];
 *     static rlgd_guard guard[{up}_NUM_AXES];
 *     if ({name}_init_axis(&demod[0], 0) != RLGD_OK) ...   at start-up
 *     if ({name}_init_guard(&guard[0], 0) != RLGD_OK) ...
 *     rlgd_guard_demod_step(&guard[0], &demod[0], count, 0, 0, &out);   in the sample interrupt
 * (or rlgd_demod_step(&demod[0], count, 0, &out) without the read-error guard: what the package
 * gives with guard=False)
 */
#ifndef {guard}
#define {guard}

#include "rlgdemod.h"

#ifdef __cplusplus
extern "C" {{
#endif

#define {up}_NUM_AXES {len(axes)}
#define {up}_FS_HZ {_num(fs)}
#define {up}_METHOD "{method}"

/* The core build the tables were made for: its ABI, and the smallest capacities that hold them
 * ({name}_capacity.h sets exactly these). */
#define {up}_RLGD_VERSION {_rlgd_version()}
#define {up}_RLGD_ABI_VERSION {ABI_VERSION}
#define {up}_NEEDS_FIR_TAPS {need_taps}
#define {up}_NEEDS_SOS_SECTIONS {need_sos}
#define {up}_NEEDS_MA_PERIOD {need_period}
#define {up}_NEEDS_IQ_TONES {need_tones}
#if RLGD_ABI_VERSION != {up}_RLGD_ABI_VERSION
#error "{name}.h was exported for another version of the rlgdemod C core: export it again"
#endif

/* kalman-iq's agility (rlgd_iqkf_set_agility and the setters after it, csrc/rlgd_iqkf.h): the
 * running covariance's start, noise and thresholds, as the package runs them. */
typedef struct {{
    int num_states;
    const double *p_quiet, *q, *inflate, *manoeuvre, *q_episode;
{agility_struct}
}} {name}_agility;

/* The read-error guard (rlgd_guard_init or rlgd_guard_init_predictor, then rlgd_guard_set_step
 * and _set_step_nuisance, csrc/rlgd_guard.h), as the package runs it in front of the method. */
typedef struct {{
    const rlgd_guard_config *config;
    const rlgd_iqkf_config *predictor; /* its own kalman-iq predictor (0: kalman-iq's own state) */
    int num_predictor_gains;
    const double *predictor_gain;
    int step_window;                   /* the step detector's window, samples (0: off) */
    const double *step_signature;
    int step_mark;
    int num_step_nuisance;
    const double *step_nuisance;       /* num_step_nuisance rows of step_window */
}} {name}_guard;

typedef struct {{
    double fs_hz;              /* sample rate, Hz */
    double dither_hz;          /* the axis's dither frequency, Hz */
    rlgd_demod_config config;  /* the method and its settings */
    int num_taps;              /* FIR low-pass (0: the method needs none) */
    const double *taps;
    int num_sections;          /* band-pass reference (0: none) */
    const double *sos;
    const {name}_agility *agility; /* kalman-iq's agility (0: none) */
    const {name}_guard *guard;     /* the read-error guard (0: none) */
}} {name}_axis;

extern const {name}_axis {name}_axes[{up}_NUM_AXES];

/* rlgd_demod_init of axis `axis` from the tables, then kalman-iq's agility where it has one. */
static inline rlgd_status {name}_init_axis(rlgd_demod *demod, int axis)
{{
    const {name}_axis *a;
    const {name}_agility *g;
    rlgd_iqkf *kf;
    rlgd_status st;
    if (axis < 0 || axis >= {up}_NUM_AXES) return RLGD_ERR_RANGE;
    a = &{name}_axes[axis];
    st = rlgd_demod_init(demod, &a->config, a->taps, a->num_taps, a->sos, a->num_sections);
    if (st != RLGD_OK || a->agility == 0) return st;
    g = a->agility;
    kf = &demod->part.iqkf;
    st = rlgd_iqkf_set_agility(kf, 1, g->p_quiet, g->num_states * g->num_states, g->q, g->inflate,
                               g->manoeuvre, g->num_states, g->r, g->sigma, g->tol, g->max_len,
                               g->holdoff, g->max_triggers, g->twin_sigma, g->window,
                               g->spike_sigma);
    if (st == RLGD_OK) st = rlgd_iqkf_set_agility_onset(kf, g->onset_sigma, g->provisional_sigma);
    if (st == RLGD_OK) st = rlgd_iqkf_set_agility_hold(kf, g->hold_sigma);
    if (st == RLGD_OK)
        st = rlgd_iqkf_set_agility_dither(kf, g->q_episode, g->num_states, g->episode_len);
    if (st == RLGD_OK) st = rlgd_iqkf_set_agility_refit(kf, g->refit_ratio, g->refit_after);
    if (st == RLGD_OK) st = rlgd_iqkf_set_agility_quiet_spike(kf, g->quiet_spike_sigma);
    return st;
}}

/* The read-error guard of axis `axis` from the tables (RLGD_ERR_RANGE where it has none). */
static inline rlgd_status {name}_init_guard(rlgd_guard *guard, int axis)
{{
    const {name}_guard *t;
    rlgd_status st;
    if (axis < 0 || axis >= {up}_NUM_AXES || {name}_axes[axis].guard == 0) return RLGD_ERR_RANGE;
    t = {name}_axes[axis].guard;
    st = t->predictor ? rlgd_guard_init_predictor(guard, t->config, t->predictor,
                                                  t->predictor_gain, t->num_predictor_gains)
                      : rlgd_guard_init(guard, t->config);
    if (st == RLGD_OK && t->step_window)
        st = rlgd_guard_set_step(guard, t->step_signature, t->step_window, t->step_mark);
    if (st == RLGD_OK && t->num_step_nuisance)
        st = rlgd_guard_set_step_nuisance(guard, t->step_nuisance, t->num_step_nuisance);
    return st;
}}

#ifdef __cplusplus
}}
#endif

#endif /* {guard} */
"""
    source = (f"/* {name}.c: the tables of {name}.h. Written by `rlgdemod export-c`: do not edit. */\n"
              f'#include "{name}.h"\n\n'
              f"/* The capacities this build was compiled with hold the tables (a compile error "
              f"otherwise). */\n"
              f"typedef char {name}_capacities_hold_the_tables[\n"
              f"    (RLGD_FIR_MAX_TAPS >= {up}_NEEDS_FIR_TAPS && RLGD_SOS_MAX_SECTIONS >= "
              f"{up}_NEEDS_SOS_SECTIONS &&\n"
              f"     RLGD_MA_MAX_PERIOD >= {up}_NEEDS_MA_PERIOD && RLGD_IQ_MAX_TONES >= "
              f"{up}_NEEDS_IQ_TONES) ? 1 : -1];\n\n"
              + "\n".join(tables)
              + f"\nconst {name}_axis {name}_axes[{up}_NUM_AXES] = {{\n"
              + ",\n".join(entries) + "\n};\n")
    capacity = (f"/* {name}_capacity.h: the smallest capacities of the rlgdemod C core that hold "
                f"{name}.c's tables.\n * Compile the core and {name}.c with "
                f"-DRLGD_CONFIG_HEADER='\"{name}_capacity.h\"'. Written by `rlgdemod export-c`. */\n"
                f"#ifndef {up}_CAPACITY_H\n#define {up}_CAPACITY_H\n"
                f"#define RLGD_FIR_MAX_TAPS {need_taps}\n#define RLGD_SOS_MAX_SECTIONS {need_sos}\n"
                f"#define RLGD_MA_MAX_PERIOD {need_period}\n#define RLGD_IQ_MAX_TONES {need_tones}\n"
                + shapes_line + "#endif\n")
    return CExport(name=name, header=header, source=source, capacity=capacity, axes=axes)


def _rlgd_version() -> int:
    major, minor, patch = (int(v) for v in __version__.split(".")[:3])
    return major * 10000 + minor * 100 + patch


def export_c(fs: float = 4000.0, method: str = "kalman-iq", *, counts=None, n_axes=None,
             name: str = "gyros", yardstick: bool = False, zero_lag=None, **settings) -> CExport:
    """Configure a demodulator as ``demod`` would and return its C tables.

    Parameters
    ----------
    fs : float
        Sample rate, Hz.
    method : str
        A method with a C configuration (every one of the package's).
    counts : ndarray, optional
        A recording (samples x axes, counts as ``demod`` reads them): the demodulator is configured
        from it (the dither frequency found, kalman-iq tuned) as ``demod`` configures from a record.
        Without it, ``dither_hz`` (and ``n_axes``) must be given.
    name : str
        The C identifier the files and symbols are named by.
    yardstick : bool
        Also compute the FIR output where the method does not need it.
    **settings
        Any setting ``demod`` takes (per axis as a list).

    Examples
    --------
    >>> ex = export_c(4000.0, "kalman-iq", n_axes=1, dither_hz=343.0, tune=False)
    >>> "RLGD_METHOD_KALMAN_IQ" in ex.source and "GYROS_NUM_AXES 1" in ex.header
    True
    """
    dm = Demodulator(fs=fs, method=method, n_gyros=n_axes, fir_combination=zero_lag,
                     whole_record=counts is not None, **settings)
    if counts is not None:
        dm.configure(np.asarray(counts))
    elif n_axes is None:
        raise InputError("export-c: without a recording, give n_axes (and dither_hz)")
    return export_c_from_demodulator(dm, name=name, yardstick=yardstick)
