"""rlgdemod.cli.args and the main parser: help that is true (each default the help states is the
one a run without the flag uses), -V."""

import re
import subprocess
import sys

import pytest

import rlgdemod
from conftest import dithered_record


def run(*args):
    r = subprocess.run([sys.executable, "-m", "rlgdemod.cli", *map(str, args)],
                       capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


# --------------------------------------------------------------------------------------------------
# help that is true: each default the help states is the one a run without the flag uses


def _demod_parser():
    from rlgdemod.cli.main import build_parser
    return build_parser()._subparsers._group_actions[0].choices["demod"]


def test_every_setting_flag_left_out_runs_with_the_default_its_help_states():
    from rlgdemod import settings as S
    from rlgdemod.cli.args import method_from_args, settings_from_args

    args = _demod_parser().parse_args(["in.npy", "-o", "o.npz"])
    assert settings_from_args(args) == {}  # a flag left out is not given
    assert method_from_args(args) == ("kalman-iq", None)
    flags = {a.dest: a for a in _demod_parser()._actions}
    assert "default kalman-iq" in flags["method"].help.replace("(default)", "default kalman-iq")
    counts, _ = dithered_record(seconds=1.5, dither_hz=379.0, seed=5)
    checked = set()
    for method in ("kalman-iq", "kalman-paper", "lms", "rls", "notch", "integer-period"):
        # the dither given, tuning off: every other setting at the value its help states
        run = rlgdemod.demodulate(counts, fs=4000.0, method=method, dither_hz=379.0, tune=False
                                  if method == "kalman-iq" else None).settings[0]
        for name in S.method_settings(method):
            s = S.SETTINGS[name]
            if not s.cli or name in ("dither_hz", "tune"):
                continue
            stated = s.default_text.split(" ")[0]
            if s.default is None:  # said in words: the smallest order, fs / dither_hz
                assert stated in ("the", "fs"), (name, s.default_text)
                continue
            if stated == "tuned":  # "tuned from the data (untuned: 1e-3...)": tune=False gives it
                stated = re.search(r"untuned: ([-+0-9.e]+)", s.default_text).group(1)
                assert float(stated) == s.default, (name, s.default_text)
            elif s.listed:  # "found by tuning ... (untuned, or no lines: none)": an empty list
                assert "untuned, or no lines: none" in s.default_text and s.default == ()
                assert run[name] == [], (method, name, run[name])
                checked.add(name)
                continue
            elif "/" in stated:  # 1/12
                num, den = stated.split("/")
                assert float(num) / float(den) == s.default, (name, s.default_text)
            else:
                assert stated == S.format_value(s.default), (name, s.default_text)
            got = run[name]
            assert got == s.default, (method, name, got, s.default)
            checked.add(name)
    assert checked >= {"fir_taps", "q3", "lms_mu", "rls_lambda", "notch_mu", "iq_q_tone", "iq_r",
                       "iq_vibration_hz", "iq_q_vibration"}
    # "found in the data": without --dither-hz the 379 Hz dither, not the paper's 343 Hz
    found = rlgdemod.demodulate(counts, fs=4000.0, method="kalman-paper").settings[0]
    assert found["dither_hz"] == pytest.approx(379.0, abs=0.5)
    assert found["fir_stop_hz"] == 310.0 and found["fir_taps"] >= 81
    low = rlgdemod.demodulate(dithered_record(seconds=1.5, dither_hz=250.0, seed=5)[0], fs=4000.0,
                              method="kalman-paper").settings[0]
    assert low["fir_stop_hz"] == pytest.approx(0.9 * low["dither_hz"])  # below 344 Hz: 0.9 f
    # "tuned from the data (untuned: ...)": tuning on by default, on a long enough record
    tuned = rlgdemod.demodulate(dithered_record(seconds=5.0, seed=5)[0], fs=4000.0).settings[0]
    assert "chosen" in tuned["tuning"] and S.SETTINGS["tune"].default is True


def test_the_other_flags_defaults_are_as_their_help_says():
    flags = {a.dest: a for a in _demod_parser()._actions}
    assert flags["time_unit"].default == "auto" and "default auto" in flags["time_unit"].help
    assert "default: from the extension" in flags["format"].help and flags["format"].default is None
    assert "default time,zero_lag" in flags["csv_columns"].help
    from rlgdemod.api import MAX_GAP_SAMPLES
    assert f"gaps of up to {MAX_GAP_SAMPLES} samples" in flags["time_column"].help
    assert "on for kalman-paper, off for the others" in flags["fir_combination"].help
    assert rlgdemod.Demodulator(fs=4000.0, method="kalman-paper", dither_hz=343.0).fir_combination
    assert not rlgdemod.Demodulator(fs=4000.0, method="lms", dither_hz=343.0).fir_combination


def test_version_flag():
    code, stdout, _ = run("-V")
    assert code == 0 and stdout.strip() == f"rlgdemod {rlgdemod.__version__}"


