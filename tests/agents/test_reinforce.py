"""REINFORCE: the talk's formulas against hand computations and finite differences."""

import numpy as np
import pytest

from tinyrl.agents import REINFORCE, train, train_vector
from tinyrl.agents.reinforce import (
    discounted_returns,
    normalise_returns,
    policy_gradient_loss,
    sample_actions,
    softmax,
)
from tinyrl.envs import Box, Discrete, FrameDifference, Pong, VectorPong
from tinyrl.nn.gradient_check import numerical_gradient


def test_discounted_returns_restart_at_every_point_by_hand():
    r = np.array([0.0, 0.0, 1.0, 0.0, -1.0])
    # restarted: the first point (t = 2) does not see the second (t = 4)
    assert discounted_returns(r, 0.5).tolist() == [0.25, 0.5, 1.0, -0.5, -1.0]
    # episodic: G_2 = 1 + 0.5 * (0.5 * -1) = 0.75
    assert discounted_returns(r, 0.5, restart=False).tolist() == [0.1875, 0.375, 0.75, -0.5, -1.0]
    assert discounted_returns(np.zeros(0), 0.9).shape == (0,)


def test_normalised_returns_have_mean_0_and_std_1():
    G = normalise_returns([1.0, 2.0, 3.0, 10.0])
    assert abs(G.mean()) < 1e-12 and abs(G.std() - 1) < 1e-12
    assert normalise_returns([2.0, 2.0]).tolist() == [0.0, 0.0]


def test_loss_gradient_matches_finite_differences():
    rng = np.random.default_rng(0)
    logits, a, G = rng.normal(size=(7, 3)), rng.integers(3, size=7), rng.normal(size=7)
    loss, grad = policy_gradient_loss(logits, a, G)
    log_pi = np.log(softmax(logits))
    assert np.isclose(loss, -np.sum(G * log_pi[np.arange(7), a]))
    numeric = numerical_gradient(lambda: policy_gradient_loss(logits, a, G)[0], logits)
    assert np.abs(grad - numeric).max() < 1e-7
    # (pi - onehot(a)) G: each row sums to zero
    assert np.allclose(grad.sum(axis=1), 0)


def test_the_update_gradient_through_the_network_matches_finite_differences():
    agent = REINFORCE(Box(-1, 1, shape=(3, 2)), Discrete(3), hidden=(5,), dtype=np.float64, seed=0)
    rng = np.random.default_rng(1)
    X, a, G = rng.normal(size=(6, 6)), rng.integers(3, size=6), rng.normal(size=6)
    net = agent.policy
    _, grad_logits = policy_gradient_loss(net.forward(X), a, G)
    net.backward(grad_logits, input_grad=False)
    for name, p in net.parameters().items():
        numeric = numerical_gradient(lambda: policy_gradient_loss(net.forward(X), a, G)[0], p)
        assert np.abs(net.gradients()[name] - numeric).max() < 1e-6, name


def _log_pi(agent, X, a):
    return np.log(agent.probabilities(X)[np.arange(len(a)), a])


@pytest.mark.parametrize("reward", [1.0, -1.0])
@pytest.mark.parametrize("move", range(4))
def test_one_update_raises_a_good_move_and_lowers_a_bad_one(move, reward):
    agent = REINFORCE(
        Box(-1, 1, shape=(4,)), Discrete(3), hidden=(16,), batch_moves=1, normalise=False,
        seed=move,
    )  # fmt: skip
    X = np.random.default_rng(move).normal(size=(1, 4)).astype(np.float32)
    a = np.array([move % 3])
    before = _log_pi(agent, X, a)
    no = np.zeros(1, bool)
    logs = agent.observe_batch(X, a, np.array([reward]), X, no, no)  # a point: G = reward
    assert agent.updates == 1 and logs["moves"] == 1
    assert np.sign(_log_pi(agent, X, a) - before) == np.sign(reward)


def test_moves_are_sampled_from_pi_and_the_greedy_move_is_the_argmax():
    pi = np.tile([0.2, 0.5, 0.3], (20_000, 1))
    counts = np.bincount(sample_actions(pi, np.random.default_rng(0)), minlength=3) / 20_000
    assert np.abs(counts - pi[0]).max() < 0.01
    agent = REINFORCE(Box(0, 1, shape=(40, 40)), Discrete(3), seed=3)
    obs = np.zeros((5, 40, 40), dtype=np.float32)
    obs[:, 10, 30] = 1
    assert np.array_equal(agent.act_batch(obs, explore=False), agent.probabilities(obs).argmax(1))
    twin = REINFORCE(Box(0, 1, shape=(40, 40)), Discrete(3), seed=3)
    assert [agent.act(obs[0]) for _ in range(20)] == [twin.act(obs[0]) for _ in range(20)]


def test_bad_input_names_the_argument():
    agent = REINFORCE(Box(0, 1, shape=(40, 40)), Discrete(3), batch_moves=50, seed=0)
    with pytest.raises(ValueError, match=r"obs: expected frames of shape \(40, 40\)"):
        agent.act(np.zeros((80, 80)))
    with pytest.raises(ValueError, match=r"obs: expected frames of shape \(batch, 40, 40\)"):
        agent.act_batch(np.zeros((2, 80, 80)))
    obs = np.zeros((2, 40, 40))
    no = np.zeros(2, bool)
    with pytest.raises(ValueError, match=r"actions: expected integers in \{0, ..., 2\}"):
        agent.observe_batch(obs, np.array([0, 3]), np.zeros(2), obs, no, no)
    with pytest.raises(ValueError, match="batch_moves: expected at least one point's moves"):
        for _ in range(60):  # no point is scored in 51 moves: it can never fit in a batch
            agent.observe_batch(obs, np.array([0, 1]), np.zeros(2), obs, no, no)
    with pytest.raises(ValueError, match="action: expected"):
        agent.observe(obs[0], 3, 0.0, obs[0], False, False)
    with pytest.raises(ValueError, match="batch_moves"):
        REINFORCE(Box(0, 1, shape=(4,)), Discrete(3), batch_moves=0)
    with pytest.raises(ValueError, match="gamma"):
        REINFORCE(Box(0, 1, shape=(4,)), Discrete(3), gamma=1.5)


def test_train_and_train_vector_drive_it_and_save_load_keeps_the_policy(tmp_path):
    env = FrameDifference(Pong(frame_shape=(16, 16), points_to_win=2))
    agent = REINFORCE(env.observation_space, env.action_space, hidden=(8,), batch_moves=200, seed=0)
    history = train(env, agent, total_steps=600, seed=0, verbose=0)
    assert agent.updates >= 1 and np.isnan(history.epsilon).all()
    envs = VectorPong(4, frame_shape=(16, 16), points_to_win=2, frame_difference=True)
    history = train_vector(envs, agent, total_steps=2000, seed=0, verbose=0)
    assert agent.updates >= 5 and history.episodes >= 1
    agent.save(tmp_path / "a.npz")
    again = REINFORCE.load(tmp_path / "a.npz")
    obs = np.random.default_rng(0).normal(size=(3, 16, 16))
    assert np.array_equal(again.probabilities(obs), agent.probabilities(obs))
    (tmp_path / "bad.npz").write_bytes(b"no")
    with pytest.raises(ValueError, match="bad.npz"):
        REINFORCE.load(tmp_path / "bad.npz")


def test_the_learning_rate_decays_linearly_then_stays_and_resumes_after_load(tmp_path):
    envs = VectorPong(4, frame_shape=(16, 16), points_to_win=2, frame_difference=True)
    space = envs.single_observation_space, envs.single_action_space
    agent = REINFORCE(*space, hidden=(8,), batch_moves=200, lr=1e-2, lr_end=1e-3,
                      lr_decay_moves=2_000, seed=0)  # fmt: skip
    assert agent.learning_rate() == 1e-2
    agent.moves = 1_000
    assert agent.learning_rate() == pytest.approx(5.5e-3)
    agent.moves = 0
    train_vector(envs, agent, total_steps=1_200, seed=0, verbose=0)
    assert agent.updates >= 1 and 1e-2 > agent.optimizer.lr >= agent.learning_rate() > 1e-3
    agent.save(tmp_path / "a.npz")
    again = REINFORCE.load(tmp_path / "a.npz")
    assert again.moves == agent.moves and again.learning_rate() == agent.learning_rate()
    train_vector(envs, agent, total_steps=4_000, seed=0, verbose=0)
    assert agent.moves > 2_000 and agent.learning_rate() == 1e-3  # the end value stays
    constant = REINFORCE(*space, lr=2e-3)
    constant.moves = 10**9
    assert constant.learning_rate() == 2e-3


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(lr_end=1e-4), "lr_decay_moves: expected set together with lr_end"),
        (dict(lr_decay_moves=100), "lr_decay_moves: expected set together with lr_end"),
        (dict(lr_end=0.0, lr_decay_moves=100), "lr_end: expected"),
        (dict(lr_end=1e-4, lr_decay_moves=0), "lr_decay_moves: expected"),
    ],
)
def test_a_half_set_or_bad_decay_names_its_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        REINFORCE(Box(0, 1, shape=(4,)), Discrete(3), **kwargs)


def test_a_file_saved_before_moves_were_saved_loads_with_moves_0(tmp_path):
    import json

    agent = REINFORCE(Box(0, 1, shape=(4,)), Discrete(3), hidden=(4,), seed=0)
    agent.moves = 60
    agent.save(tmp_path / "new.npz")
    arrays = dict(np.load(tmp_path / "new.npz"))
    meta = json.loads(str(arrays["__reinforce__"]))
    del meta["moves"]  # what REINFORCE.save wrote before the learning-rate decay
    np.savez(tmp_path / "old.npz", **{**arrays, "__reinforce__": np.array(json.dumps(meta))})
    old = REINFORCE.load(tmp_path / "old.npz")
    assert old.moves == 0 and old.learning_rate() == agent.learning_rate() == 1e-3
