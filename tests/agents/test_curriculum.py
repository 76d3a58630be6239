"""Curriculum: lesson switches at the thresholds of the smoothed measure, not before
min_lesson_length, applied to the env by train_vector; bad settings."""

import numpy as np
import pytest

from tinyrl.agents.curriculum import Curriculum, configure_race, next_lesson, smooth
from tinyrl.agents.ppo import PPO
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.agents.vector_training import make_vector_env, train_vector
from tinyrl.envs import RaceTrack, VectorRaceTrack
from tinyrl.envs.race_cars import LESSONS


def drive(curriculum, measures):
    """Feed raw progress values as episode ends (steps = measure * total_steps)."""
    switched = []
    for m in measures:
        if curriculum.step(m * curriculum.total_steps, 0.0):
            switched.append(m)
    return switched


def test_the_smoothing_is_ml_agents():
    assert smooth(0.0, 1.0) == 0.75 and smooth(1.0, 0.0) == 0.25
    s = 0.0
    for _ in range(30):
        s = smooth(s, 0.5)
    assert s == pytest.approx(0.5)


def test_switches_at_the_thresholds_of_a_steady_progress():
    """Progress rising steadily over 1000 episodes: lesson 1 near 0.33, lesson 2 near 0.66."""
    c = Curriculum(total_steps=100_000)
    progress = np.arange(1, 1001) / 1000
    switched = drive(c, progress)
    assert c.lesson == 2 and len(switched) == 2
    assert 0.33 < switched[0] <= 0.34 and 0.66 < switched[1] <= 0.67  # the lag of smoothing
    assert [lesson for _, _, lesson in c.switches] == [0, 1, 2]
    assert len(c.lesson_log) == 1000 and c.lesson_log[0] == 0 and c.lesson_log[-1] == 2
    assert np.all(np.diff(c.lesson_log) >= 0)


def test_not_before_min_lesson_length():
    """Progress far past both thresholds at once: lesson 1 after 100 episodes, 2 after 200."""
    c = Curriculum(total_steps=1000)
    episodes = []
    for i in range(1, 400):
        if c.step(990, 0.0):
            episodes.append(i)
    assert episodes == [100, 200]
    c = Curriculum(total_steps=1000, min_lesson_length=0)  # one lesson per episode end
    assert drive(c, [0.9, 0.9, 0.9]) == [0.9, 0.9] and c.lesson == 2


def test_the_switch_is_on_the_smoothed_not_the_raw_measure():
    """A jump from 0 to 0.4: raw 0.4 > 0.33 but smoothed 0.3 < 0.33; next episode 0.375."""
    c = Curriculum(total_steps=100, min_lesson_length=0)
    assert not c.step(40, 0.0) and c.smoothed == pytest.approx(0.3) and c.lesson == 0
    assert c.step(40, 0.0) and c.smoothed == pytest.approx(0.375) and c.lesson == 1
    raw = Curriculum(total_steps=100, min_lesson_length=0, signal_smoothing=False)
    assert raw.step(40, 0.0) and raw.lesson == 1  # unsmoothed: at once


def test_a_reward_measure():
    c = Curriculum(measure="reward", thresholds=(1.0, 2.0), min_lesson_length=3)
    for r in [5.0, 5.0, 5.0]:
        c.step(0, r)
    assert c.lesson == 1 and c.episodes_in_lesson == 0
    for r in [0.0, 0.0, 0.0, 0.0]:  # the new lesson's own returns: mean 0 < 2
        c.step(0, r)
    assert c.lesson == 1


def test_next_lesson_stays_in_the_last_lesson():
    assert next_lesson(2, 0.99, (0.33, 0.66), 1000, 100) == 2
    assert next_lesson(1, 0.66, (0.33, 0.66), 1000, 100) == 1  # strictly above


def test_configure_race_sets_the_thesis_lessons():
    env, vec = RaceTrack(), VectorRaceTrack(2)
    sync = make_vector_env("RaceTrack-v0", 2)
    for k in (0, 1, 2):
        for target in (env, vec):
            configure_race(target, k)
            assert (target.cars.rays_see, target.cars.collide_with) == LESSONS[k]
        configure_race(sync, k)
        assert all(e.unwrapped.cars.collide_with == LESSONS[k][1] for e in sync.envs)
    with pytest.raises(TypeError, match="envs: expected a RaceTrack"):
        configure_race(object(), 1)
    with pytest.raises(ValueError, match=r"config_number: expected one of \[0, 1, 2\]"):
        configure_race(env, 3)
    c = Curriculum((0, 1, 5), total_steps=10, min_lesson_length=0)
    c.apply(env)
    event = type("Event", (), {"env": env, "total_steps": 10, "episode_return": 0.0})()
    c(event)  # lesson 1: config_number 1
    with pytest.raises(ValueError, match="config_number: expected one of"):
        c(event)  # lesson 2: config_number 5


def test_train_vector_switches_the_envs_lessons():
    """A tiny PPO run with a short curriculum: the env ends in lesson 2, switched in order."""
    envs = VectorRaceTrack(4, max_episode_steps=20)  # 40 episodes in 800 steps
    agent = PPO(
        envs.single_observation_space,
        envs.single_action_space,
        config=PPOConfig.thesis(buffer_size=64, batch_size=32, hidden=(8,)),
        seed=0,
    )
    c = Curriculum(total_steps=800, min_lesson_length=5)
    seen = []
    history = train_vector(
        envs,
        agent,
        total_steps=800,
        seed=0,
        verbose=0,
        callbacks=[c, lambda e: seen.append(e.env.cars.collide_with)],
    )
    assert c.lesson == 2 and envs.cars.collide_with == LESSONS[2][1]
    assert [lesson for _, _, lesson in c.switches] == [0, 1, 2]
    assert seen[0] == LESSONS[0][1]  # applied at the first episode end
    assert len(c.lesson_log) == history.episodes
    step_1, step_2 = c.switches[1][0], c.switches[2][0]
    assert 0.33 * 800 < step_1 < step_2 and 0.66 * 800 < step_2 <= 800


def test_bad_settings_name_the_argument():
    with pytest.raises(
        ValueError,
        match=r"thresholds: expected strictly increasing values, "
        r"got list \[0.66, 0.33\]",
    ):
        Curriculum(thresholds=(0.66, 0.33), total_steps=10)
    with pytest.raises(ValueError, match="thresholds: expected strictly increasing"):
        Curriculum(thresholds=(0.5, 0.5), total_steps=10)
    with pytest.raises(ValueError, match="thresholds: expected 2 thresholds"):
        Curriculum(thresholds=(0.5,), total_steps=10)
    with pytest.raises(ValueError, match="thresholds: expected finite values"):
        Curriculum(thresholds=(0.3, np.nan), total_steps=10)
    with pytest.raises(ValueError, match="total_steps: expected the training's budget"):
        Curriculum()
    with pytest.raises(ValueError, match="min_lesson_length: expected"):
        Curriculum(total_steps=10, min_lesson_length=-1)
    with pytest.raises(ValueError, match="measure: expected"):
        Curriculum(total_steps=10, measure="lap_time")
    with pytest.raises(TypeError, match="signal_smoothing: expected"):
        Curriculum(total_steps=10, signal_smoothing="yes")
    with pytest.raises(TypeError, match="configure: expected a callable"):
        Curriculum(total_steps=10, configure=None)
