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


#: Modules whose examples run Dask (an optional extra).
NEEDS_DASK = {"rlgdemod.parallel.segments"}


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    if name in NEEDS_DASK and importlib.util.find_spec("dask") is None:
        pytest.skip(f"{name}'s examples need dask (pip install 'rlgdemod[dask]')")
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
