"""Start-up: scipy.signal, scipy.linalg and matplotlib wait until a design, the simulator or a figure
needs them (rlgdemod.lazy). Checked in fresh interpreters: what a module imports is the question,
never how long it takes."""

import subprocess
import sys

import pytest

from rlgdemod.lazy import lazy_module

HEAVY = ("scipy.signal", "scipy.linalg", "scipy.stats", "scipy.io", "matplotlib")


def _imported_after(code: str) -> set[str]:
    probe = (f"import sys\n{code}\n"
             f"print('loaded:' + ','.join(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    last = (out.stdout.splitlines() or [""])[-1]  # --help prints first; the probe's line is last
    assert last.startswith("loaded:"), out.stdout
    return set(filter(None, last[len("loaded:"):].strip().split(",")))


@pytest.mark.parametrize("code", [
    "import rlgdemod",
    "from rlgdemod.cli import main\ntry:\n    main(['--help'])\nexcept SystemExit:\n    pass",
    "from rlgdemod.cli import main\ntry:\n    main(['demod', '--help'])\nexcept SystemExit:\n    pass",
])
def test_start_up_imports_no_scipy_signal_nor_matplotlib(code):
    assert _imported_after(code) == set()


def test_a_design_imports_scipy_signal_when_it_needs_it():
    assert "scipy.signal" in _imported_after(
        "import rlgdemod\nrlgdemod.design.filters.design_filters(4000.0)")


def test_lazy_module_is_the_module_once_used():
    import math

    m = lazy_module("math")
    assert "not yet imported" in repr(m)
    assert m.sqrt is math.sqrt and m.pi == math.pi
    assert "not yet imported" not in repr(m)
    with pytest.raises(AttributeError):
        m.no_such_name


# --------------------------------------------------------------------------------------------------
# the package and the command import what they use, when they use it


def _loaded(code: str, names) -> set[str]:
    probe = (f"import sys\n{code}\n"
             f"print('loaded:' + ','.join(m for m in {tuple(names)!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    last = (out.stdout.splitlines() or [""])[-1]
    assert last.startswith("loaded:"), out.stdout
    return set(filter(None, last[len("loaded:"):].strip().split(",")))


COMMAND_MODULES = tuple(f"rlgdemod.cli.{m}" for m in ("demod", "demo", "simulate", "evaluate",
                                                      "compare", "report", "export_c", "batch"))
NUMERICAL = ("numpy", "rlgdemod.api", "rlgdemod.core.binding", *COMMAND_MODULES)


def _help(*argv):
    return (f"from rlgdemod.cli import main\ntry:\n    main({list(argv)!r})\n"
            f"except SystemExit:\n    pass")


def test_import_rlgdemod_and_the_top_level_help_load_nothing_numerical():
    assert _loaded("import rlgdemod", NUMERICAL) == set()
    assert _loaded(_help("--help"), NUMERICAL) == set()
    assert _loaded(_help("--version"), NUMERICAL) == set()
    assert _loaded(_help("no-such-command"), NUMERICAL) == set()  # argparse's error, at once


def test_a_command_loads_its_own_module_only():
    assert _loaded(_help("demod", "--help"), COMMAND_MODULES) == {"rlgdemod.cli.demod"}
    assert _loaded(_help("simulate", "--list"), COMMAND_MODULES) == {"rlgdemod.cli.simulate"}


def test_the_lazy_package_gives_the_api_and_its_sub_packages():
    import rlgdemod
    from rlgdemod.api import METHODS, Demodulator, demodulate
    from rlgdemod.errors import CoreError, InputError
    from rlgdemod.result import DemodResult

    assert (rlgdemod.demodulate, rlgdemod.Demodulator, rlgdemod.METHODS) == (
        demodulate, Demodulator, METHODS)
    assert (rlgdemod.DemodResult, rlgdemod.CoreError, rlgdemod.InputError) == (
        DemodResult, CoreError, InputError)
    assert set(rlgdemod.__all__) <= set(dir(rlgdemod))
    assert callable(rlgdemod.design.filters.design_filters)  # as before: the API's sub-packages
    with pytest.raises(AttributeError, match="no_such_name"):
        rlgdemod.no_such_name
    namespace = {}
    exec("from rlgdemod import *", namespace)
    assert namespace["demodulate"] is demodulate


def test_a_fresh_interpreter_reaches_the_api_through_the_lazy_package():
    out = subprocess.run([sys.executable, "-c", "import rlgdemod\n"
                          "rec = rlgdemod.sim.simulate('static', seconds=2.0, seed=1)\n"
                          "r = rlgdemod.demodulate(rec.counts, fs=rec.fs)\n"
                          "print(len(r.zero_lag), rlgdemod.sim.simulator.__name__)"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["8000", "rlgdemod.sim.simulator"]
