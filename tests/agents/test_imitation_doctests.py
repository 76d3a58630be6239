"""The examples in the docstrings of the imitation and curriculum modules run as shown."""

import doctest
import importlib

import pytest

MODULES = [
    "tinyrl.agents.demonstrations",
    "tinyrl.agents.behavioural_cloning",
    "tinyrl.agents.gail",
    "tinyrl.agents.gail_agent",
    "tinyrl.agents.curriculum",
    "tinyrl.agents.ppo_config",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0, f"no examples in {name}"
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
