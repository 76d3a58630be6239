"""highway-env's highway-fast-v0 through FlattenObservation: tinyrl's DQN trains on it.

Needs the optional extra ``highway`` (``pip install ".[highway]"`` from the repository's
root); skipped without it.
"""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
highway_env = pytest.importorskip("highway_env", reason='highway-env: pip install ".[highway]"')

from tinyrl.agents import DQN, evaluate, train  # noqa: E402 (after the skips)
from tinyrl.envs import FlattenObservation  # noqa: E402

gymnasium.register_envs(highway_env)


def test_flattened_highway_fast_trains_a_tinyrl_dqn():
    env = FlattenObservation(gymnasium.make("highway-fast-v0"))
    obs, _ = env.reset(seed=0)
    shape = env.env.observation_space.shape  # (vehicles, features) kinematics
    assert obs.shape == (int(np.prod(shape)),) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    agent = DQN(
        env.observation_space,
        env.action_space,
        hidden=(32,),
        learning_starts=10,
        batch_size=8,
        train_freq=10,
        gradient_steps=5,
        seed=0,
    )
    history = train(env, agent, total_steps=40, seed=0, verbose=0)
    assert agent.updates > 0 and history.total_steps == 40
    result = evaluate(env, agent, n_episodes=1, seed=1)
    assert np.isfinite(result.mean)
