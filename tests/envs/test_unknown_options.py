"""An option an env does not take is one TypeError naming the env id and its options."""

import pytest

from tinyrl.agents import REINFORCE, make_vector_env
from tinyrl.envs import VectorHighway, make, registry


@pytest.mark.parametrize("env_id", sorted(registry))
def test_make_names_the_env_and_lists_its_options(env_id):
    message = rf"^{env_id}: unknown option\(s\) \['nonsense'\]; its options"
    with pytest.raises(TypeError, match=message):
        make(env_id, nonsense=3)


def test_the_vector_envs_name_themselves():
    with pytest.raises(TypeError, match=r"^VectorHighway: unknown option\(s\) \['bogus'\]"):
        VectorHighway(2, bogus=1)
    with pytest.raises(TypeError, match=r"^CartPole-v1: unknown option\(s\) \['bogus'\]"):
        make_vector_env("CartPole-v1", 2, bogus=3)


def test_known_options_still_pass():
    assert make("Pong-v0", frame_shape=(40, 40)).observation_space.shape == (40, 40)


def test_reinforce_names_its_unknown_hyper_parameters():
    env = make("Pong-v0", frame_shape=(40, 40))
    with pytest.raises(TypeError, match=r"unknown REINFORCE hyper-parameter\(s\) \['bogus'\]"):
        REINFORCE(env.observation_space, env.action_space, bogus=1)
