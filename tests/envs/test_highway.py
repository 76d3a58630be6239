"""Highway (DeepTraffic): the safety system, the observation patch, the score, the vector env."""

import numpy as np
import pytest

from tinyrl.envs import Highway, VectorHighway, evaluate_highway, highway as H, make
from tinyrl.envs.highway_render import highway_frame, safety_cells
from tinyrl.envs.highway_score import always, random_policy


def overlaps(roads):
    """Does a road have two active cars in one lane closer than a car's length? (roads,)"""
    d = np.abs(roads.x[:, None, :] - roads.x[:, :, None])
    same = roads.lane[:, None, :] == roads.lane[:, :, None]
    both = roads.active[:, None, :] & roads.active[:, :, None]
    bad = same & both & (d < H.CAR_LENGTH - 1e-9) & ~np.eye(roads.x.shape[1], dtype=bool)
    return bad.any(axis=(1, 2))


def crashes(n_cars, steps=300, roads=16, seed=0):
    envs = VectorHighway(roads, n_cars=n_cars)
    envs.reset(seed=seed)
    rng = np.random.default_rng(seed)
    count = 0
    for _ in range(steps):
        envs.step(rng.integers(0, 5, roads))
        lane = envs.roads.lane
        count += int(overlaps(envs.roads).sum()) + int(np.sum((lane < 0) | (lane >= H.LANES)))
    return count


@pytest.mark.parametrize("n_cars", [12, 40])
def test_safety_system_never_lets_a_collision_happen(n_cars):
    # 16 roads x 300 steps of random actions; at 40 cars the road is packed
    assert crashes(n_cars, seed=n_cars) == 0


def test_without_the_safety_system_cars_collide(monkeypatch):
    """The collision test has teeth: without the speed cap, random driving crashes."""
    monkeypatch.setattr(H, "safe_speed", lambda speed, gap: speed)
    assert crashes(40, steps=100, seed=1) > 0


def test_a_lane_change_into_a_car_or_off_the_road_is_refused():
    env = Highway(n_cars=1)
    env.reset(seed=0)
    r = env.roads
    r.lane[:] = [[3, 4]]
    r.x[:] = [[0.0, 1.0]]  # the other car right beside the red car, one lane to the right
    r.v[:] = [[60.0, 60.0]]
    r.top[:] = [[80.0, 60.0]]
    _, _, _, _, info = env.step(H.RIGHT)
    assert info["action"] == H.STAY and r.lane[0, 0] == 3
    r.lane[:] = [[0, 4]]
    _, _, _, _, info = env.step(H.LEFT)  # off the road
    assert info["action"] == H.STAY and r.lane[0, 0] == 0
    _, _, _, _, info = env.step(H.RIGHT)  # lane 1 is free
    assert info["action"] == H.RIGHT and r.lane[0, 0] == 1


def test_the_car_slows_down_behind_the_car_ahead():
    env = Highway(n_cars=1)
    env.reset(seed=0)
    r = env.roads
    r.lane[:] = [[3, 3]]
    r.x[:] = [[0.0, 8.0]]  # 5 free cells to the tail of a car at 40 mph
    r.v[:] = [[80.0, 40.0]]
    r.top[:] = [[80.0, 40.0]]
    _, reward, _, _, info = env.step(H.SPEED_UP)
    assert info["speed"] == pytest.approx(5 / H.CELLS_PER_MPH)  # it may fill the 5 cells, no more
    assert reward == pytest.approx(info["speed"] / 80)
    assert H.safe_speed(np.array([70.0]), np.array([np.inf]))[0] == 70.0


@pytest.mark.parametrize(
    "side, ahead, behind, window",
    [(1, 10, 0, 3), (0, 1, 0, 0), (2, 30, 5, 1), (3, 50, 10, 2), (1, 0, 4, 0)],
)
def test_observation_has_the_documented_size(side, ahead, behind, window):
    env = Highway(
        lanes_side=side, patches_ahead=ahead, patches_behind=behind, temporal_window=window
    )
    obs, _ = env.reset(seed=0)
    cells = (ahead + behind) * (2 * side + 1)
    assert obs.shape == env.observation_space.shape == ((window + 1) * cells + 5 * window,)
    assert env.observation_space.contains(obs)


def test_the_lectures_example_input_has_135_numbers():
    assert Highway().reset(seed=0)[0].shape == (135,)


def test_observation_values_speed_limit_cars_agent_and_off_road():
    env = Highway(lanes_side=3, patches_ahead=5, patches_behind=4, temporal_window=0, n_cars=1)
    env.reset(seed=0)
    r = env.roads
    r.lane[:] = [[1, 2]]  # red car in lane 1: lanes -2 and -1 of its patch are off the road
    r.x[:] = [[0.0, 4.0]]  # a car one lane right, its front 4 cells ahead: rows -4 .. -2
    r.v[:] = [[60.0, 55.0]]
    patch = env._patch().reshape(9, 7)  # rows: 5 ahead then 4 from the front back
    assert np.all(patch[:, :2] == 0.0), "off-road cells read 0"
    assert np.all(patch[5:8, 3] == H.AGENT_VALUE), "the red car's three cells"
    assert patch[8, 3] == H.SPEED_LIMIT
    assert np.all(patch[1:4, 4] == 55.0), "the car's speed in its three cells, lane to the right"
    assert patch[0, 4] == patch[4, 4] == H.SPEED_LIMIT
    empty = np.ones((9, 7), dtype=bool)
    empty[:, :2] = False
    empty[5:8, 3] = empty[1:4, 4] = False
    assert np.all(patch[empty] == H.SPEED_LIMIT), "empty cells hold the speed limit"
    grid = env.grid
    assert grid.shape == (60, 7) and np.all(grid[50:53, 1] == H.AGENT_VALUE)


def test_temporal_window_oldest_first_then_actions():
    env = Highway(temporal_window=2, patches_ahead=10)
    obs0, _ = env.reset(seed=3)
    obs1, *_ = env.step(H.SPEED_UP)
    obs2, *_ = env.step(H.LEFT)
    S = 30
    assert np.array_equal(obs2[S : 2 * S], obs1[2 * S : 3 * S]), "the window slides: oldest first"
    assert np.array_equal(obs2[:S], obs0[:S])
    assert obs2[3 * S :].tolist() == [0, 0, 0, 1, 0, 1, 0, 0, 0, 0]  # speed up, then left
    assert not obs0[3 * S :].any(), "no past actions before the first step"


def test_normalize_divides_the_patch_by_the_speed_limit():
    a, _ = Highway(normalize=True, temporal_window=1).reset(seed=5)
    b, _ = Highway(temporal_window=1).reset(seed=5)
    assert np.allclose(a[:60] * 80, b[:60]) and np.array_equal(a[60:], b[60:])


def test_same_seed_same_episode():
    runs = []
    for _ in range(2):
        env = Highway()
        obs, _ = env.reset(seed=7)
        rng = np.random.default_rng(0)
        out = [obs] + [env.step(int(a))[0] for a in rng.integers(0, 5, 50)]
        runs.append(np.stack(out))
    assert np.array_equal(*runs)
    other = Highway()
    other.reset(seed=8)
    assert not np.array_equal(other.roads.x, env.roads.x)


def test_vector_env_equals_single_envs_step_by_step():
    N, limit = 4, 30
    envs = VectorHighway(N, max_episode_steps=limit, lanes_side=2, patches_behind=3)
    singles = [Highway(lanes_side=2, patches_behind=3) for _ in range(N)]
    obs, _ = envs.reset(seed=11)
    assert np.array_equal(obs, np.stack([e.reset(seed=11 + i)[0] for i, e in enumerate(singles)]))
    rng = np.random.default_rng(0)
    for t in range(2 * limit + 5):
        actions = rng.integers(0, 5, N)
        obs, reward, terminated, truncated, info = envs.step(actions)
        for i, e in enumerate(singles):
            if e.steps == limit:  # NEXT_STEP: the step after the truncation resets
                o, r, tr = e.reset()[0], 0.0, False
            else:
                o, r, _, _, _ = e.step(int(actions[i]))
                tr = e.steps == limit
            assert np.array_equal(obs[i], o), (t, i)
            assert reward[i] == r and truncated[i] == tr and not terminated[i]


def test_vector_env_renders_each_road_as_the_single_env_does():
    envs = VectorHighway(3, render_mode="rgb_array", lanes_side=2)
    singles = [Highway(render_mode="rgb_array", lanes_side=2) for _ in range(3)]
    assert envs.render() is None  # nothing to draw before the first reset
    envs.reset(seed=4)
    for i, e in enumerate(singles):
        e.reset(seed=4 + i)
    rng = np.random.default_rng(1)
    for _ in range(20):
        actions = rng.integers(0, 5, 3)
        envs.step(actions)
        for e, a in zip(singles, actions):
            e.step(int(a))
    frames = envs.render()
    assert len(frames) == 3 and frames[0].shape == (480, 168, 3) and frames[0].dtype == np.uint8
    for frame, e in zip(frames, singles):
        assert np.array_equal(frame, e.render())
    assert not np.array_equal(frames[0], frames[1])
    assert VectorHighway(2).render() is None  # no render_mode


def test_always_speed_up_stays_below_the_limit_because_of_the_safety_system():
    crowded = evaluate_highway(always(H.SPEED_UP), runs=4, minutes=3, seed=0)
    empty = evaluate_highway(always(H.SPEED_UP), runs=2, minutes=3, seed=0, n_cars=0)
    assert empty.median > 79.0  # alone on the road it reaches the limit within 5 s
    assert crowded.median < 70.0 and np.all(crowded.speeds < 75.0)


def test_evaluate_highway_protocol_defaults_and_baselines():
    score = evaluate_highway(random_policy(0), runs=3, minutes=0.5, seed=2)
    assert score.speeds.shape == (3,) and score.median == np.median(score.speeds)
    again = evaluate_highway(random_policy(0), runs=3, minutes=0.5, seed=2)
    assert np.array_equal(score.speeds, again.speeds)
    stay = evaluate_highway(always(H.STAY), runs=3, minutes=0.5, seed=2)
    assert np.all(stay.speeds <= H.START_SPEED)


class OneAtATime:
    """An agent with act only: evaluate_highway asks it road by road."""

    def act(self, obs, explore=True):
        assert obs.shape == (135,) and not explore
        return H.SPEED_UP


def test_evaluate_highway_takes_an_agent_with_act():
    a = evaluate_highway(OneAtATime(), runs=2, minutes=0.5)
    b = evaluate_highway(always(H.SPEED_UP), runs=2, minutes=0.5)
    assert np.array_equal(a.speeds, b.speeds)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"lanes_side": 4}, "lanes_side: expected an int in"),
        ({"lanes_side": -1}, "lanes_side"),
        ({"patches_ahead": -1}, "patches_ahead: expected an int in"),
        ({"patches_behind": -2}, "patches_behind"),
        ({"patches_behind": 11}, "patches_behind"),
        ({"patches_ahead": 0, "patches_behind": 0}, "patches_ahead \\+ patches_behind"),
        ({"temporal_window": -1}, "temporal_window"),
        ({"lanes_side": 1.5}, "lanes_side"),
        ({"normalize": "yes"}, "normalize"),
        ({"n_cars": 41}, "n_cars"),
    ],
)
def test_bad_options_name_the_argument(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Highway(**kwargs)
    with pytest.raises(ValueError, match=match):
        VectorHighway(2, **kwargs)


@pytest.mark.parametrize("action", [5, -1, 2.0, "left", None, np.int64(7)])
def test_an_action_outside_the_five_is_refused(action):
    env = Highway()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action: expected an action in"):
        env.step(action)


def test_bad_vector_actions_and_policies():
    envs = VectorHighway(3)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match="actions: expected integers in 0..4"):
        envs.step(np.array([0, 1, 5]))
    with pytest.raises(ValueError, match="actions"):
        envs.step(np.array([0, 1]))
    with pytest.raises(ValueError, match="policy: expected actions of shape"):
        evaluate_highway(lambda obs: np.zeros(2, dtype=int), runs=3, minutes=0.1)
    with pytest.raises(TypeError, match="policy"):
        evaluate_highway(42, runs=1, minutes=0.1)
    with pytest.raises(ValueError, match="runs"):
        evaluate_highway(always(2), runs=0)
    with pytest.raises(ValueError, match="minutes"):
        evaluate_highway(always(2), minutes=-1)
    with pytest.raises(ValueError, match="action"):
        always(5)


def test_step_before_reset():
    with pytest.raises(ValueError, match="reset"):
        Highway().step(0)


def test_render_shows_the_red_car_and_red_safety_cells():
    env = make("Highway-v0", render_mode="rgb_array", n_cars=1)
    env.reset(seed=0)
    r = env.unwrapped.roads
    r.lane[:] = [[3, 4]]
    r.x[:] = [[0.0, 1.0]]  # beside on the right: the right lane is blocked, the left free
    frame = env.render()
    assert frame.shape == (480, 168, 3) and frame.dtype == np.uint8
    (ahead, left, right), blocked = safety_cells(r)
    assert blocked == (False, False, True)
    row, lane = right[0]
    assert tuple(frame[row * 8 + 4, lane * 24 + 12]) == (255, 120, 120)  # red: cannot go right
    row, lane = left[0]
    assert tuple(frame[row * 8 + 4, lane * 24 + 12]) == (255, 220, 0)  # yellow: free
    assert tuple(frame[51 * 8 + 4, 3 * 24 + 12]) == (200, 0, 0)  # the red car
    assert np.array_equal(frame, highway_frame(env.unwrapped))
    assert Highway().render() is None


def test_the_grid_rule_agrees_with_the_env_on_whole_cells():
    from tinyrl.envs.highway_obs import lane_change_allowed

    env = Highway(n_cars=1)
    env.reset(seed=0)
    r = env.roads
    for other_lane in (2, 4):
        for x in range(-8, 9):
            r.lane[:] = [[3, other_lane]]
            r.x[:] = [[0.0, float(x)]]
            d, dl, near = H.pairs(r.lane, r.x, r.active)
            left, right = H.side_free(r.lane, dl, near)
            grid = env.grid
            assert lane_change_allowed(grid, 3, -1) == left[0, 0], (other_lane, x)
            assert lane_change_allowed(grid, 3, +1) == right[0, 0], (other_lane, x)
    assert not lane_change_allowed(grid, 0, -1) and not lane_change_allowed(grid, 6, +1)


def test_an_episode_animation_through_tinyrl_plot():
    from tinyrl.plot import animate, record_episode

    env = make("Highway-v0", render_mode="rgb_array", max_episode_steps=6)
    episode = record_episode(env, always(H.SPEED_UP), seed=0)
    assert episode.frames.shape == (7, 480, 168, 3) and episode.truncated
    assert np.allclose(episode.rewards, [62 / 80, 64 / 80, 66 / 80, 68 / 80, 70 / 80, 72 / 80])
    assert animate(episode, max_frames=3) is not None
