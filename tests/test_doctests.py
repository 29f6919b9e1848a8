"""Every docstring example in the package runs and gives what it says."""

import doctest
import importlib
import pkgutil

import pytest

import rlgdemod

MODULES = sorted(m.name for m in pkgutil.walk_packages(rlgdemod.__path__, "rlgdemod.")
                 if not m.name.startswith("rlgdemod.lib")  # the C core's shared libraries
           and not m.name.endswith(".__main__"))  # runs the command when imported


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
