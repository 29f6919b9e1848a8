"""The settings registry (rlgdemod.settings) against everything that states a setting: the C core's
defaults, its config structs, the Python defaults, the command line's flags and help, the docs."""

import dataclasses
import importlib
import math
import re
from pathlib import Path

import pytest

from rlgdemod import settings as S
from rlgdemod.core import binding
from rlgdemod.design.filters import DEFAULT_FILTER_SETTINGS
from rlgdemod.methods import kalman_iq, reference, registry

ROOT = Path(__file__).resolve().parents[1]
CSRC = ROOT / "csrc"

#: The C core's default constants and where each struct's default lives in them.
C_DEFAULTS = {
    "rlgd_kalman_config": [("rlgd_kalman_default_config", binding.KalmanConfig, None),
                           ("rlgd_demod_default_config", binding.DemodConfig, "kalman")],
    "rlgd_lms_config": [("rlgd_lms_default_config", binding.LmsConfig, None)],
    "rlgd_rls_config": [("rlgd_rls_default_config", binding.RlsConfig, None)],
    "rlgd_notch_config": [("rlgd_notch_default_config", binding.NotchConfig, None)],
    # rlgd_demod_config's own settings structs (in Hz and seconds, fs given once)
    "rlgd_demod_lms_settings": [("rlgd_demod_default_config", binding.DemodConfig, "lms")],
    "rlgd_demod_rls_settings": [("rlgd_demod_default_config", binding.DemodConfig, "rls")],
    "rlgd_demod_notch_settings": [("rlgd_demod_default_config", binding.DemodConfig, "notch")],
    "rlgd_demod_moving_average_settings": [("rlgd_demod_default_config", binding.DemodConfig,
                                            "moving_average")],
}


def _c_structs() -> dict:
    """``{struct name: [member, ...]}`` of every ``typedef struct {...} name;`` in csrc/*.h."""
    out = {}
    for h in CSRC.glob("*.h"):
        text = re.sub(r"/\*.*?\*/", "", h.read_text(), flags=re.S)
        for body, name in re.findall(r"typedef struct\s*\{(.*?)\}\s*(\w+)\s*;", text, flags=re.S):
            members = re.findall(r"(\w+)\s*(?:\[[^\]]*\])*\s*;", body)
            out[name] = members
    return out


def _c_member(cfg, member: str):
    return getattr(cfg, "lambda_" if member == "lambda" else member)


def test_every_c_field_the_registry_names_is_a_member_of_that_c_struct():
    structs = _c_structs()
    assert "rlgd_lms_config" in structs and "rlgd_iqkf_config" in structs  # the parse found them
    named = [f for s in S.SETTINGS.values() for f in s.c_fields]
    assert len(named) > 20
    for field in named:
        struct, member = field.split(".")
        assert member in structs[struct], f"{field}: no such member in csrc ({structs[struct]})"


@pytest.mark.parametrize("precision", ["double", "float"])
def test_the_c_default_configs_hold_the_registry_defaults(precision):
    """Every rlgd_*_default_config constant (and rlgd_demod_default_config's parts) against the
    registry's defaults at the C defaults' reference conditions, member by member: each member is
    a setting's (or fs's), none is left out."""
    lib = binding.library(precision)
    by_field = {f: s for s in S.SETTINGS.values() for f in s.c_fields}
    checked = 0
    for struct, places in C_DEFAULTS.items():
        for symbol, cls, part in places:
            cfg = cls.in_dll(lib, symbol)
            cfg = getattr(cfg, part) if part else cfg
            for member, _ in cfg._fields_:
                member = member.rstrip("_")
                field = f"{struct}.{member}"
                c_value = _c_member(cfg, member)
                if field == "rlgd_notch_config.fs_hz":  # the sample rate, not a setting
                    assert c_value == S.C_REFERENCE["fs"]
                    continue
                assert field in by_field, f"{symbol}: {field} is no setting's C field"
                want = by_field[field].c_value(field=field)
                assert math.isclose(c_value, want, rel_tol=1e-15), (symbol, field, c_value, want)
                checked += 1
    # and rlgd_demod_config's own fs_hz and dither_hz
    demod = binding.DemodConfig.in_dll(lib, "rlgd_demod_default_config")
    assert demod.fs_hz == S.C_REFERENCE["fs"]
    assert demod.dither_hz == S.SETTINGS["dither_hz"].c_value(field="rlgd_demod_config.dither_hz")
    assert checked == 2 * 7 + 2 * 2 + 2 * 3 + (4 + 3) + 1  # kalman, lms, rls, notch, period


def test_the_c_sources_comments_state_the_registry_defaults():
    """The C comments that state a default in words (the high-pass corner) say the registry's."""
    hp = S.SETTINGS["hp_hz"].default
    stated = []
    for f in list(CSRC.glob("*.h")) + list(CSRC.glob("*.c")):
        stated += [(f.name, float(x)) for x in re.findall(r"exp\(-2 pi (\d+(?:\.\d+)?) Hz", f.read_text())]
    assert len(stated) >= 3
    assert all(v == hp for _, v in stated), stated


def test_the_python_defaults_are_the_registry_defaults():
    assert DEFAULT_FILTER_SETTINGS == S.defaults(S.FilterSettings)
    assert reference.DEFAULT_KALMAN == S.defaults(S.KalmanSettings)
    assert kalman_iq.DEFAULT_IQ == S.defaults(S.KalmanIQSettings)
    assert registry.DEFAULT_LMS == {"lms_mu": 3e-6, "hp_hz": 70.0}
    assert registry.DEFAULT_RLS == S.defaults(S.RlsSettings)
    assert registry.DEFAULT_NOTCH == S.defaults(S.NotchSettings)
    for name, spec in registry.REGISTRY.items():
        group = S.METHOD_GROUP[name]
        own = S.names(group) if group else ()
        assert tuple(spec.settings) == own, name
        assert all(spec.settings[k][0] == S.SETTINGS[k].default for k in own)
        assert all(name in S.SETTINGS[k].methods for k in own), name


def test_the_typed_groups_default_to_the_registry_or_not_given():
    for group in S.GROUPS:
        obj = group()
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            # None: not given, found or tuned from the data (or None is the default itself)
            assert value is None or value == S.SETTINGS[f.name].default, (group, f.name)
    assert S.FilterSettings().dither_hz is None and S.KalmanIQSettings().iq_q_body is None


def test_the_command_line_help_is_generated_and_says_the_default():
    cli = importlib.import_module("rlgdemod.cli.main")
    parser = cli.build_parser()
    demod = parser._subparsers._group_actions[0].choices["demod"]
    flags = {a.dest[len("setting_"):]: a for a in demod._actions if a.dest.startswith("setting_")}
    assert set(flags) == {n for n, s in S.SETTINGS.items() if s.cli}
    for name, action in flags.items():
        s = S.SETTINGS[name]
        assert action.option_strings == [s.flag]
        assert action.help == S.cli_help(s)
        assert f"default {s.default_text}" in action.help
    # the defaults found in the data say so, not the value they were once documented with
    assert "default found in the data" in flags["dither_hz"].help
    assert "tuned from the data" in flags["iq_q_body"].help


@pytest.mark.parametrize("path, marker, names", S.DOC_TABLES)
def test_the_docs_tables_are_the_generated_ones(path, marker, names):
    text = (ROOT / path).read_text(encoding="utf-8")
    assert S.render_doc(text, marker, names) == text, (
        f"{path}: the {marker} table differs from rlgdemod.settings: run python docs/settings_tables.py")
    rows = [line for line in text.splitlines() if line.startswith("| `")]
    listed = [re.match(r"\| `(\w+)`", r).group(1) for r in rows if re.match(r"\| `(\w+)` \|", r)]
    assert set(names) <= set(listed)


def test_every_default_the_docs_state_in_words_is_the_registry_default():
    """``name = value`` in README.md and docs/*.md (e.g. ``lms_mu = 3e-6``, the tuning table's
    chosen column): each the registry's default."""
    checked = 0
    for f in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = f.read_text(encoding="utf-8")
        for name, value in re.findall(r"`(\w+) = ([-+0-9.e]+)`", text):
            if name in S.SETTINGS and f.name != "ls_window_study.md":  # a study of other values
                assert float(value) == S.SETTINGS[name].default, (f.name, name, value)
                checked += 1
        # docs/methods.md's tuning table: | `name` | grid | chosen | why |
        tuning = text.split("| setting | grid | chosen | why |")[1:]
        table = tuning[0].split("\n\n")[0] if tuning else ""
        for name, chosen in re.findall(r"^\| `(\w+)` \| [^|]+ \| ([-+0-9.e]+)(?: Hz)?\b", table,
                                       flags=re.M):
            if name in S.SETTINGS and S.SETTINGS[name].default is not None:
                assert float(chosen) == S.SETTINGS[name].default, (f.name, name, chosen)
                checked += 1
    assert checked >= 8


def test_as_keywords_and_check_known():
    kw = S.as_keywords([S.FilterSettings(dither_hz=343.0), S.LmsSettings(lms_mu=1e-6)])
    assert kw["dither_hz"] == 343.0 and kw["lms_mu"] == 1e-6 and "bp_order" not in kw
    with pytest.raises(S.InputError, match="given by two settings objects"):
        S.as_keywords([S.LmsSettings(), S.RlsSettings()])  # hp_hz in both
    with pytest.raises(S.InputError, match="settings objects"):
        S.as_keywords([{"q3": 0.1}])
    with pytest.raises(S.InputError, match=r"unknown setting lms_muu \(did you mean lms_mu\?\)"):
        S.check_known(["lms_muu"], "lms")
    with pytest.raises(S.InputError, match=r"rls_p0 \(a setting of rls, not of lms\)"):
        S.check_known(["rls_p0"], "lms")
    with pytest.raises(S.InputError, match=r"q33 \(did you mean q3, a setting of kalman-paper\?\)"):
        S.check_known(["q33"], "lms")
