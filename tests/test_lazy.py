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
