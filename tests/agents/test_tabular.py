"""Q-learning, SARSA, Expected SARSA: the update by hand, terminated vs truncated, errors."""

import doctest

import gymnasium as gym
import numpy as np
import pytest

from tinyrl.agents import (
    Boltzmann,
    EpsilonGreedy,
    ExpectedSarsa,
    LogDecay,
    Polynomial,
    QLearning,
    Sarsa,
    tabular as tabular_module,
)

DISCRETE_3 = gym.spaces.Discrete(3)
DISCRETE_2 = gym.spaces.Discrete(2)


def _agent(cls=QLearning, **kwargs):
    kwargs = {"alpha": 0.5, "gamma": 0.9, "seed": 0, **kwargs}
    agent = cls(DISCRETE_3, DISCRETE_2, **kwargs)
    agent.Q[:] = [[0.0, 1.0], [2.0, 4.0], [-1.0, 3.0]]
    return agent


@pytest.mark.parametrize("cls", [QLearning, Sarsa, ExpectedSarsa])
def test_terminated_does_not_bootstrap(cls):
    agent = _agent(cls)
    logs = agent.observe(0, 1, 2.0, 1, terminated=True, truncated=False)
    assert agent.Q[0, 1] == 1.0 + 0.5 * (2.0 - 1.0)  # target = r
    assert logs == {"td_error": 1.0}


def test_q_learning_bootstraps_on_max_also_when_truncated():
    for truncated in (False, True):
        agent = _agent()
        agent.observe(0, 0, 1.0, 1, terminated=False, truncated=truncated)
        target = 1.0 + 0.9 * 4.0  # r + gamma * max_a' Q(s', a')
        assert agent.Q[0, 0] == pytest.approx(0.5 * target)


def test_sarsa_bootstraps_on_the_action_it_then_takes():
    agent = _agent(Sarsa, epsilon=0.5)
    for _ in range(30):
        q_before = agent.Q.copy()
        agent.observe(0, 1, 0.0, 2, terminated=False, truncated=False)
        a_next = agent.act(2)
        target = 0.9 * q_before[2, a_next]
        assert agent.Q[0, 1] == pytest.approx(q_before[0, 1] + 0.5 * (target - q_before[0, 1]))
        agent.Q[:] = q_before


def test_sarsa_truncated_bootstraps_but_does_not_carry_the_action_over():
    agent = _agent(Sarsa, epsilon=0.0)
    agent.observe(0, 0, 0.0, 1, terminated=False, truncated=True)
    assert agent.Q[0, 0] == pytest.approx(0.5 * 0.9 * 4.0)  # greedy a' = 1 in state 1
    assert agent._pending is None and agent.episodes == 1


def test_expected_sarsa_uses_the_policy_expectation():
    agent = _agent(ExpectedSarsa, epsilon=0.2)
    agent.observe(0, 0, 0.0, 2, terminated=False, truncated=False)
    value = 0.1 * -1.0 + 0.9 * 3.0  # pi = (0.1, 0.9) in state 2
    assert agent.Q[0, 0] == pytest.approx(0.5 * 0.9 * value)


def test_alpha_and_epsilon_schedules_decay_per_episode_or_step():
    schedule = LogDecay(min_value=0.1, decay=2)
    per_episode = _agent(alpha=schedule, epsilon=schedule)
    per_step = _agent(alpha=schedule, epsilon=schedule, decay_per="step")
    for agent in (per_episode, per_step):
        for _ in range(3):
            agent.observe(0, 0, 0.0, 1, terminated=False, truncated=False)
        agent.observe(0, 0, 0.0, 1, terminated=True, truncated=False)
    assert per_episode.episodes == 1 and per_episode.epsilon == schedule(1)
    assert per_step.steps == 4 and per_step.epsilon == schedule(4)
    assert per_step._alpha == schedule(4)


def test_per_visit_step_size_counts_updates_of_each_pair():
    agent = _agent(alpha=Polynomial(power=1.0), decay_per="visit")
    agent.Q[:] = 0.0
    targets = [1.0, 2.0, 6.0]
    for r in targets:  # alpha = 1/n: Q(s, a) is the running mean of its targets
        agent.observe(0, 1, r, 1, terminated=True, truncated=False)
    assert agent.Q[0, 1] == pytest.approx(np.mean(targets))
    assert agent.visits[0, 1] == 3 and agent.visits.sum() == 3
    agent.observe(2, 0, 5.0, 1, terminated=True, truncated=False)
    assert agent.Q[2, 0] == 5.0  # first update of this pair: alpha = 1


def test_greedy_act_breaks_ties_at_random_but_reproducibly():
    agents = [QLearning(DISCRETE_3, DISCRETE_2, seed=1) for _ in range(2)]
    runs = [[a.act(0, explore=False) for _ in range(40)] for a in agents]
    assert runs[0] == runs[1] and set(runs[0]) == {0, 1}


def test_boltzmann_agent_reports_its_temperature():
    agent = _agent(exploration=Boltzmann(0.7))
    assert agent.epsilon == 0.7
    assert agent.act(1) in (0, 1)


def test_greedy_policy_values_and_start_offsets():
    agent = QLearning(gym.spaces.Discrete(3, start=10), gym.spaces.Discrete(2, start=-1), seed=0)
    agent.Q[:] = [[0.0, 1.0], [2.0, 4.0], [5.0, 3.0]]
    assert agent.greedy_policy().tolist() == [0, 0, -1]
    assert agent.values().tolist() == [1.0, 4.0, 5.0]
    assert agent.act(12, explore=False) == -1
    agent.observe(12, -1, 1.0, 10, terminated=True, truncated=False)
    assert agent.Q[2, 0] == pytest.approx(5.0 + 0.1 * (1.0 - 5.0))


def test_box_observations_say_to_discretize():
    box = gym.make("CartPole-v1").observation_space
    with pytest.raises(TypeError, match="wrap the env in tinyrl.envs.DiscretizeObservation"):
        QLearning(box, DISCRETE_2)
    with pytest.raises(TypeError, match="needs a Discrete action_space"):
        Sarsa(DISCRETE_3, gym.spaces.Box(-1, 1, (1,)))
    with pytest.raises(TypeError, match="needs a Discrete observation_space"):
        QLearning(gym.spaces.MultiDiscrete([2, 3]), DISCRETE_2)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"alpha": 1.5}, r"^alpha: expected a number in \[0, 1\], got 1.5$"),
        ({"alpha": -0.1}, r"^alpha: expected a number in \[0, 1\], got -0.1$"),
        ({"epsilon": 1.01}, r"^epsilon: expected a number in \[0, 1\], got 1.01$"),
        ({"gamma": 1.2}, r"^gamma: expected a number in \[0, 1\], got 1.2$"),
        ({"gamma": True}, r"^gamma: expected a number in \[0, 1\], got bool True$"),
        (
            {"decay_per": "epoch"},
            r"^decay_per: expected one of 'episode', 'step', 'visit', got str",
        ),
        ({"epsilon": 0.1, "exploration": Boltzmann(1.0)}, "give epsilon or exploration, not both"),
    ],
)
def test_bad_hyper_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        QLearning(DISCRETE_3, DISCRETE_2, **kwargs)


def test_bad_inputs_at_run_time():
    agent = _agent()
    with pytest.raises(ValueError, match=r"^obs: expected an int in \[0, 2\], got 3$"):
        agent.act(3)
    with pytest.raises(TypeError, match="^exploration: expected EpsilonGreedy or Boltzmann, got"):
        QLearning(DISCRETE_3, DISCRETE_2, exploration="greedy")
    assert isinstance(QLearning(DISCRETE_3, DISCRETE_2).exploration, EpsilonGreedy)


def test_docstring_examples():
    result = doctest.testmod(tabular_module)
    assert result.attempted > 0 and result.failed == 0


def test_schedule_lookup_agrees_with_the_schedule_for_long_runs():
    from tinyrl.agents._lookup import ScheduleLookup as _Lookup

    schedule = LogDecay(min_value=0.01, decay=30)
    lookup = _Lookup(schedule)
    for t in [0, 5, 1023, 1024, 9000, 3, 50_000, 2**20 - 1, 2**20, 2**20 + 7, 3 * 2**20, 7]:
        assert lookup(t) == pytest.approx(schedule(t), rel=1e-14)
    assert lookup.table.size == _Lookup.MAX_TABLE and lookup.window.size == _Lookup.WINDOW


# -- the plain update functions the classes call ----------------------------------------
def test_the_three_update_functions_by_hand():
    Q = np.array([[0.0, 1.0], [2.0, 4.0]])
    delta = tabular_module.q_learning_update(Q, 0, 0, 1.0, 1, False, 0.5, 0.9)
    assert delta == 1.0 + 0.9 * 4.0 and Q[0, 0] == 0.5 * delta  # max_a' Q(s', a') = 4
    Q = np.array([[0.0, 1.0], [2.0, 4.0]])
    tabular_module.sarsa_update(Q, 0, 0, 1.0, 1, 0, False, 0.5, 0.9)
    assert Q[0, 0] == 0.5 * (1.0 + 0.9 * 2.0)  # Q(s', a' = 0) = 2
    Q = np.array([[0.0, 1.0], [2.0, 4.0]])
    tabular_module.expected_sarsa_update(Q, 0, 0, 1.0, 1, np.array([0.25, 0.75]), False, 0.5, 0.9)
    assert Q[0, 0] == 0.5 * (1.0 + 0.9 * 3.5)  # 0.25 * 2 + 0.75 * 4
    for update, extra in (
        (tabular_module.q_learning_update, ()),
        (tabular_module.sarsa_update, (1,)),
        (tabular_module.expected_sarsa_update, (np.array([0.5, 0.5]),)),
    ):
        Q = np.array([[0.0, 1.0], [2.0, 4.0]])
        update(Q, 0, 1, 2.0, 1, *extra, True, 0.5, 0.9)
        assert Q[0, 1] == 1.0 + 0.5 * (2.0 - 1.0)  # terminated: target = r


def test_q_learning_agent_is_the_function_step_by_step():
    rng = np.random.default_rng(0)
    agent = _agent(epsilon=0.3)
    Q = agent.Q.copy()
    for _ in range(30):
        s, a, s2 = (int(x) for x in rng.integers(0, (3, 2, 3)))
        r, done = float(rng.normal()), bool(rng.random() < 0.3)
        agent.observe(s, a, r, s2, terminated=done, truncated=False)
        tabular_module.q_learning_update(Q, s, a, r, s2, done, 0.5, 0.9)
        np.testing.assert_array_equal(agent.Q, Q)


@pytest.mark.parametrize(
    "call, match",
    [
        (
            lambda agent: agent.observe(0, -1, 1.0, 1, False, False),  # used to update Q[0, 1]
            r"^action: expected an int in \[0, 1\], got -1$",
        ),
        (
            lambda agent: agent.observe(0, 2, 1.0, 1, False, False),
            r"^action: expected an int in \[0, 1\], got 2$",
        ),
        (
            lambda agent: agent.observe(0, 1.0, 1.0, 1, False, False),
            r"^action: expected an int in \[0, 1\], got float 1.0$",
        ),
        (
            lambda agent: agent.observe(-1, 0, 1.0, 1, False, False),  # used to update Q[2, 0]
            r"^obs: expected an int in \[0, 2\], got -1$",
        ),
        (
            lambda agent: agent.observe(0, 0, 1.0, 2.5, False, False),
            r"^next_obs: expected an int in \[0, 2\], got float 2.5$",
        ),
        (lambda agent: agent.act(1.7), r"^obs: expected an int in \[0, 2\], got float 1.7$"),
        (lambda agent: agent.act(True), r"got bool True$"),
    ],
)
def test_states_and_actions_outside_their_spaces_are_refused(call, match):
    agent = _agent()
    before = agent.Q.copy()
    with pytest.raises(ValueError, match=match):
        call(agent)
    np.testing.assert_array_equal(agent.Q, before)
    assert agent.act(np.int64(1), explore=False) == 1  # numpy ints are fine


# -- rewards, flags, spaces and seeds: refused with the argument's name (review of issue 12) --
AGENTS = [QLearning, Sarsa, ExpectedSarsa]


@pytest.mark.parametrize("cls", AGENTS)
@pytest.mark.parametrize("reward", [float("nan"), float("inf"), np.float64("nan")], ids=repr)
def test_non_finite_reward_is_refused_before_it_reaches_q(cls, reward):
    agent = cls(DISCRETE_3, DISCRETE_2, seed=0)
    with pytest.raises(ValueError, match=r"^reward: expected a finite number, got -?(nan|inf)$"):
        agent.observe(0, 1, reward, 1, False, False)
    assert np.isfinite(agent.Q).all() and agent.steps == 0


@pytest.mark.parametrize(
    "reward, got",
    [("1.0", "str '1.0'"), (None, "NoneType None"), (np.array([1.0]), "ndarray"), (True, "bool")],
    ids=repr,
)
def test_reward_of_another_type_is_refused_with_its_name(reward, got):
    agent = _agent()
    with pytest.raises(ValueError, match=rf"^reward: expected a finite number, got {got}"):
        agent.observe(0, 1, reward, 1, False, False)


@pytest.mark.parametrize("reward", [1, np.float32(1.0), np.float64(1.0), np.int64(1)], ids=repr)
def test_ints_and_numpy_rewards_give_the_same_update_as_a_float(reward):
    agent, reference = _agent(), _agent()
    agent.observe(0, 1, reward, 1, False, False)
    reference.observe(0, 1, 1.0, 1, False, False)
    np.testing.assert_array_equal(agent.Q, reference.Q)


@pytest.mark.parametrize("name", ["terminated", "truncated"])
@pytest.mark.parametrize("flag", ["False", None, 0.0, 1, np.array([True])], ids=repr)
def test_terminated_and_truncated_must_be_bools(name, flag):
    agent = _agent()
    flags = {"terminated": False, "truncated": False, name: flag}
    with pytest.raises(ValueError, match=rf"^{name}: expected a bool \(True or False\), got "):
        agent.observe(0, 1, 1.0, 1, **flags)  # "False" used to end the episode
    assert agent.steps == agent.episodes == 0


def test_numpy_bools_are_flags():
    agent = _agent()
    agent.observe(0, 1, 1.0, 1, np.bool_(True), np.array(False))
    assert agent.episodes == 1 and agent.Q[0, 1] == 1.0 + 0.5 * (1.0 - 1.0)


@pytest.mark.parametrize("n", [2.5, True, 0, -3, "4"], ids=repr)
def test_space_sizes_are_ints_of_at_least_one(n):
    from types import SimpleNamespace

    bad = SimpleNamespace(n=n, shape=())
    with pytest.raises(ValueError, match=r"^observation_space\.n: expected an int >= 1, got"):
        QLearning(bad, DISCRETE_2)  # 2.5 used to give 2 states, True 1
    with pytest.raises(ValueError, match=r"^action_space\.n: expected an int >= 1, got"):
        QLearning(DISCRETE_2, bad)
    start = SimpleNamespace(n=3, shape=(), start=1.5)
    with pytest.raises(ValueError, match=r"^observation_space\.start: expected an int, got"):
        QLearning(start, DISCRETE_2)


@pytest.mark.parametrize("seed", [-1, 1.5, "0", True], ids=repr)
def test_seed_is_checked(seed):
    with pytest.raises(ValueError, match=r"^seed: expected an int >= 0 or None"):
        QLearning(DISCRETE_2, DISCRETE_2, seed=seed)


def test_seed_may_be_a_generator():
    a = QLearning(DISCRETE_3, DISCRETE_2, seed=np.random.default_rng(3))
    b = QLearning(DISCRETE_3, DISCRETE_2, seed=3)
    assert [a.act(0) for _ in range(20)] == [b.act(0) for _ in range(20)]
