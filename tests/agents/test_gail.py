"""GAIL: the discriminator's loss and reward against closed forms, a discriminator that
separates two known distributions, the reward PPO receives, the thesis's preset, bad input;
save/load: a round trip keeps the actions and the discriminator's outputs, a saved run
(between updates or mid-rollout) resumes bit for bit, the file holds no pickle, and a file
of another kind is refused saying what it is."""

import copy
import zipfile

import numpy as np
import pytest

from tinyrl.agents.behavioural_cloning import BehaviouralCloning
from tinyrl.agents.demonstrations import Demonstrations, record_demonstrations
from tinyrl.agents.gail import (
    Discriminator,
    GAILConfig,
    discriminator_loss,
    discriminator_loss_gradient,
    gail_reward,
    gail_reward_from_logits,
)
from tinyrl.agents.gail_agent import GAIL
from tinyrl.agents.ppo import PPO
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.agents.vector_training import train_vector
from tinyrl.envs import VectorRaceTrack
from tinyrl.envs.spaces import Box, Discrete
from tinyrl.nn import losses
from tinyrl.nn.activations import sigmoid


def test_the_loss_is_binary_cross_entropy_with_expert_label_1():
    rng = np.random.default_rng(0)
    z_e, z_p = rng.normal(size=5), rng.normal(size=7)
    bce = losses.binary_cross_entropy
    reference = bce.value(z_e[:, None], np.ones((5, 1))) + bce.value(z_p[:, None], np.zeros((7, 1)))
    assert discriminator_loss(z_e, z_p) == pytest.approx(reference)
    g_e, g_p = discriminator_loss_gradient(z_e, z_p)
    for z, g, k, sign in ((z_e, g_e, 2, 0), (z_p, g_p, 4, 1)):  # finite differences
        d = np.zeros_like(z)
        d[k] = 1e-6
        pair = (lambda x: (x, z_p)) if sign == 0 else (lambda x: (z_e, x))
        numeric = (discriminator_loss(*pair(z + d)) - discriminator_loss(*pair(z - d))) / 2e-6
        assert g[k] == pytest.approx(numeric, rel=1e-6)
    assert np.isfinite(discriminator_loss(np.array([-800.0]), np.array([800.0])))


def test_the_reward_is_monotone_in_D_and_scaled_by_the_strength():
    D = np.linspace(0.0, 0.999, 500)
    r = gail_reward(D, 1.0)
    assert r[0] == 0.0 and np.all(np.diff(r) > 0)  # strictly increasing, 0 at D = 0
    np.testing.assert_allclose(r, -np.log(1 - D))  # the thesis's (ML-Agents') form
    for strength in (0.0, 0.2, 3.0):
        np.testing.assert_allclose(gail_reward(D, strength), strength * r)
    assert np.isfinite(gail_reward(1.0, 0.2)) and gail_reward(1.0, 0.2) > gail_reward(0.999, 0.2)
    z = np.linspace(-15, 15, 61)  # the stable form agrees (gail_reward caps D at 1 - 1e-7)
    np.testing.assert_allclose(
        gail_reward_from_logits(z, 0.2), gail_reward(sigmoid(z), 0.2), rtol=1e-6, atol=1e-12
    )


def test_a_strength_below_zero_is_an_error_naming_it():
    with pytest.raises(ValueError, match="strength: expected a number >= 0, got -0.1"):
        gail_reward(0.5, -0.1)
    with pytest.raises(ValueError, match="strength: expected"):
        GAILConfig(strength=-0.2)
    with pytest.raises(ValueError, match="extrinsic_strength: expected"):
        GAILConfig(extrinsic_strength=-1.0)
    with pytest.raises(ValueError, match="strength: expected"):
        gail_reward_from_logits(np.zeros(2), -1)


def test_the_discriminator_separates_two_known_gaussians():
    """Expert pairs ~ N(+0.5, I), policy pairs ~ N(-0.5, I) in 3 + 1 dimensions: the Bayes
    discriminator is D*(x) = sigmoid(sum_i x_i); the trained one approaches it."""
    rng = np.random.default_rng(0)
    d = Discriminator(3, 1, hidden=(32, 32), lr=3e-3, seed=0)

    def draw(mean, n):
        x = rng.normal(mean, 1.0, size=(n, 4))
        return x[:, :3], x[:, 3:]

    first = d.train_step(*draw(0.5, 256), *draw(-0.5, 256))
    for _ in range(300):
        logs = d.train_step(*draw(0.5, 256), *draw(-0.5, 256))
    assert abs(first["expert_estimate"] - first["policy_estimate"]) < 0.1  # untrained
    assert logs["expert_estimate"] > 0.6 > 0.4 > logs["policy_estimate"]
    test_obs, test_act = draw(0.0, 2000)
    bayes = sigmoid(test_obs.sum(axis=1) + test_act[:, 0])
    assert np.mean(np.abs(d.probability(test_obs, test_act) - bayes)) < 0.05
    assert logs["discriminator_loss"] < first["discriminator_loss"]


def test_the_thesis_presets():
    c = PPOConfig.thesis_gail()
    assert (c.beta, c.normalize_obs) == (5e-3, False)
    thesis = PPOConfig.thesis()
    same = ("batch_size", "buffer_size", "epsilon", "hidden", "lam", "lr", "epochs", "gamma")
    assert all(getattr(c, f) == getattr(thesis, f) for f in same)
    assert c.time_horizon == 64 and c.lr_schedule == "linear"
    g = GAILConfig.thesis()
    assert (g.strength, g.extrinsic_strength, g.gamma, g.encoding_size) == (0.2, 1.0, 0.99, 128)


@pytest.fixture(scope="module")
def demos():
    return record_demonstrations(laps=1)


def small(demos, **gail):
    envs = VectorRaceTrack(2)
    config = PPOConfig.thesis_gail(buffer_size=64, batch_size=32, hidden=(16, 16))
    agent = GAIL(
        envs.single_observation_space,
        envs.single_action_space,
        demos,
        config=config,
        gail=GAILConfig(**{"batch_size": 32, "encoding_size": 16, **gail}),
        seed=0,
    )
    return envs, agent


def test_ppo_receives_extrinsic_plus_strength_times_the_gail_reward(demos, monkeypatch):
    envs, agent = small(demos, strength=0.2, extrinsic_strength=1.0)
    received = []
    observe = agent.ppo.observe_batch

    def spy(obs, actions, rewards, *rest):
        received.append(np.array(rewards))
        return observe(obs, actions, rewards, *rest)

    monkeypatch.setattr(agent.ppo, "observe_batch", spy)
    obs, _ = envs.reset(seed=0)
    actions = agent.act_batch(obs)
    next_obs, rewards, terminated, truncated, _ = envs.step(actions)
    D = agent.discriminator.probability(obs, actions)
    agent.observe_batch(obs, actions, rewards, next_obs, terminated, truncated)
    np.testing.assert_allclose(received[0], rewards - 0.2 * np.log(1 - D))
    assert np.all(received[0] > rewards)  # r_GAIL > 0


def test_gail_trains_and_logs_the_discriminators_estimates(demos):
    """Against a barely trained policy the discriminator soon tells the expert apart."""
    envs, agent = small(demos, lr=1e-3, batch_size=16)
    history = train_vector(envs, agent, total_steps=640, seed=0, verbose=0)
    assert agent.updates == 10
    expert = np.array(history.metrics["gail_expert_estimate"])
    policy = np.array(history.metrics["gail_policy_estimate"])
    rewards = np.array(history.metrics["gail_reward"])
    finite = np.isfinite(expert) & np.isfinite(policy)
    assert finite.sum() >= 2 and np.all(rewards[np.isfinite(rewards)] > 0)
    assert expert[finite][-1] > policy[finite][-1] + 0.1
    loss = np.array(history.metrics["discriminator_loss"])[finite]
    assert loss[-1] < loss[0] and loss[-1] < 2 * np.log(2)  # below the loss of D = 1/2


def test_same_seed_same_run(demos):
    runs = []
    for _ in range(2):
        envs, agent = small(demos)
        train_vector(envs, agent, total_steps=128, seed=3, verbose=0)
        runs.append(agent.ppo.theta.copy())
    np.testing.assert_array_equal(*runs)


def test_bad_input(demos):
    envs = VectorRaceTrack(2)
    spaces = envs.single_observation_space, envs.single_action_space
    wrong = Demonstrations(np.zeros((5, 4), np.float32), np.zeros((5, 2)))
    with pytest.raises(ValueError, match=r"demonstrations: expected observations of shape"):
        GAIL(*spaces, wrong)
    with pytest.raises(ValueError, match="gail: expected gamma equal to the PPO config's"):
        GAIL(*spaces, demos, gail=GAILConfig(gamma=0.9))
    with pytest.raises(TypeError, match="gail: expected a GAILConfig"):
        GAIL(*spaces, demos, gail={"strength": 0.2})
    with pytest.raises(TypeError, match="action_space: expected a Box"):
        GAIL(spaces[0], Discrete(3), demos)
    with pytest.raises(ValueError, match="scale"):
        Discriminator(2, 1, scale=(np.zeros(3), np.zeros(3)))
    _, agent = small(demos)
    with pytest.raises(ValueError, match=r"actions: expected an array of shape \(2, 2\)"):
        agent.observe_batch(
            np.zeros((2, 16)),
            np.zeros((2, 3)),
            np.zeros(2),
            np.zeros((2, 16)),
            np.zeros(2, bool),
            np.zeros(2, bool),
        )
    with pytest.raises(TypeError, match="terminated"):  # PPO's check; the pair is not kept
        agent.observe_batch(
            np.zeros((2, 16)),
            np.zeros((2, 2)),
            np.zeros(2),
            np.zeros((2, 16)),
            np.zeros(2),
            np.zeros(2, bool),
        )
    assert agent._pairs == []
    with pytest.raises(ValueError, match=r"obs: expected an array of shape \(16,\)"):
        GAIL(Box(0, 20, (16,)), Box(-1, 1, (2,)), demos).act(np.zeros(3))


# -- save / load --------------------------------------------------------------------------
def _agent(demos):
    return small(demos, batch_size=16, lr=1e-3, strength=0.3)  # 2 cars, small networks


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
    train_vector(envs, loaded, total_steps=64, seed=2, verbose=0)  # and it trains on
    assert loaded.updates == 2 and loaded.steps == 80 + 64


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
    with pytest.raises(ValueError, match=r"bc\.npz: expected a GAIL .* got a clone saved by Beh"):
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
