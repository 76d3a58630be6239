"""The thesis's race metrics, and the racing envs under train_vector."""

import numpy as np
import pytest

from tinyrl.agents import train_vector
from tinyrl.agents.race_metrics import race_metrics, race_table, throttle_bins
from tinyrl.envs import VectorRaceTrack
from tinyrl.envs.race_driver import CentreLineDriver


def test_throttle_bins_are_the_thesis_timers():
    t = [1.0, 0.91, 0.9, 0.6, 0.5, 0.3, 0.1, 0.0, -1.0]
    assert throttle_bins(t).tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 3]


def test_the_scripted_driver_laps_track1_without_crashing():
    result = race_metrics(CentreLineDriver(), "track1", laps=2)
    assert result.completed == 2 and result.crashes.tolist() == [0, 0]
    np.testing.assert_allclose(result.shares.sum(axis=1), 1.0)
    # a lap of ~196 at up to 10 per second, slower in the four bends
    assert 19.6 <= result.lap_times[0] < 25
    row = result.summary()
    assert row["full_throttle"] > 0.5 and row["crashes_per_lap"] == 0.0


class Wobbly:
    """The scripted driver, but every 80 steps it steers hard right for 8 steps."""

    def __init__(self):
        self.driver, self.t = CentreLineDriver(), 0

    def act_env(self, env):
        self.t += 1
        action = self.driver.act_env(env)
        return np.array([1.0, 1.0]) if self.t % 80 < 8 else action


def test_crashes_restart_from_the_last_checkpoint_and_are_counted_per_lap():
    careful = race_metrics(CentreLineDriver(), "track1", laps=2)
    result = race_metrics(Wobbly(), "track1", laps=2)
    assert result.completed == 2
    assert result.crashes.sum() >= 2  # each wobble ends at a wall
    assert (result.lap_times > careful.lap_times).all()  # the clock ran on after each crash


def test_a_driver_that_never_finishes_stops_the_race():
    class Agent:  # the agent protocol: act(obs, explore)
        def act(self, obs, explore=False):
            return np.array([0.0, 0.0])

    result = race_metrics(Agent(), "track2", laps=3, max_lap_steps=50)
    assert result.completed == 0 and np.isnan(result.lap_times).all()
    assert result.shares[0, 3] == 1.0  # all of it at "other" throttle
    assert np.isnan(result.summary()["lap_time"])


def test_race_table_has_a_row_per_track():
    rows = race_table(
        lambda obs: np.array([0.0, 0.0]), ["track1", "random1"], laps=1, max_lap_steps=5
    )
    assert [r["track"] for r in rows] == ["track1", "random1"]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"laps": 0}, r"laps: expected an int >= 1"),
        ({"track": "seen"}, r"track: expected one track"),
        ({"max_lap_steps": 0.5}, r"max_lap_steps: expected an int"),
    ],
)
def test_bad_arguments(kwargs, match):
    arguments = {"track": "track1", **kwargs}
    with pytest.raises(ValueError, match=match):
        race_metrics(CentreLineDriver(), **arguments)


class RandomBatchAgent:
    """The batch-agent protocol with uniform random actions (no learning)."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)
        self.rows = 0

    def act_batch(self, obs, explore=True):
        return self.rng.uniform(-1, 1, (len(obs), 2))

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated):
        assert next_obs.shape == obs.shape == (len(obs), 16)
        self.rows += len(obs)
        return {}

    def act(self, obs, explore=False):
        return self.act_batch(obs[None])[0]

    def observe(self, *args):
        return {}


def test_train_vector_runs_on_the_native_vector_racetrack():
    agent = RandomBatchAgent(0)
    history = train_vector(
        VectorRaceTrack(4, track="seen"), agent, total_steps=400, seed=0, verbose=0
    )
    assert agent.rows == 400 and len(history.returns) > 0  # random drivers crash soon
