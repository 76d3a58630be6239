"""DQN: the TD target and its gradient, the target network, errors, files, and learning CartPole."""

import doctest
import json

import numpy as np
import pytest

import tinyrl.agents.dqn as dqn_module
from tinyrl.agents.dqn import DQN, DQNConfig
from tinyrl.agents.replay import Batch
from tinyrl.agents.training import evaluate, train
from tinyrl.envs.spaces import Box, Discrete
from tinyrl.nn.gradient_check import _numeric_gradient

OBS = Box(-np.inf, np.inf, shape=(3,))
ACTIONS = Discrete(4)


def small_agent(**kw):
    """A float64 agent on a 3-feature, 4-action problem (float64 for finite differences)."""
    kw = {
        "hidden": (8,),
        "dtype": "float64",
        "loss": "mse",
        "seed": 0,
        "double": False,
        "train_freq": 1,
        "gradient_steps": 1,
        **kw,
    }
    return DQN(OBS, ACTIONS, **kw)


def random_batch(n=6, seed=1, terminated=None, truncated=None):
    rng = np.random.default_rng(seed)
    return Batch(
        obs=rng.normal(size=(n, 3)),
        actions=rng.integers(0, 4, size=n),
        rewards=rng.normal(size=n),
        next_obs=rng.normal(size=(n, 3)),
        terminated=np.zeros(n, bool) if terminated is None else np.asarray(terminated),
        truncated=np.zeros(n, bool) if truncated is None else np.asarray(truncated),
    )


def perturb_weights(net, seed=5, scale=0.5):
    """Move every weight so that the online and the target network differ."""
    rng = np.random.default_rng(seed)
    for p in net.parameters().values():
        p += scale * rng.normal(size=p.shape)


def test_module_doctest():
    import tinyrl.agents.dqn_config as config_module

    for module in (dqn_module, config_module):
        result = doctest.testmod(module)
        assert result.attempted > 0 and result.failed == 0, module.__name__


# -- the TD target ------------------------------------------------------------------------
def test_td_target_matches_a_loop_over_transitions():
    agent = small_agent(gamma=0.9)
    perturb_weights(agent.target_network)
    b = random_batch(terminated=[True, False, False, True, False, False])
    y = agent.td_targets(b.rewards, b.next_obs, b.terminated)
    for i in range(len(b)):
        q_next = agent.target_network.forward(b.next_obs[i : i + 1])[0]  # (A,)
        expected = b.rewards[i] + (0.0 if b.terminated[i] else 0.9 * q_next.max())
        assert y[i] == pytest.approx(expected, abs=1e-12)


def test_terminated_does_not_bootstrap_but_truncated_does():
    agent = small_agent(gamma=0.99)
    b = random_batch(
        n=4, terminated=[True, True, False, False], truncated=[False, False, True, True]
    )
    y = agent.td_targets(b.rewards, b.next_obs, b.terminated)
    np.testing.assert_array_equal(y[:2], b.rewards[:2])  # terminal: y = r exactly
    v_next = agent.target_network.forward(b.next_obs[2:]).max(axis=1)
    np.testing.assert_allclose(y[2:], b.rewards[2:] + 0.99 * v_next)  # time limit: bootstrap
    assert not np.allclose(v_next, 0.0)


def test_truncation_reaches_the_target_through_the_buffer():
    """A time-limit transition stored by observe bootstraps; a terminal one does not."""
    agent = small_agent(learning_starts=10**6)
    s, s2 = np.ones(3), np.full(3, 2.0)
    agent.observe(s, 1, 1.0, s2, terminated=False, truncated=True)
    agent.observe(s, 1, 1.0, s2, terminated=True, truncated=False)
    buf = agent.buffer
    np.testing.assert_array_equal(buf.terminated[:2], [False, True])
    np.testing.assert_array_equal(buf.truncated[:2], [True, False])
    y = agent.td_targets(buf.rewards[:2], buf.next_obs[:2], buf.terminated[:2])
    v = agent.target_network.forward(s2[None]).max()
    np.testing.assert_allclose(y, [1.0 + 0.99 * v, 1.0])


def test_double_dqn_target():
    agent = small_agent(double=True, gamma=0.9)
    perturb_weights(agent.target_network)
    b = random_batch()
    best = agent.q_network.forward(b.next_obs).argmax(axis=1)  # the online net picks a'
    evaluated = agent.target_network.forward(b.next_obs)[np.arange(len(b)), best]
    expected = b.rewards + 0.9 * evaluated
    np.testing.assert_allclose(agent.td_targets(b.rewards, b.next_obs, b.terminated), expected)
    plain = small_agent(gamma=0.9)
    plain.target_network.set_parameters(agent.target_network.parameters())
    assert not np.allclose(plain.td_targets(b.rewards, b.next_obs, b.terminated), expected)


def test_reward_clipping_in_the_target():
    agent = small_agent(reward_clip=1.0)
    b = random_batch(n=3, terminated=[True, True, True])
    y = agent.td_targets(np.array([5.0, -0.5, -3.0]), b.next_obs, b.terminated)
    np.testing.assert_array_equal(y, [1.0, -0.5, -1.0])


# -- the gradient -------------------------------------------------------------------------
def test_gradient_reaches_only_the_taken_action():
    agent = small_agent()
    b = random_batch(n=8)
    _, grad_q, _ = agent.loss_gradient(b)
    taken = np.zeros((8, 4), bool)
    taken[np.arange(8), b.actions] = True
    assert np.all(grad_q[~taken] == 0.0)
    y = agent.td_targets(b.rewards, b.next_obs, b.terminated)
    q_taken = agent.q_network.forward(b.obs)[np.arange(8), b.actions]
    np.testing.assert_allclose(grad_q[taken], (q_taken - y) / 8)  # one taken action per row


def test_huber_gradient_is_the_clipped_td_error():
    agent = small_agent(loss="huber")
    b = random_batch(n=5)
    b.rewards[:] = [10.0, -10.0, 0.0, 0.0, 0.0]  # two huge TD errors
    _, grad_q, _ = agent.loss_gradient(b)
    y = agent.td_targets(b.rewards, b.next_obs, b.terminated)
    q_taken = agent.q_network.forward(b.obs)[np.arange(5), b.actions]
    np.testing.assert_allclose(grad_q[np.arange(5), b.actions], np.clip(q_taken - y, -1, 1) / 5)


def numeric_gradient(cost, params):
    """Central differences of cost() for every parameter array (tinyrl.nn's gradcheck helper)."""
    return {name: _numeric_gradient(cost, p, 1e-6) for name, p in params.items()}


def relative_error(a, b):
    return np.linalg.norm(a - b) / (np.linalg.norm(a) + np.linalg.norm(b))


def test_backprop_treats_the_target_as_a_constant():
    """Finite differences of L(theta) = mean 1/2 (y - Q_theta(s, a))^2 with y held fixed.

    Right after construction the target network equals the online one, so an agent that
    differentiated through y would give the other gradient computed here.
    """
    agent = small_agent(gamma=0.9)
    b = random_batch(n=6)
    rows = np.arange(6)
    _, grad_q, _ = agent.loss_gradient(b)
    agent.q_network.backward(grad_q)
    analytic = {k: g.copy() for k, g in agent.q_network.gradients().items()}

    y_fixed = agent.td_targets(b.rewards, b.next_obs, b.terminated)

    def semi_gradient_cost():  # the lecture's: the label y does not move with theta
        q = agent.q_network.forward(b.obs)[rows, b.actions]
        return 0.5 * np.mean((y_fixed - q) ** 2)

    def full_gradient_cost():  # the mistake: y recomputed from the same weights theta
        q = agent.q_network.forward(b.obs)[rows, b.actions]
        y = b.rewards + 0.9 * agent.q_network.forward(b.next_obs).max(axis=1)
        return 0.5 * np.mean((y - q) ** 2)

    params = agent.q_network.parameters()
    semi = numeric_gradient(semi_gradient_cost, params)
    full = numeric_gradient(full_gradient_cost, params)
    for name in params:
        assert relative_error(analytic[name], semi[name]) < 1e-6, name
    assert max(relative_error(analytic[n], full[n]) for n in params) > 1e-2


def test_an_update_lowers_the_loss_on_its_batch():
    agent = small_agent(lr=1e-2, batch_size=16, optimizer="rmsprop")
    b = random_batch(n=16)
    before = agent.loss_gradient(b)[0]
    for _ in range(20):
        loss, grad_q, _ = agent.loss_gradient(b)
        agent.q_network.backward(grad_q, input_grad=False)
        agent.optimizer.step(agent.q_network.parameters(), agent.q_network.gradients())
    assert agent.loss_gradient(b)[0] < 0.5 * before


# -- the target network -------------------------------------------------------------------
def fill(agent, n, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        logs = agent.observe(
            rng.normal(size=3),
            int(rng.integers(4)),
            float(rng.normal()),
            rng.normal(size=3),
            bool(rng.random() < 0.1),
            False,
        )
    return logs


def params_of(net):
    return {k: v.copy() for k, v in net.parameters().items()}


def test_target_network_is_frozen_between_hard_syncs():
    agent = small_agent(batch_size=4, learning_starts=4, target_update_interval=25)
    fill(agent, 26)  # first sync at step 25
    frozen, online = params_of(agent.target_network), params_of(agent.q_network)
    fill(agent, 23, seed=1)  # steps 27..49: no sync
    assert agent.updates == 49 - 4 + 1
    for name, p in agent.target_network.parameters().items():
        np.testing.assert_array_equal(p, frozen[name])
        assert not np.allclose(agent.q_network.parameters()[name], online[name])
    fill(agent, 1, seed=2)  # step 50: theta^- <- theta
    for name, p in agent.target_network.parameters().items():
        np.testing.assert_array_equal(p, agent.q_network.parameters()[name])


def test_soft_target_update():
    agent = small_agent(batch_size=4, learning_starts=4, target_update_interval=10, tau=0.1)
    fill(agent, 9)
    before = params_of(agent.target_network)
    fill(agent, 1, seed=1)  # step 10: Polyak averaging
    for name, p in agent.target_network.parameters().items():
        expected = 0.1 * agent.q_network.parameters()[name] + 0.9 * before[name]
        np.testing.assert_allclose(p, expected)


def test_learning_starts_and_train_freq():
    agent = small_agent(batch_size=4, learning_starts=10, train_freq=3, gradient_steps=2)
    assert fill(agent, 9) == {} and agent.updates == 0
    assert set(fill(agent, 3)) == {"loss", "td_error", "q"}  # steps 10..12: trains at 12
    assert agent.updates == 2


# -- acting and exploration ---------------------------------------------------------------
def test_epsilon_decays_linearly_and_greedy_acts_by_argmax():
    agent = small_agent(
        epsilon_start=1.0, epsilon_end=0.1, exploration_steps=100, learning_starts=10**6
    )
    fill(agent, 50)
    assert agent.epsilon == pytest.approx(0.55)
    fill(agent, 100)
    assert agent.epsilon == pytest.approx(0.1)
    obs = np.random.default_rng(3).normal(size=(20, 3))
    greedy = [agent.act(o, explore=False) for o in obs]
    np.testing.assert_array_equal(greedy, agent.q_values(obs).argmax(axis=1))


def test_actions_respect_the_start_of_the_discrete_space():
    agent = DQN(OBS, Discrete(3, start=-1), hidden=(4,), seed=0, learning_starts=10**6)
    actions = {agent.act(np.zeros(3)) for _ in range(200)}
    assert actions == {-1, 0, 1}
    agent.observe(np.zeros(3), -1, 0.0, np.zeros(3), False, False)
    assert agent.buffer.actions[0] == 0  # stored as the index of the Q-network's output


def test_same_seed_same_agent():
    runs = []
    for _ in range(2):
        agent = small_agent(batch_size=4, learning_starts=4)
        fill(agent, 40)
        runs.append((params_of(agent.q_network), [agent.act(np.ones(3)) for _ in range(20)]))
    for name in runs[0][0]:
        np.testing.assert_array_equal(runs[0][0][name], runs[1][0][name])
    assert runs[0][1] == runs[1][1]


# -- errors -------------------------------------------------------------------------------
def test_continuous_actions_are_rejected():
    with pytest.raises(TypeError, match=r"DQN needs a Discrete action space .*got Box\("):
        DQN(OBS, Box(-1.0, 1.0, shape=(2,)))


def test_image_observations_are_rejected():
    with pytest.raises(TypeError, match=r"Box observation space of shape \(n_features,\)"):
        DQN(Box(0, 255, shape=(8, 8)), ACTIONS)


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"lr": 0}, r"^lr: expected a number > 0, got 0.0$"),
        ({"gamma": 1.5}, r"^gamma: expected a number in \[0, 1\], got 1.5$"),
        ({"gamma": "0.9"}, r"^gamma: expected a number in \[0, 1\], got str '0.9'$"),
        ({"tau": 0.0}, r"^tau: expected a number in \(0, 1\], got 0.0$"),
        ({"batch_size": 0}, r"^batch_size: expected an int >= 1, got 0$"),
        ({"hidden": (64, -1)}, r"^hidden: expected a tuple of ints >= 1, got tuple \(64, -1\)$"),
        ({"loss": "l1"}, r"^loss: expected one of 'mse', 'huber', got str 'l1'$"),
        ({"optimizer": "sgd"}, r"^optimizer: expected one of 'adam', 'rmsprop', got str 'sgd'$"),
        ({"dtype": "float16"}, r"^dtype: expected one of 'float32', 'float64', got str 'float16'$"),
        ({"learning_starts": -1}, r"^learning_starts: expected an int >= 0, got -1$"),
        (
            {"buffer_size": 10, "batch_size": 64},
            r"^batch_size: expected an int <= buffer_size = 10, got 64$",
        ),
    ],
)
def test_bad_hyperparameters(kw, message):
    with pytest.raises(ValueError, match=message):
        DQN(OBS, ACTIONS, **kw)


def test_unknown_hyperparameter():
    with pytest.raises(TypeError, match=r"unknown DQN hyper-parameter\(s\) \['learning_rate'\]"):
        DQN(OBS, ACTIONS, learning_rate=1e-3)


def test_wrong_observation_shape():
    agent = small_agent(epsilon_start=0.0, epsilon_end=0.0)
    with pytest.raises(
        ValueError,
        match=r"^obs: expected an array of shape \(3,\), got shape "
        r"\(4,\)$",
    ):
        agent.act(np.zeros(4))


# -- files --------------------------------------------------------------------------------
def test_save_and_load(tmp_path):
    agent = small_agent(batch_size=4, learning_starts=4, double=True, dtype="float32")
    fill(agent, 30)
    agent.save(tmp_path / "dqn.npz")
    loaded = DQN.load(tmp_path / "dqn.npz")
    assert loaded.config == agent.config and loaded.steps == 30
    assert loaded.epsilon == agent.epsilon
    obs = np.random.default_rng(0).normal(size=(10, 3))
    np.testing.assert_array_equal(loaded.q_values(obs), agent.q_values(obs))
    np.testing.assert_array_equal(
        loaded.target_network.forward(obs.astype(np.float32)),
        agent.target_network.forward(obs.astype(np.float32)),
    )


# -- learning -----------------------------------------------------------------------------
def assert_losses_finite(history):
    """Episodes without a gradient step log NaN; every other one must be finite."""
    loss = history.metrics["loss"]
    reported = loss[~np.isnan(loss)]
    assert reported.size > 0 and np.isfinite(reported).all()


def test_learns_cartpole():
    """The default job, seed 0: a greedy mean return >= 195 over 100 unseen episodes.

    ``train_dqn`` evaluates every 1,000 steps and stops once 100 episodes confirm the
    threshold 475, within 50,000 steps; its final evaluation uses start states that no
    training or periodic evaluation episode saw.
    """
    from tinyrl.agents.run import train_dqn

    run = train_dqn("CartPole-v1", seed=0, verbose=0)
    assert run.evaluation.mean >= 195, (run.summary("CartPole-v1"), run.history.eval_returns)
    assert len(run.evaluation.returns) == 100
    assert_losses_finite(run.history)


def test_trains_on_gymnasium_cartpole():
    gym = pytest.importorskip("gymnasium")
    env = gym.make("CartPole-v1")
    agent = DQN(
        env.observation_space,
        env.action_space,
        seed=0,
        hidden=(32,),
        learning_starts=200,
        train_freq=4,
        gradient_steps=2,
    )
    history = train(env, agent, total_steps=2_000, seed=0, verbose=0)
    assert agent.updates == 2 * ((2_000 - 200) // 4 + 1)  # a round at every 4th step from 200
    assert_losses_finite(history)
    assert evaluate(env, agent, n_episodes=2).returns.min() >= 1


# -- the job of `tinyrl train dqn` --------------------------------------------------------
def test_train_dqn_saves_a_model_that_acts_the_same(tmp_path):
    from tinyrl.agents.run import train_dqn

    run = train_dqn(
        "CartPole-v1",
        steps=600,
        seed=0,
        out=tmp_path,
        verbose=0,
        eval_every=300,
        final_episodes=5,
        hidden=(16,),
        learning_starts=300,
    )
    assert run.model_path == tmp_path / "model.npz" and run.model_path.exists()
    assert run.history.total_steps == 600 and len(run.history.eval_returns) == 2  # every 300
    assert run.threshold == 475 and run.solved == (run.evaluation.mean >= 475)
    assert run.summary("CartPole-v1").startswith("CartPole-v1: mean return ")
    loaded = DQN.load(run.model_path)
    obs = np.random.default_rng(0).normal(size=(50, 4))
    np.testing.assert_array_equal(loaded.q_values(obs), run.agent.q_values(obs))


def test_cli_train_writes_model_and_curve(tmp_path, capsys):
    from tinyrl.cli import main

    assert (
        main(["train", "dqn", "CartPole-v1", "--steps", "300", "--out", str(tmp_path), "--quiet"])
        == 0
    )
    assert (tmp_path / "model.npz").exists() and (tmp_path / "learning_curve.png").exists()
    assert "greedy episodes after 300 steps" in capsys.readouterr().out


# -- the plain functions the class calls ------------------------------------------------
def test_td_target_formula_and_its_double_variant():
    r = np.array([1.0, 2.0, -1.0])
    q_next = np.array([[0.0, 3.0], [1.0, -2.0], [5.0, 4.0]])
    online = np.array([[9.0, 0.0], [0.0, 9.0], [0.0, 1.0]])  # picks a' = 0, 1, 1
    done = np.array([False, False, True])  # truncated is not done
    np.testing.assert_array_equal(dqn_module.td_target(r, q_next, done, 0.5), [2.5, 2.5, -1.0])
    np.testing.assert_array_equal(
        dqn_module.double_td_target(r, q_next, online, done, 0.5), [1.0, 1.0, -1.0]
    )


def test_q_loss_gradient_formulas():
    q = np.array([[1.0, 5.0], [0.0, -3.0]])
    actions, y = np.array([1, 0]), np.array([2.0, 0.5])  # delta = 3, -0.5
    loss, grad = dqn_module.q_loss_gradient(q, actions, y)
    assert loss == pytest.approx((9 + 0.25) / 4)
    np.testing.assert_allclose(grad, [[0.0, 1.5], [-0.25, 0.0]])
    loss, grad = dqn_module.q_loss_gradient(q, actions, y, "huber")
    assert loss == pytest.approx((3 - 0.5 + 0.125) / 2)
    np.testing.assert_allclose(grad, [[0.0, 0.5], [-0.25, 0.0]])
    with pytest.raises(ValueError, match="^loss: expected one of 'mse', 'huber'"):
        dqn_module.q_loss_gradient(q, actions, y, "l1")


def test_the_class_calls_the_plain_functions():
    agent = small_agent(double=True, loss="huber", gamma=0.9)
    perturb_weights(agent.target_network)
    b = random_batch(n=8)
    y = dqn_module.double_td_target(
        b.rewards,
        agent.target_network.forward(b.next_obs),
        agent.q_network.forward(b.next_obs),
        b.terminated,
        0.9,
    )
    np.testing.assert_array_equal(agent.td_targets(b.rewards, b.next_obs, b.terminated), y)
    loss, grad = dqn_module.q_loss_gradient(agent.q_network.forward(b.obs), b.actions, y, "huber")
    got = agent.loss_gradient(b)
    assert got[0] == loss
    np.testing.assert_array_equal(got[1], grad)


def test_lecture_preset_is_one_update_per_step_and_a_hard_copy_every_c_steps():
    c = DQNConfig.lecture(target_update_interval=20)
    assert (c.train_freq, c.gradient_steps, c.tau, c.double, c.loss, c.max_grad_norm) == (
        1,
        1,
        1.0,
        False,
        "mse",
        None,
    )
    assert DQNConfig() != DQNConfig.lecture() and DQNConfig().double  # defaults stay tuned
    agent = DQN(OBS, ACTIONS, config=c, hidden=(8,), batch_size=4, learning_starts=4, seed=0)
    fill(agent, 19)
    assert agent.updates == 16
    assert not np.array_equal(
        agent.target_network.parameters()["dense0.W"], agent.q_network.parameters()["dense0.W"]
    )
    fill(agent, 1, seed=1)  # step 20: theta^- <- theta
    for name, p in agent.target_network.parameters().items():
        np.testing.assert_array_equal(p, agent.q_network.parameters()[name])


# -- bad transitions --------------------------------------------------------------------
@pytest.mark.parametrize(
    "action, match",
    [
        (-1, r"^action: expected an int in \[0, 3\], got -1$"),  # used to train action 3
        (4, r"^action: expected an int in \[0, 3\], got 4$"),  # used to crash later
        (2.7, r"^action: expected an int in \[0, 3\], got float 2.7$"),
        (True, "got bool True"),
    ],
)
def test_actions_outside_the_space_are_refused_at_observe(action, match):
    agent = small_agent()
    with pytest.raises(ValueError, match=match):
        agent.observe(np.zeros(3), action, 0.0, np.zeros(3), False, False)
    assert len(agent.buffer) == 0 and agent.steps == 0
    agent.observe(np.zeros(3), np.int64(3), 0.0, np.zeros(3), False, False)  # numpy ints pass
    assert agent.buffer.actions[0] == 3


@pytest.mark.parametrize(
    "where, match",
    [
        ("obs", r"^obs: expected finite values, got nan at index 1$"),
        ("next_obs", r"^next_obs: expected finite values, got inf at index 1$"),
        ("reward", r"^reward: expected a finite number, got nan$"),
    ],
)
def test_non_finite_transitions_are_refused_before_they_reach_the_weights(where, match):
    agent = small_agent(batch_size=2, learning_starts=2)
    fill(agent, 3)
    before = params_of(agent.q_network)
    obs, next_obs, reward = np.zeros(3), np.zeros(3), 0.0
    if where == "obs":
        obs[1] = np.nan
    elif where == "next_obs":
        next_obs[1] = np.inf
    else:
        reward = float("nan")
    with pytest.raises(ValueError, match=match):
        agent.observe(obs, 0, reward, next_obs, False, False)
    fill(agent, 2)
    assert all(np.isfinite(p).all() for p in agent.q_network.parameters().values())
    assert any(not np.array_equal(p, before[k]) for k, p in agent.q_network.parameters().items())


# -- bad files --------------------------------------------------------------------------
def _bad_files(tmp_path):
    """A good file, then one bad file of each kind, as (name, path)."""
    agent = small_agent()
    agent.save(tmp_path / "good.npz")
    good = (tmp_path / "good.npz").read_bytes()
    (tmp_path / "truncated.npz").write_bytes(good[: len(good) // 2])
    (tmp_path / "garbage.npz").write_bytes(b"this is not an npz file" * 10)
    (tmp_path / "empty.npz").write_bytes(b"")
    np.savez(tmp_path / "pickle.npz", __dqn__=np.array([{"a": 1}], dtype=object))
    with np.load(tmp_path / "good.npz") as data:
        arrays = dict(data)
    np.savez(tmp_path / "json.npz", **{**arrays, "__dqn__": np.array("{not json")})
    meta = json.loads(str(arrays["__dqn__"]))
    meta["config"]["learning_rate"] = 1.0
    np.savez(tmp_path / "field.npz", **{**arrays, "__dqn__": np.array(json.dumps(meta))})
    nan = {k: (np.full_like(v, np.nan) if k.startswith("q/") else v) for k, v in arrays.items()}
    np.savez(tmp_path / "nan.npz", **nan)
    return ["truncated", "garbage", "empty", "pickle", "json", "field", "nan"]


def test_load_refuses_bad_files_with_one_clear_error(tmp_path):
    for name in _bad_files(tmp_path):
        path = tmp_path / f"{name}.npz"
        with pytest.raises(ValueError) as info:
            DQN.load(path)
        assert str(path) in str(info.value), (name, str(info.value))
    with pytest.raises(
        ValueError,
        match=r"nan.npz\['q/dense0.W'\]: expected finite values, got "
        r"nan at index \(0, 0\)$",
    ):
        DQN.load(tmp_path / "nan.npz")
    with pytest.raises(FileNotFoundError):
        DQN.load(tmp_path / "missing.npz")
    assert DQN.load(tmp_path / "good.npz").steps == 0


# -- review of issue 12: flags, seeds, observations, files, config --------------------------
@pytest.mark.parametrize("name", ["terminated", "truncated"])
@pytest.mark.parametrize("flag", ["False", None, 0, 1.0], ids=repr)
def test_flags_must_be_bools(name, flag):
    agent = small_agent()
    flags = {"terminated": False, "truncated": False, name: flag}
    with pytest.raises(ValueError, match=rf"^{name}: expected a bool \(True or False\), got "):
        agent.observe(np.zeros(3), 0, 1.0, np.zeros(3), **flags)  # "False" was terminal
    assert len(agent.buffer) == 0 and agent.steps == 0


def test_a_bool_reward_is_refused():
    agent = small_agent()
    with pytest.raises(ValueError, match=r"^reward: expected a finite number, got bool True$"):
        agent.observe(np.zeros(3), 0, True, np.zeros(3), False, False)  # bool is no number


@pytest.mark.parametrize("seed", [-1, 1.5, "0", True], ids=repr)
def test_seed_is_checked(seed):
    with pytest.raises(ValueError, match=r"^seed: expected an int >= 0 or None, got "):
        small_agent(seed=seed)


@pytest.mark.parametrize("explore", [True, False])
@pytest.mark.parametrize(
    "obs, match",
    [
        (np.zeros(4), r"^obs: expected an array of shape \(3,\), got shape \(4,\)$"),
        ("garbage", r"^obs: expected an array of shape \(3,\), got shape \(\)$"),
        (np.array([0.0, np.nan, 0.0]), r"^obs: expected finite values, got nan at index 1$"),
        (np.array([np.inf, 0.0, 0.0]), r"^obs: expected finite values, got inf at index 0$"),
    ],
    ids=["shape", "str", "nan", "inf"],
)
def test_act_checks_obs_also_while_exploring(obs, match, explore):
    agent = small_agent()  # epsilon = 1: every exploring act is random
    with pytest.raises(ValueError, match=match):
        agent.act(obs, explore=explore)  # exploring used to return an action; greedy 0 on NaN


def test_act_on_huge_finite_obs_is_not_refused():
    agent = small_agent(epsilon_start=0.0, epsilon_end=0.0)
    assert agent.act(np.array([1e200, 1e200, 0.0])) in range(4)  # the dot product overflows


def _resaved(tmp_path, change):
    """A good agent file with its metadata changed by ``change(meta)``."""
    small_agent().save(tmp_path / "good.npz")
    with np.load(tmp_path / "good.npz") as data:
        arrays = dict(data)
    meta = json.loads(str(arrays["__dqn__"]))
    change(meta)
    path = tmp_path / "bad.npz"
    np.savez(path, **{**arrays, "__dqn__": np.array(json.dumps(meta))})
    return path


@pytest.mark.parametrize("field", ["steps", "updates"])
@pytest.mark.parametrize("value", ["abc", -5, 1.5, None, True], ids=repr)
def test_load_refuses_bad_step_counts_naming_the_file(tmp_path, field, value):
    path = _resaved(tmp_path, lambda meta: meta.update({field: value}))
    with pytest.raises(ValueError, match=rf"^{path}: expected a DQN .*{field}: expected an int"):
        DQN.load(path)  # -5 used to load with epsilon 1.0006, "abc" to fail without the file


@pytest.mark.parametrize(
    "field, value, match",
    [
        ("hidden", [10**7, 10**7], r"q/: expected weights of the shapes"),
        ("hidden", [8, 8], r"q/: expected weights of the shapes"),
        ("buffer_size", 10**13, r"capacity: expected an int <="),
    ],
    ids=["huge-hidden", "other-hidden", "huge-buffer"],
)
def test_load_refuses_sizes_in_the_metadata_before_building(tmp_path, field, value, match):
    path = _resaved(tmp_path, lambda meta: meta["config"].update({field: value}))
    with pytest.raises(ValueError, match=rf"^{path}: expected a DQN .*{match}"):
        DQN.load(path)  # used to be a MemoryError, before any weight was compared


def test_load_refuses_a_huge_action_count_before_building(tmp_path):
    path = _resaved(tmp_path, lambda meta: meta.update({"n_actions": 10**12}))
    with pytest.raises(ValueError, match=rf"^{path}: expected a DQN .*q/: expected weights"):
        DQN.load(path)


@pytest.mark.parametrize("value", ["False", "no", 0.5, 0, None], ids=repr)
def test_double_must_be_a_bool(value):
    with pytest.raises(ValueError, match=r"^double: expected a bool \(True or False\), got "):
        DQNConfig(double=value)  # DQNConfig(double="False").double used to be True
    assert DQNConfig(double=np.bool_(False)).double is False


def test_hidden_may_be_any_int_sequence_and_dtype_a_numpy_dtype():
    assert DQNConfig(hidden=np.array([64, 32])).hidden == (64, 32)
    assert all(type(h) is int for h in DQNConfig(hidden=np.array([64])).hidden)
    assert DQNConfig(hidden=[16]).hidden == DQNConfig(hidden=16).hidden == (16,)
    assert DQNConfig(dtype=np.dtype("float64")).dtype == DQNConfig(dtype=np.float64).dtype
    with pytest.raises(ValueError, match=r"^hidden: expected a tuple of ints >= 1, got "):
        DQNConfig(hidden=np.array([64.0, 32.0]))
    with pytest.raises(ValueError, match=r"^dtype: expected one of 'float32', 'float64', got "):
        DQNConfig(dtype=np.array([1]))  # used to be a raw TypeError of numpy's


def test_module_docstring_tells_what_the_lecture_preset_does():
    doc = " ".join(dqn_module.__doc__.split())
    c = DQNConfig.lecture()
    assert "is exactly this" not in doc  # the preset trains with Adam, not theta - lr * grad
    assert c.optimizer == "adam" and "Adam" in doc
    assert c.learning_starts > 0 and "learning_starts" in doc
    assert c.reward_clip == 1.0 and "clip(r, -1, 1)" in doc  # seeds/002: reward clipping


def test_reward_clip_comment_agrees_with_the_lecture_preset():
    import inspect

    import tinyrl.agents.dqn_config as config_module

    line = next(
        s for s in inspect.getsource(config_module).splitlines() if s.strip().startswith("reward_")
    )
    assert "lecture(): c=1" in line and DQNConfig.lecture().reward_clip == 1.0
