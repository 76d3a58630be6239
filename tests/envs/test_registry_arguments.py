"""Bad arguments of register and make fail there, in the checker's format."""

import pytest

from tinyrl.envs import CartPole, make, register, registry


@pytest.fixture
def clean_registry():
    before = dict(registry)
    yield
    registry.clear()
    registry.update(before)


LIMIT = "max_episode_steps: expected an int >= 1 or None, got "


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"max_episode_steps": True}, TypeError, LIMIT + "bool True"),
        ({"max_episode_steps": 2.5}, TypeError, LIMIT + "float 2.5"),
        ({"max_episode_steps": 0}, ValueError, LIMIT + "0"),
        (
            {"reward_threshold": "475"},
            TypeError,
            "reward_threshold: expected a finite number or None, got str '475'",
        ),
        ({"kwargs": "layout"}, TypeError, "kwargs: expected a dict or None, got str 'layout'"),
    ],
)
def test_register_refuses(clean_registry, kwargs, error, message):
    # max_episode_steps=True used to register a 1-step limit, "475" a string threshold
    with pytest.raises(error, match=message):
        register("Bad-v0", CartPole, **kwargs)
    assert "Bad-v0" not in registry


def test_register_names_the_argument(clean_registry):
    with pytest.raises(ValueError, match="id: expected a string 'Name-vN', got str 'NoVersion'"):
        register("NoVersion", CartPole)
    with pytest.raises(
        ValueError,
        match="entry_point: expected a callable or a string 'module:Name', got str 'CartPole'",
    ):
        register("Bad-v0", "CartPole")


@pytest.mark.parametrize("limit", [0, -3, True, 2.0])
def test_make_refuses_a_time_limit_that_is_not_a_positive_int(limit):
    # max_episode_steps=0 used to fall back to the registered 500 steps without a word
    with pytest.raises(ValueError, match="max_episode_steps: expected an int >= 1 or None"):
        make("CartPole-v1", max_episode_steps=limit)
