"""GAIL.save / GAIL.load: a round trip keeps the actions and the discriminator's outputs, a
saved run (between updates or mid-rollout) resumes exactly as the saved one goes on, the
file holds no pickle, and a file of another kind is refused saying what it is."""

import copy
import zipfile

import numpy as np
import pytest

from tinyrl.agents.behavioural_cloning import BehaviouralCloning
from tinyrl.agents.demonstrations import record_demonstrations
from tinyrl.agents.gail import GAILConfig
from tinyrl.agents.gail_agent import GAIL
from tinyrl.agents.ppo import PPO
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.envs import VectorRaceTrack


@pytest.fixture(scope="module")
def demos():
    return record_demonstrations(laps=1)


def _agent(demos):
    envs = VectorRaceTrack(2)
    config = PPOConfig.thesis_gail(buffer_size=64, batch_size=32, hidden=(16, 16))
    agent = GAIL(
        envs.single_observation_space,
        envs.single_action_space,
        demos,
        config=config,
        gail=GAILConfig(batch_size=16, encoding_size=16, lr=1e-3, strength=0.3),
        seed=4,
    )
    return envs, agent


def _drive(envs, agent, obs, steps):
    """``steps`` vector steps of training; the actions taken and the last observations."""
    taken = []
    for _ in range(steps):
        actions = agent.act_batch(obs)
        next_obs, rewards, terminated, truncated, info = envs.step(actions)
        last = next_obs.copy()
        done = terminated | truncated
        if done.any():
            last[done] = info["final_obs"][done]
        agent.observe_batch(obs, actions, rewards, last, terminated, truncated)
        taken.append(actions)
        obs = next_obs
    return np.array(taken), obs


def _weights(agent):
    return [agent.ppo.theta, *agent.discriminator.net.parameters().values()]


def test_a_round_trip_keeps_actions_discriminator_and_config(demos, tmp_path):
    envs, agent = _agent(demos)
    obs, _ = envs.reset(seed=0)
    _, obs = _drive(envs, agent, obs, 40)  # one update and a rollout under way
    path = tmp_path / "gail.npz"
    agent.save(path)
    with zipfile.ZipFile(path) as archive:  # plain arrays: no pickled object in the file
        assert all(name.endswith(".npy") for name in archive.namelist())
    loaded = GAIL.load(path)
    assert loaded.gail == agent.gail and loaded.ppo.config == agent.ppo.config
    assert (loaded.steps, loaded.updates) == (agent.steps, agent.updates) == (80, 1)
    np.testing.assert_array_equal(loaded.act_batch(obs, False), agent.act_batch(obs, False))
    actions = agent.act_batch(obs, False)
    np.testing.assert_array_equal(
        loaded.discriminator.probability(obs, actions),
        agent.discriminator.probability(obs, actions),
    )
    np.testing.assert_array_equal(loaded.reward(obs, actions), agent.reward(obs, actions))
    np.testing.assert_array_equal(loaded.expert_obs, agent.expert_obs)
    assert loaded.demos.track == demos.track and loaded.demos.laps == demos.laps


@pytest.mark.parametrize("steps", [32, 43], ids=["between_updates", "mid_rollout"])
def test_a_saved_run_resumes_exactly(demos, tmp_path, steps):
    envs, agent = _agent(demos)
    obs, _ = envs.reset(seed=1)
    _, obs = _drive(envs, agent, obs, steps)  # one update (32 vector steps fill the buffer)
    assert agent.updates == 1
    agent.save(tmp_path / "run.npz")
    resumed, envs_copy = GAIL.load(tmp_path / "run.npz"), copy.deepcopy(envs)
    before = [w.copy() for w in _weights(agent)]
    goes_on, _ = _drive(envs, agent, obs, 64)  # two more updates, exploring
    again, _ = _drive(envs_copy, resumed, obs, 64)
    assert agent._reward_count == resumed._reward_count
    assert resumed.updates == agent.updates == 3
    np.testing.assert_array_equal(again, goes_on)  # same sampled actions, step by step
    for a, b, old in zip(_weights(resumed), _weights(agent), before):
        np.testing.assert_array_equal(a, b)  # the same updates, bit for bit
        assert not np.array_equal(a, old)  # (and they did learn)


def test_load_refuses_other_files_naming_them(demos, tmp_path):
    envs, agent = _agent(demos)
    agent.ppo.save(tmp_path / "ppo.npz")
    with pytest.raises(
        ValueError, match=r"ppo\.npz: expected a GAIL saved by GAIL.save, got a PPO"
    ):
        GAIL.load(tmp_path / "ppo.npz")
    clone = BehaviouralCloning(envs.single_observation_space, envs.single_action_space, seed=0)
    clone.save(tmp_path / "bc.npz")
    with pytest.raises(ValueError, match=r"bc\.npz: expected a GAIL saved by GAIL.save"):
        GAIL.load(tmp_path / "bc.npz")
    demos.save(tmp_path / "demos.npz")
    with pytest.raises(ValueError, match=r"demos\.npz: expected a GAIL .* got demonstrations"):
        GAIL.load(tmp_path / "demos.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ValueError, match=r"junk\.npz: expected an \.npz file"):
        GAIL.load(tmp_path / "junk.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValueError, match=r"other\.npz: expected an \.npz file saved with"):
        GAIL.load(tmp_path / "other.npz")
    with pytest.raises(
        ValueError, match=r"gail\.npz: expected an \.npz file saved with its .__ppo__"
    ):
        agent.save(tmp_path / "gail.npz")
        PPO.load(tmp_path / "gail.npz")


def test_a_damaged_gail_file_is_one_error_naming_it(demos, tmp_path):
    _, agent = _agent(demos)
    agent.save(tmp_path / "gail.npz")
    with np.load(tmp_path / "gail.npz", allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    del arrays["discriminator/mean"]
    np.savez(tmp_path / "cut.npz", **arrays)
    with pytest.raises(ValueError, match=r"cut\.npz: expected a GAIL saved by GAIL.save, got Key"):
        GAIL.load(tmp_path / "cut.npz")
    arrays["discriminator/mean"] = np.zeros(5)  # the wrong size for the discriminator
    arrays["__gail__"] = np.array(str(arrays["__gail__"]).replace(FORMAT_TAG, "tinyrl-gail-0"))
    np.savez(tmp_path / "old.npz", **arrays)
    with pytest.raises(ValueError, match=r"old\.npz: expected a GAIL .* format 'tinyrl-gail-0'"):
        GAIL.load(tmp_path / "old.npz")


FORMAT_TAG = "tinyrl-gail-1"
