"""Every docstring example in the package runs and gives what it says."""

import doctest
import importlib
import importlib.util
import pkgutil

import pytest

import rlgdemod

MODULES = sorted(m.name for m in pkgutil.walk_packages(rlgdemod.__path__, "rlgdemod.")
                 if not m.name.startswith("rlgdemod.lib")  # the C core's shared libraries
           and not m.name.endswith(".__main__"))  # runs the command when imported


#: The modules whose examples draw figures: they need matplotlib (the [plot] extra).
DRAWING = {"rlgdemod.viz.figures", "rlgdemod.report.html"}


def _have_matplotlib() -> bool:
    try:
        return importlib.util.find_spec("matplotlib") is not None
    except ValueError:  # hidden (sys.modules["matplotlib"] = None)
        return False


def test_the_drawing_modules_exist():
    assert DRAWING <= set(MODULES)


#: Modules whose examples run Dask (the [dask] extra).
NEEDS_DASK = {"rlgdemod.parallel.segments"}


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    if name in DRAWING and not _have_matplotlib():
        pytest.skip("its examples draw figures: they need matplotlib (the [plot] extra)")
    if name in NEEDS_DASK and importlib.util.find_spec("dask") is None:
        pytest.skip("its examples run Dask (the [dask] extra)")
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
