"""Gymnasium interop: registration on import, the adapter, and gymnasium envs in tinyrl code."""
import subprocess
import sys

import numpy as np
import pytest

import tinyrl  # noqa: F401  (registers tinyrl/<id> in gymnasium)
from tinyrl.envs import DiscretizeObservation, EnvCheckError, RecordEpisodeStatistics, check_env, make

gymnasium = pytest.importorskip("gymnasium")


def _run(code):
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout


def test_import_tinyrl_is_cheap_and_registers_when_gymnasium_is_imported():
    out = _run("import sys, tinyrl; print('gymnasium' in sys.modules);"
               "import gymnasium; print(sorted(k for k in gymnasium.registry if k.startswith('tinyrl/')))")
    lazy, ids = out.splitlines()
    assert lazy == "False"
    assert ids == str(sorted("tinyrl/" + k for k in tinyrl.envs.registry))


def test_import_tinyrl_without_gymnasium():
    out = _run("import sys; sys.modules['gymnasium'] = None\n"
               "import tinyrl\nfrom tinyrl.envs import make\nprint(make('CartPole-v1').reset(seed=0)[0].shape)")
    assert out.strip() == "(4,)"


def test_adapted_env_is_the_tinyrl_env():
    theirs = gymnasium.make("tinyrl/GridWorld-v0", layout="cliff", max_episode_steps=30)
    ours = make("GridWorld-v0", layout="cliff", max_episode_steps=30)
    assert isinstance(theirs.unwrapped, gymnasium.Env)
    assert theirs.observation_space == gymnasium.spaces.Discrete(38)
    assert theirs.unwrapped.mdp().n_states == 38                     # GridWorld's methods reachable
    for env in (theirs, ours):
        env.reset(seed=4)
    for t in range(30):
        a, b = theirs.step(t % 4), ours.step(t % 4)
        assert a == b
        if a[2] or a[3]:
            break
    assert a[3]                                                       # gymnasium's TimeLimit applied


def test_gymnasium_env_in_tinyrl_wrappers():
    env = RecordEpisodeStatistics(DiscretizeObservation(gymnasium.make("CartPole-v1"), buckets=(1, 1, 6, 12),
                                                        low=[-4.8, -0.5, -0.42, -0.87], high=[4.8, 0.5, 0.42, 0.87]))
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
        check_env(gymnasium.make("CartPole-v1"))          # gymnasium only warns after termination
    with pytest.raises(EnvCheckError, match=r"step\(2\) .* must raise ValueError, got AssertionError"):
        check_env(gymnasium.make("CartPole-v1"), n_steps=3)   # gymnasium asserts on a bad action
