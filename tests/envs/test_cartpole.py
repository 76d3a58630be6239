"""CartPole against gymnasium's CartPole-v1 (the reference), plus its own rules and errors."""

import numpy as np
import pytest

from tinyrl.envs import CartPole, ResetNeeded, make

gymnasium = pytest.importorskip("gymnasium")


def _episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    trace = [obs]
    for t, action in enumerate(actions):
        obs, reward, terminated, truncated, _ = env.step(int(action))
        trace.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            return trace, t
    return trace, None


@pytest.mark.parametrize("policy", ["random", "alternate"])
def test_matches_gymnasium_cartpole_v1_over_many_seeds(policy):
    ends = set()
    for seed in range(100):
        rng = np.random.default_rng(1000 + seed)
        actions = rng.integers(2, size=500) if policy == "random" else np.arange(500) // 4 % 2
        ours, end = _episode(make("CartPole-v1"), seed, actions)
        theirs, their_end = _episode(gymnasium.make("CartPole-v1"), seed, actions)
        assert end == their_end, f"seed {seed}: episode ends at {end}, gymnasium's at {their_end}"
        assert np.array_equal(ours[0], theirs[0]) and ours[0].dtype == theirs[0].dtype
        for (o, r, te, tr), (go, gr, gte, gtr) in zip(ours[1:], theirs[1:]):
            assert np.array_equal(o, go) and (r, te, tr) == (gr, gte, gtr), f"seed {seed}"
        ends.add(end)
    assert len(ends) > 5  # the episodes really differ from seed to seed


def test_reset_draws_like_gymnasium_and_options_bounds():
    env = CartPole()
    obs, _ = env.reset(seed=7)
    expected = np.random.default_rng(7).uniform(-0.05, 0.05, size=4).astype(np.float32)
    assert np.array_equal(obs, expected)
    obs, _ = env.reset(seed=123, options={"low": -0.1, "high": 0.1})
    ref, _ = gymnasium.make("CartPole-v1").reset(seed=123, options={"low": -0.1, "high": 0.1})
    assert np.array_equal(obs, ref)


def test_time_limit_500_and_reward_threshold():
    env = make("CartPole-v1")
    assert env.spec.max_episode_steps == 500 and env.spec.reward_threshold == 475.0
    obs, _ = env.reset(seed=0)
    for t in range(500):  # a hand-made controller keeps the pole up
        action = int(obs[2] + 0.5 * obs[3] + 0.01 * obs[0] + 0.1 * obs[1] > 0)
        obs, _, terminated, truncated, _ = env.step(action)
        assert not terminated
    assert truncated and t == 499
    with pytest.raises(ResetNeeded, match="truncated after 500 steps"):
        env.step(0)


def test_sutton_barto_reward_and_fresh_arrays():
    env = CartPole(sutton_barto_reward=True)
    obs0, _ = env.reset(seed=0)
    rewards = []
    while True:
        obs, reward, terminated, _, _ = env.step(1)
        assert obs is not obs0
        obs0 = obs
        rewards.append(reward)
        if terminated:
            break
    assert rewards[-1] == -1.0 and set(rewards[:-1]) == {0.0}


def test_bad_actions_and_steps_outside_an_episode():
    env = CartPole()
    with pytest.raises(ResetNeeded, match="reset"):
        env.step(0)
    env.reset(seed=0)
    for bad in (2, -1, 0.5, "left", np.array([1])):
        with pytest.raises(
            ValueError,
            match=r"action: expected an action in the action space "
            r"Discrete\(2\), got",
        ):
            env.step(bad)
    env.step(np.int64(1))  # NumPy integers are fine
    while not env.step(1)[2]:
        pass
    with pytest.raises(ResetNeeded, match="episode has ended"):
        env.step(1)


def test_rgb_frame_shows_the_pole_leaning():
    env = CartPole(render_mode="rgb_array")
    env.reset(seed=0)
    env.state = np.array([0.0, 0.0, 0.0, 0.0])
    upright = env.render()
    env.state = np.array([0.0, 0.0, 0.2, 0.0])
    leaning = env.render()
    assert upright.shape == (400, 600, 3) and upright.dtype == np.uint8
    pole = np.array([202, 152, 101])
    cols_up = np.nonzero((upright == pole).all(-1))[1]
    cols_lean = np.nonzero((leaning == pole).all(-1))[1]
    assert abs(cols_up.mean() - 300) < 2  # centred above the cart
    assert cols_lean.mean() > cols_up.mean() + 5  # positive theta leans right
    assert CartPole().render() is None
