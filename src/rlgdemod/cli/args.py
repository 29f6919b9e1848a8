"""What the sub-commands share: the parser class, the input and method arguments, the demodulator
settings as flags, and reading them back (:func:`settings_from_args`, :func:`fs_from_args`,
:func:`method_from_args`).
"""

from __future__ import annotations

import argparse

from rlgdemod.api import DEFAULT_METHOD, check_sample_rate
from rlgdemod.errors import InputError

__all__ = ["CommandParser", "add_setting_arguments", "add_input_arguments", "method_from_args",
           "fs_from_args", "settings_from_args", "SETTING_HELP"]

#: Settings that take a value on the command line, with their help text (units included).
SETTING_HELP = {
    "dither_hz": "dither frequency, Hz (centre of the reference band-pass); default 343",
    "fir_taps": "FIR low-pass length, odd; delay (taps-1)/2 samples; default 81",
    "fir_pass_hz": "FIR pass-band edge, Hz; default 30",
    "fir_stop_hz": "FIR stop-band edge, Hz; default 310",
    "bp_pass_width_hz": "band-pass pass band width (-3 dB), Hz; default 10",
    "bp_stop_width_hz": "band-pass distance between stop edges, Hz; default 60",
    "bp_pass_db": "band-pass loss at its pass edges, dB; default 3",
    "bp_stop_db": "band-pass attenuation at its stop edges, dB; default 60",
    "bp_order": "band-pass Butterworth order; default: the smallest meeting the spec",
    "q1": "Kalman: random-walk std of w1 per sample; default 3e-4",
    "q2": "Kalman: random-walk std of w2 per sample; default 3e-4",
    "q3": "Kalman: random-walk std of the angle's 2nd difference per sample, pulses; default 0.05",
    "r": "Kalman: measurement noise variance, pulses^2; default 0.1",
    "p_gain": "Kalman: initial variance of w1, w2; default 1",
    "p3": "Kalman: initial variance of theta_k, pulses^2; default 1e4",
    "p4": "Kalman: initial variance of theta_k-1, pulses^2; default 1e4",
    "lms_mu": "LMS: step size, 1/pulses^2; default 3e-6",
    "hp_hz": "LMS, RLS: corner of the high-pass on the increments, Hz; default 70",
    "rls_lambda": "RLS: forgetting factor, (0, 1]; default 0.95",
    "rls_p0": "RLS: initial covariance, 1/pulses^2; default 1e-2",
    "notch_bandwidth_hz": "notch: -3 dB width, Hz; default 20",
    "notch_mu": "notch: frequency-tracking step, [0, 1); default 0.01",
    "notch_track_hz": "notch: how far it may move from dither_hz, Hz; default 20",
    "period_samples": "integer-period: samples per dither period; default fs/dither_hz",
    "iq_body_order": "kalman-iq: body states (angle, rate, acceleration, jerk), 2 to 4; default 4",
    "iq_q_body": "kalman-iq: random-walk std of the highest body derivative; default: tuned",
    "iq_q_phasor": "kalman-iq: random-walk std of the dither phasor, pulses; default: tuned",
    "iq_q_envelope": "kalman-iq: random-walk std of the envelope rate, pulses/sample; default: tuned",
    "iq_q_tone": "kalman-iq: random-walk std of each harmonic or coupled tone, pulses; default 0.005",
    "iq_r": "kalman-iq: measurement noise variance, pulses^2; default 1/12 (quantisation)",
    "iq_max_harmonic": "kalman-iq: highest odd dither harmonic modelled (1: none); default 5",
    "iq_track_gain": "kalman-iq: dither-frequency tracking loop gain, 0 (off) to 1; default 0.05",
    "iq_track_block": "kalman-iq: samples between frequency updates; default 32",
    "iq_track_limit_hz": "kalman-iq: how far the tracker may move, Hz; default 20",
    "tune": "kalman-iq: 1 = pick iq_q_body, iq_q_envelope, iq_q_phasor from the record (default), 0 = off",
    "iq_agile": "kalman-iq: 1 = a full Kalman filter for a while after a shock (default), 0 = off",
    "iq_agile_sigma": "kalman-iq: innovations (summed over dither periods) that start agility, sigma; default 5",
}


class CommandParser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage too by default)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _setting_value(text: str):
    """'343' -> 343.0, '343,379,411' -> [343.0, 379.0, 411.0] (one value per axis); 'measure'."""
    if text.strip() == "measure":  # period_samples measured on the data
        return "measure"
    parts = [p.strip() for p in text.split(",")]
    vals = []
    for p in parts:
        try:
            vals.append(int(p) if p.lstrip("-").isdigit() else float(p))
        except ValueError:
            raise InputError(f"setting value {text!r} is not a number (or a comma list of numbers)")
    return vals[0] if len(vals) == 1 else vals


def add_setting_arguments(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("demodulator settings (a comma list gives each axis its own)")
    for name, help_text in SETTING_HELP.items():
        g.add_argument("--" + name.replace("_", "-"), dest="setting_" + name, metavar="V",
                       help=help_text)


def add_input_arguments(parser: argparse.ArgumentParser) -> None:
    """How to read a recording and which method: shared by ``demod`` and ``report``."""
    parser.add_argument("--fs", type=float, default=None, help="sample rate, Hz (default: from "
                        "the file (.npz fs, a CSV's '# fs=' comment), else 4000)")
    parser.add_argument("--format", choices=["npy", "npz", "csv", "int16", "int32", "int64"],
                        help="input format (default: from the extension)")
    parser.add_argument("--column", help="CSV column(s) by name or 0-based index, or the "
                        ".npy/.npz array's columns (axes) by index; a comma list for several axes "
                        "(default: a CSV's 'counts', or counts_0, counts_1... or counts_x..., else "
                        "its first column; an array's every column)")
    parser.add_argument("--counter-bits", type=int, default=None,
                        help="the counts wrap at this width: unwrap them (default for raw dumps "
                        "and .npy/.npz integers narrower than 64 bits: their samples' width)")
    parser.add_argument("--method", default=None, help="demodulation method: kalman-iq "
                        "(default), kalman-paper (the seed paper's, alias kalman), fir, "
                        "integer-period, lms, rls, notch")
    parser.add_argument("--zero-lag", choices=["default", "on", "off"], default="default",
                        help="strippers: on = inside the FIR combination, off = the stripper alone")


def method_from_args(args) -> tuple[str, bool | None]:
    """The method and its zero_lag choice, defaults filled in."""
    method = args.method if args.method is not None else DEFAULT_METHOD
    return method, {"default": None, "on": True, "off": False}[args.zero_lag]


def fs_from_args(args, src) -> float:
    """The sample rate: ``--fs``, else the file's, else 4000 Hz; checked (finite, > 0), and the
    file named when its own ``fs`` is the bad one."""
    if args.fs is not None:
        return check_sample_rate(args.fs)
    if src.fs is None:
        return 4000.0
    try:
        return check_sample_rate(src.fs)
    except InputError as e:
        raise InputError(f"{src.path}: {e} (the file's own fs; give the right one with --fs HZ)") \
            from None


def settings_from_args(args) -> dict:
    out = {}
    for name in SETTING_HELP:
        v = getattr(args, "setting_" + name, None)
        if v is not None:
            out[name] = _setting_value(v)
    return out
