"""VectorHighway: N DeepTraffic roads stepped by one set of NumPy operations.

The mechanics are :mod:`tinyrl.envs.highway`'s functions, which already take arrays of shape
(roads, cars); this class keeps one generator per road, so that road i after
``reset(seed=s)`` draws what ``Highway().reset(seed=s + i)`` draws and returns the same
observations and rewards bit for bit (``tests/envs/test_highway.py``). Autoreset mode
NEXT_STEP (see :mod:`tinyrl.envs.vector`) when ``max_episode_steps`` is set; by default
the roads run forever, as the lecture's 30-minute evaluation needs.

>>> envs = VectorHighway(4)
>>> obs, info = envs.reset(seed=0)
>>> obs.shape
(4, 135)
>>> obs, reward, terminated, truncated, info = envs.step(np.full(4, 3))
>>> info["speed"].tolist()
[62.0, 62.0, 62.0, 62.0]
"""

from __future__ import annotations

import copy

import numpy as np

from tinyrl._checks import check_int
from tinyrl.envs.highway import SPEED_LIMIT, START_SPEED, Highway, Roads, place_cars
from tinyrl.envs.highway_obs import InputWindow
from tinyrl.envs.registry import check_options
from tinyrl.envs.vector import AutoresetMode, VectorEnv, batch_space, check_vector_actions

__all__ = ["VectorHighway"]


class VectorHighway(VectorEnv):
    """``num_envs`` Highway roads in arrays of shape (num_envs, cars).

    Parameters
    ----------
    num_envs : int >= 1
    max_episode_steps : int or None, default None
        Truncate (and autoreset on the next step) every road after this many steps.
    **options
        The observation and traffic options of :class:`~tinyrl.envs.highway.Highway`
        (``lanes_side``, ``patches_ahead``, ``patches_behind``, ``temporal_window``,
        ``n_cars``, ``normalize``), checked the same way.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int = 1, *, max_episode_steps=None, **options):
        self.num_envs = check_int("num_envs", num_envs, low=1)
        self.max_episode_steps = check_int(
            "max_episode_steps", max_episode_steps, low=1, allow_none=True
        )
        check_options("VectorHighway", Highway, options)
        self.single = Highway(**options)  # checks the options' values; its spaces are ours
        self.single_observation_space = self.single.observation_space
        self.single_action_space = self.single.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.roads = None

    def render(self):
        """Every road's picture as :meth:`Highway.render` draws it: a tuple of ``num_envs``
        (480, 168, 3) uint8 frames; None unless made with ``render_mode="rgb_array"`` (and
        before the first reset)."""
        if self.single.render_mode is None or self.roads is None:
            return None
        from tinyrl.envs.highway_render import highway_frame

        view = copy.copy(self.single)  # its options; one road at a time
        frames = []
        for i in range(self.num_envs):
            view.roads = self.roads.select(i)
            frames.append(highway_frame(view))
        return tuple(frames)

    def reset(self, *, seed=None, options=None):
        """Road i is seeded with ``seed + i`` (its own generator, as ``Highway(seed=seed + i)``)."""
        seed = check_int("seed", seed, low=0, allow_none=True)
        base = np.random.SeedSequence().entropy % 2**32 if seed is None else seed
        self.generators = [np.random.default_rng(base + i) for i in range(self.num_envs)]
        self.roads = Roads([place_cars(g, self.single.n_cars) for g in self.generators])
        self.steps = np.zeros(self.num_envs, dtype=np.int64)
        self.prev_done = np.zeros(self.num_envs, dtype=bool)
        self.window = InputWindow(self.single.temporal_window, self.single.normalize)
        self.window.start(self._patch())
        return self.window.obs(), {"speed": np.full(self.num_envs, START_SPEED)}

    def step(self, actions):
        if self.roads is None:
            raise ValueError("VectorHighway.step: call reset() before step()")
        actions = check_vector_actions(actions, self.num_envs, 5)
        K, done = self.single.n_cars + 1, self.prev_done
        # a road done last step draws nothing now: its generator's next draws start it again
        u = np.stack(
            [np.zeros((3, K)) if d else g.random((3, K)) for g, d in zip(self.generators, done)]
        )
        taken = self.roads.advance(actions, u)
        self.steps += 1
        self.window.push(self._patch(), actions)
        speed = self.roads.v[:, 0].copy()
        reward = speed / SPEED_LIMIT
        terminated = np.zeros(self.num_envs, dtype=bool)
        limit = self.max_episode_steps
        truncated = self.steps >= limit if limit is not None else terminated.copy()
        if done.any():  # NEXT_STEP autoreset of the roads done last step
            self._restart(done)
            speed[done], reward[done], truncated[done] = START_SPEED, 0.0, False
        self.prev_done = truncated.copy()
        info = {"speed": speed, "action": taken[:, 0]}
        return self.window.obs(), reward, terminated, truncated, info

    def _restart(self, done):
        """Start the roads in ``done`` afresh from their own generators (the rest unchanged)."""
        fresh = Roads(
            [place_cars(self.generators[i], self.single.n_cars) for i in np.flatnonzero(done)]
        )
        r = self.roads
        for name in ("lane", "x", "top", "v", "active", "behind_side"):
            getattr(r, name)[done] = getattr(fresh, name)
        self.steps[done] = 0
        self.window.start(self._patch(), done)

    def _patch(self):
        s = self.single
        return self.roads.patch(s.lanes_side, s.patches_ahead, s.patches_behind)
