"""The examples in tinyrl.mdp's docstrings run and give what they show."""

import doctest
import importlib
import pkgutil

import pytest

import tinyrl.mdp

MODULES = sorted(m.name for m in pkgutil.iter_modules(tinyrl.mdp.__path__, "tinyrl.mdp."))


@pytest.mark.parametrize("name", ["tinyrl.mdp"] + MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
