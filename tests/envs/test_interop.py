"""Gymnasium interop: the plugin module tinyrl.gym, the adapter, and gymnasium envs in tinyrl code.

The registration idioms run in fresh interpreters (``subprocess``), where nothing was
imported or registered before the lines under test.
"""

import doctest
import subprocess
import sys

import numpy as np
import pytest

import tinyrl.envs
from tinyrl.envs import (
    DiscretizeObservation,
    EnvCheckError,
    RecordEpisodeStatistics,
    check_env,
    make,
)

gymnasium = pytest.importorskip("gymnasium")
gymnasium.register_envs(pytest.importorskip("tinyrl.gym"))  # for the tests below the idioms

# Run first in a fresh interpreter: make ``import gymnasium`` fail as if it were not installed.
HIDE_GYMNASIUM = """
import sys
class HideGymnasium:
    @staticmethod
    def find_spec(name, path=None, target=None):
        if name == "gymnasium" or name.startswith("gymnasium."):
            raise ModuleNotFoundError(f"No module named {name!r} (hidden by the test)")
sys.meta_path.insert(0, HideGymnasium)
"""


def _run(code):
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout


def _tinyrl_ids():
    return str(sorted("tinyrl/" + k for k in tinyrl.envs.registry))


def test_importing_tinyrl_envs_registers_nothing_in_gymnasium():
    out = _run(
        "import sys, tinyrl, tinyrl.envs, tinyrl.agents\n"
        "print('gymnasium' in sys.modules)\n"
        "import gymnasium\n"
        "print([k for k in gymnasium.registry if k.startswith('tinyrl/')])"
    )
    assert out.splitlines() == ["False", "[]"]


def test_register_envs_then_make():
    out = _run(
        "import gymnasium, tinyrl.gym\n"
        "gymnasium.register_envs(tinyrl.gym)\n"
        "print(sorted(k for k in gymnasium.registry if k.startswith('tinyrl/')))\n"
        "env = gymnasium.make('tinyrl/CartPole-v1')\n"
        "print(env.spec.max_episode_steps, env.reset(seed=0)[0].shape)"
    )
    assert out.splitlines() == [_tinyrl_ids(), "500 (4,)"]


def test_make_with_the_module_prefix_in_a_fresh_interpreter():
    out = _run(
        "import sys, gymnasium\n"
        "env = gymnasium.make('tinyrl.gym:tinyrl/CartPole-v1')\n"
        "print('tinyrl.gym' in sys.modules, env.spec.max_episode_steps, "
        "env.spec.reward_threshold)"
    )
    assert out.split() == ["True", "500", "475.0"]


def test_docstring_examples_of_the_plugin():
    import tinyrl.gym

    result = doctest.testmod(tinyrl.gym, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


def test_registering_twice_adds_nothing():
    from tinyrl.gym import register_gymnasium_envs

    assert register_gymnasium_envs() == []


def test_without_gymnasium_tinyrl_works_and_tinyrl_gym_says_what_to_install():
    out = _run(
        HIDE_GYMNASIUM + "import tinyrl, tinyrl.agents\n"
        "from tinyrl.envs import make\n"
        "print(make('CartPole-v1').reset(seed=0)[0].shape)\n"
        "try:\n"
        "    import tinyrl.gym\n"
        "except ImportError as error:\n"
        "    print(error)\n"
    )
    assert out.splitlines() == [
        "(4,)",
        'tinyrl.envs.interop needs gymnasium: pip install ".[gym]" from a clone',
    ]


def test_adapted_env_is_the_tinyrl_env():
    theirs = gymnasium.make("tinyrl/GridWorld-v0", layout="cliff", max_episode_steps=30)
    ours = make("GridWorld-v0", layout="cliff", max_episode_steps=30)
    assert isinstance(theirs.unwrapped, gymnasium.Env)
    assert theirs.observation_space == gymnasium.spaces.Discrete(38)
    assert theirs.unwrapped.mdp().n_states == 38  # GridWorld's methods reachable
    for env in (theirs, ours):
        env.reset(seed=4)
    for t in range(30):
        a, b = theirs.step(t % 4), ours.step(t % 4)
        assert a == b
        if a[2] or a[3]:
            break
    assert a[3]  # gymnasium's TimeLimit applied


def test_gymnasium_env_in_tinyrl_wrappers():
    discrete = DiscretizeObservation(
        gymnasium.make("CartPole-v1"),
        buckets=(1, 1, 6, 12),
        low=[-4.8, -0.5, -0.42, -0.87],
        high=[4.8, 0.5, 0.42, 0.87],
    )
    env = RecordEpisodeStatistics(discrete)
    obs, _ = env.reset(seed=0)
    assert 0 <= obs < 72
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(np.int64(1))
        done = terminated or truncated
    ref = make("CartPole-v1")
    ref.reset(seed=0)
    length = 1
    while not ref.step(1)[2]:
        length += 1
    assert info["episode"]["l"] == length


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_tinyrl_check_env_on_gymnasium_envs():
    check_env(gymnasium.make("CartPole-v1"), strict=False)
    with pytest.raises(EnvCheckError, match="episode ended .* must raise ValueError"):
        check_env(gymnasium.make("CartPole-v1"))  # gymnasium only warns after termination
    with pytest.raises(
        EnvCheckError, match=r"step\(2\) .* must raise ValueError, got AssertionError"
    ):
        check_env(gymnasium.make("CartPole-v1"), n_steps=3)  # gymnasium asserts on a bad action
