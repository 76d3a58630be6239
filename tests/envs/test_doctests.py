"""The examples in tinyrl.envs' docstrings run and give what they show."""

import doctest
import importlib
import pkgutil

import pytest

import tinyrl.envs

MODULES = sorted(m.name for m in pkgutil.iter_modules(tinyrl.envs.__path__, "tinyrl.envs."))


@pytest.mark.parametrize("name", ["tinyrl.envs"] + MODULES)
def test_docstring_examples(name):
    if name.endswith("interop"):
        pytest.importorskip("gymnasium")
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
