"""The examples in tinyrl.nn's docstrings run and give what they show."""

import doctest
import importlib

import pytest

MODULES = ["tinyrl.nn"] + [
    f"tinyrl.nn.{name}"
    for name in (
        "activations",
        "data",
        "dropout",
        "gradient_check",
        "layers",
        "losses",
        "network",
        "optim",
        "_inplace",
        "perceptron",
        "serialization",
        "training",
        "demo",
    )
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
