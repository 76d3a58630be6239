"""Highway: DeepTraffic, the MIT 6.S094 competition (lecture 1, about 1:02:50 to 1:20).

The lecture's facts, kept here:

- a **seven-lane highway**, each lane broken into blocks (cells); a car is about **three
  cells** long (here exactly ``CAR_LENGTH = 3``);
- the agent is **the red car**; the other cars drive at their own speeds and change lanes;
- **five actions**: move left, move right, stay, speed up (accelerate), slow down;
- the **speed limit is 80 mph**; the grid holds, in each cell, the speed of the car in it,
  the speed limit where the cell is empty, and a large value far above the limit on the red
  car's own cells (``AGENT_VALUE``); cells off the road read 0;
- the **safety system** "protects you from yourself", like adaptive cruise control: the car
  cannot move into occupied cells, so it slows down behind the car ahead, and a lane change
  into occupied or off-road cells is refused; no collision can happen, whatever the network
  says (:func:`safe_lane_change`, :func:`safe_speed`);
- the input is a **patch of the grid** around the car: **lanes side** lanes to each side,
  **patches ahead** cells ahead of its front, **patches behind** cells back "starting from
  the front of the car" (so they cover the car itself first), with a **temporal window** of
  past inputs and past actions stacked in; the network is the student's choice;
- the score is the **average speed** over a fixed simulated time, the **median of 10 runs**
  of about **30 simulated minutes** (:func:`tinyrl.envs.highway_score.evaluate_highway`); the
  students' target is **65 mph**, and the lecture's default net scores **56.56 mph**. Its
  example input has 135 numbers: lanes side 1, 10 patches ahead, 0 behind and a temporal
  window of 3 give 3 * 10 = 30 cells, (3 + 1) * 30 + 3 * 5 = 135 (ConvNetJS's count).

tinyrl's own choices (the lecture does not give them): a cell is 5 ft, a step 0.5 simulated
seconds, speed up / slow down change the speed by 2 mph, the other cars want a speed drawn
from 40 to 70 mph and try a lane change 4 % of their steps. Positions are real numbers of
cells (the grid rounds them); the road is simulated from 30 cells behind to 60 ahead of the
red car, and a car leaving that stretch comes back at the other end (dense traffic forever).

>>> env = Highway()
>>> obs, info = env.reset(seed=0)
>>> obs.shape                              # (3 + 1) * (1 + 2 * 1) * 10 + 3 * 5
(135,)
>>> env.grid.shape                         # (60 rows: 50 ahead of the front + 10, 7 lanes)
(60, 7)
>>> obs, reward, terminated, truncated, info = env.step(SPEED_UP)
>>> info["speed"], terminated
(62.0, False)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import check_bool, check_int
from tinyrl.envs.core import Env, ResetNeeded
from tinyrl.envs.spaces import Box, Discrete

__all__ = ["Highway", "safe_lane_change", "safe_speed", "side_free", "gaps_ahead"]

LEFT, RIGHT, STAY, SPEED_UP, SLOW_DOWN = range(5)  # the lecture's order of the five actions
ACTIONS = ("left", "right", "stay", "speed up", "slow down")
LANES = 7
CAR_LENGTH = 3  # cells
SPEED_LIMIT = 80.0  # mph; empty cells hold it
AGENT_VALUE = 200.0  # what the red car's own cells hold: far above the limit
DT = 0.5  # simulated seconds per step
CELLS_PER_MPH = 5280 / 3600 * DT / 5.0  # cells moved in one step per mph (5 ft cells)
ACCELERATION = 2.0  # mph per step of speed up / slow down
SIDE_MARGIN = 2  # free cells a lane change needs ahead of the front and behind the tail
MAX_AHEAD, MAX_BEHIND, MAX_SIDE = 50, 10, 3  # the largest patch (tinyrl/envs/highway_obs.py)
AHEAD_ZONE, BEHIND_ZONE = 60.0, 30.0  # the simulated stretch around the red car (cells)
START_SPEED = 60.0  # mph, the red car's at reset


# -- the safety system (the lecture: "a system that protects you from yourself") -----------
def safe_lane_change(action, left_free, right_free):
    """The safety system, sideways: a lane change into occupied or off-road cells is refused
    (the car stays in its lane). Arrays of one shape; returns the action taken."""
    refused = ((action == LEFT) & ~left_free) | ((action == RIGHT) & ~right_free)
    return np.where(refused, STAY, action)


def safe_speed(speed, gap):
    """The safety system, ahead: the car moves only into cells that are free now, so its speed
    this step is at most ``gap / CELLS_PER_MPH`` (it slows down behind the car ahead). The car
    ahead only moves forward, so no two cars can ever overlap."""
    return np.minimum(speed, gap / CELLS_PER_MPH)


def drive(speed, action, top_speed):
    """The speed asked for: speed up / slow down by ACCELERATION, within [0, top_speed]."""
    up = np.minimum(speed + ACCELERATION, np.maximum(top_speed, speed))
    down = np.maximum(speed - ACCELERATION, 0.0)
    return np.where(action == SPEED_UP, up, np.where(action == SLOW_DOWN, down, speed))


# -- the mechanics: arrays of shape (roads, cars), car 0 of each road the red car --------------
def pairs(lane, x, active):
    """``(d, dl, near)`` of every pair (i, j) of a road, shapes (roads, K, K): d = x_j - x_i,
    dl = lane_j - lane_i, and ``near`` where j is another active car within
    ``CAR_LENGTH + SIDE_MARGIN`` cells of i (so changing into j's lane would touch it)."""
    d = x[:, None, :] - x[:, :, None]
    dl = lane[:, None, :] - lane[:, :, None]
    near = (
        (np.abs(d) < CAR_LENGTH + SIDE_MARGIN) & active[:, None, :] & ~np.eye(len(x[0]), dtype=bool)
    )
    return d, dl, near


def gaps_ahead(d, dl, active):
    """Free cells between each car's front and the tail of the next car ahead in its lane,
    ``inf`` with none: min over j ahead (d > 0, same lane) of d - CAR_LENGTH. (roads, K)."""
    ahead = (dl == 0) & (d > 0) & active[:, None, :]
    return np.where(ahead, d - CAR_LENGTH, np.inf).min(axis=-1)


def side_free(lane, dl, near):
    """``(left_free, right_free)``, (roads, K): the lane on that side is on the road and holds
    no car from ``SIDE_MARGIN`` cells ahead of the front to ``SIDE_MARGIN`` behind the tail."""
    left = (lane > 0) & ~np.any(near & (dl == -1), axis=-1)
    right = (lane < LANES - 1) & ~np.any(near & (dl == 1), axis=-1)
    return left, right


def traffic_step(lane, x, v, active, top, action, u):
    """One step of every road: lane changes, then speeds, then positions, all through the
    safety system. ``action`` (roads,) is the red cars'; the other drivers speed up to their
    ``top`` speed and try a lane change when ``u[:, 0]`` < 0.02 (left) or > 0.98 (right).

    lane, x, v, active, top: (roads, K); u: (roads, 3, K) uniforms. Returns the new
    (lane, x, v) and the actions taken after the safety system, (roads, K) each.
    """
    wants = np.where(u[:, 0] < 0.02, LEFT, np.where(u[:, 0] > 0.98, RIGHT, STAY))
    wants = np.where((wants == STAY) & (v < top), SPEED_UP, wants)
    wants = np.where(active, wants, STAY)
    wants[:, 0] = action
    d, dl, near = pairs(lane, x, active)
    taken = safe_lane_change(wants, *side_free(lane, dl, near))
    target = lane + (taken == RIGHT) - (taken == LEFT)
    # two cars moving into the same stretch of one lane in the same step: both are refused
    moving = target != lane
    clash = moving[:, None, :] & (target[:, None, :] == target[:, :, None]) & near
    clash = moving & np.any(clash, axis=-1)
    taken = np.where(clash, STAY, taken)
    lane = np.where(clash, lane, target)
    dl = lane[:, None, :] - lane[:, :, None]
    v = safe_speed(drive(v, taken, top), gaps_ahead(d, dl, active))
    return lane, x + v * CELLS_PER_MPH, v, taken


def leave(x, active, behind_side):
    """Cars beyond the simulated stretch stop being simulated until :func:`respawn` (in place)."""
    out = active & ((x < -BEHIND_ZONE) | (x > AHEAD_ZONE + CAR_LENGTH))
    if out.any():
        behind_side[out] = x[out] < 0
        active &= ~out


def respawn(lane, x, v, active, top, behind_side, u):
    """Bring back each road's first waiting car at the other end, if its cells are free there.

    A car that fell behind comes back 60 cells ahead, one that ran ahead 30 behind, in lane
    ``floor(7 u[:, 1, k])``, driving at ``40 + 2 floor(16 u[:, 2, k])`` mph. In place.
    """
    waiting = ~active
    waiting[:, 0] = False  # the red car never leaves
    roads = np.flatnonzero(waiting.any(axis=-1))
    if len(roads) == 0:
        return
    k = np.argmax(waiting[roads], axis=-1)  # (R,) each road's first waiting car
    new_lane = np.minimum((u[roads, 1, k] * LANES).astype(lane.dtype), LANES - 1)
    new_top = 40.0 + 2.0 * np.minimum(np.floor(u[roads, 2, k] * 16), 15)
    new_x = np.where(behind_side[roads, k], AHEAD_ZONE, CAR_LENGTH - BEHIND_ZONE)
    near = (np.abs(x[roads] - new_x[:, None]) < CAR_LENGTH + SIDE_MARGIN) & active[roads]
    free = ~np.any(near & (lane[roads] == new_lane[:, None]), axis=-1)
    roads, k = roads[free], k[free]
    lane[roads, k], x[roads, k] = new_lane[free], new_x[free]
    top[roads, k] = v[roads, k] = new_top[free]
    active[roads, k] = True


def place_cars(rng, n_cars):
    """Start positions: each other car in its own 10-cell slot of the stretch, away from the
    red car (lane 3, front at 0). Returns lane, x, top speed, (n_cars + 1,) each."""
    slots = [(lane, front) for lane in range(LANES) for front in range(-20, 61, 10)]
    slots = [s for s in slots if not (s[0] == 3 and -10 <= s[1] <= 10)]
    chosen = rng.permutation(len(slots))[:n_cars]
    jitter = rng.random(n_cars) * 5.0
    top = 40.0 + 2.0 * rng.integers(0, 16, size=n_cars)
    lane = np.array([3] + [slots[i][0] for i in chosen], dtype=np.int64)
    x = np.concatenate([[0.0], np.array([slots[i][1] for i in chosen]) - jitter])
    return lane, x, np.concatenate([[SPEED_LIMIT], top])


class Roads:
    """The state of ``B`` roads of ``K`` cars, arrays of shape (B, K); car 0 is the red car.

    lane (int, 0 = leftmost), x (front position in cells, relative to the red car's front),
    v (mph), top (the speed the driver wants; 80 for the red car), active (on the simulated
    stretch), behind_side (left it behind: comes back ahead).
    """

    def __init__(self, starts):
        """``starts``: one :func:`place_cars` result per road."""
        self.lane, self.x, self.top = (np.stack(a) for a in zip(*starts))
        self.v = self.top.copy()
        self.v[:, 0] = START_SPEED
        self.active = np.ones_like(self.lane, dtype=bool)
        self.behind_side = np.zeros_like(self.active)

    def advance(self, action, u):
        """One step: :func:`traffic_step`, then re-centre on the red cars, then cars leave and
        come back. ``action`` (B,), ``u`` (B, 3, K) uniforms; returns the actions taken (B, K)."""
        self.lane, x, self.v, taken = traffic_step(
            self.lane, self.x, self.v, self.active, self.top, action, u
        )
        self.x = x - x[:, :1]
        leave(self.x, self.active, self.behind_side)
        respawn(self.lane, self.x, self.v, self.active, self.top, self.behind_side, u)
        return taken

    def select(self, i: int) -> Roads:
        """Road ``i`` alone, as a ``Roads`` of one road (arrays (1, K), copies)."""
        road = object.__new__(Roads)
        for name in ("lane", "x", "top", "v", "active", "behind_side"):
            setattr(road, name, getattr(self, name)[i : i + 1].copy())
        return road

    def patch(self, lanes_side, patches_ahead, patches_behind):
        """Each red car's input patch, flattened: (B, S)."""
        from tinyrl.envs.highway_obs import grid_patch, occupancy_grid  # it imports this module

        grid = occupancy_grid(self.lane, self.x, self.v, self.active)
        patch = grid_patch(grid, self.lane[:, 0], lanes_side, patches_ahead, patches_behind)
        return patch.reshape(len(patch), -1)


class Highway(Env):
    """DeepTraffic's road: the red car among ``n_cars`` others on seven lanes.

    ## Action Space
    ``Discrete(5)``: 0 left, 1 right, 2 stay, 3 speed up (+2 mph), 4 slow down (-2 mph), the
    lecture's order; the safety system may turn a lane change into "stay" and cap the speed
    (``info["action"]`` is the action taken).

    ## Observation Space
    ``Box`` of shape ((temporal_window + 1) * S + 5 * temporal_window,), float32, with
    S = (patches_ahead + patches_behind) * (2 * lanes_side + 1): the past ``temporal_window``
    patches, oldest first, then the current one (each row-major: rows from ahead to behind,
    lanes from left to right), then the one-hot actions chosen at those past steps, oldest
    first (zeros before the episode's first step). Values in mph: the car's speed, 80 when
    empty, 200 on the red car, 0 off the road; divided by 80 with ``normalize=True``.
    (ConvNetJS lists the same numbers newest first, interleaved.)

    ## Rewards
    The red car's speed this step over the speed limit, v / 80: the mean reward times 80 is
    the average speed, the lecture's score.

    ## Starting State
    Lane 3 (the middle; lanes 0-6 from the left) at 60 mph; the other cars in random 10-cell
    slots of the stretch, each at its own speed (40-70 mph), drawn from ``np_random``.

    ## Episode End
    Never terminated (no collision can happen); ``make("Highway-v0")`` truncates after 240
    steps (2 simulated minutes).

    Parameters
    ----------
    lanes_side : int in [0, 3], default 1
    patches_ahead : int in [0, 50], default 10
    patches_behind : int in [0, 10], default 0
        At least one of the two is > 0.
    temporal_window : int >= 0, default 3
        The defaults give the lecture's 135 inputs.
    n_cars : int in [0, 40], default 12
        Other cars on the simulated stretch (7 lanes x 93 cells).
    normalize : bool, default False
    render_mode : {None, "rgb_array"}
        ``render()`` returns the grid as a (480, 168, 3) image, the safety cells in red.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(
        self,
        *,
        lanes_side=1,
        patches_ahead=10,
        patches_behind=0,
        temporal_window=3,
        n_cars=12,
        normalize=False,
        render_mode=None,
    ):
        self._check_render_mode(render_mode)
        self.lanes_side = check_int("lanes_side", lanes_side, low=0, high=MAX_SIDE)
        self.patches_ahead = check_int("patches_ahead", patches_ahead, low=0, high=MAX_AHEAD)
        self.patches_behind = check_int("patches_behind", patches_behind, low=0, high=MAX_BEHIND)
        if self.patches_ahead + self.patches_behind == 0:
            check_int("patches_ahead + patches_behind", 0, low=1)
        self.temporal_window = check_int("temporal_window", temporal_window, low=0, high=100)
        self.n_cars = check_int("n_cars", n_cars, low=0, high=40)
        self.normalize = check_bool("normalize", normalize)
        self.patch_size = (self.patches_ahead + self.patches_behind) * (2 * self.lanes_side + 1)
        size = (self.temporal_window + 1) * self.patch_size + 5 * self.temporal_window
        scale = SPEED_LIMIT if self.normalize else 1.0
        self.action_space = Discrete(5)
        self.observation_space = Box(0.0, AGENT_VALUE / scale, shape=(size,), dtype=np.float32)
        self.steps = None  # None until reset

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.roads = Roads([place_cars(self.np_random, self.n_cars)])  # one road: (1, K)
        self.steps = 0
        from tinyrl.envs.highway_obs import InputWindow  # it imports this module

        self.window = InputWindow(self.temporal_window, self.normalize)
        self.window.start(self._patch())
        return self.window.obs()[0], {"speed": START_SPEED}

    def step(self, action):
        if type(action) is not int and not self.action_space.contains(action):
            self._refuse_action(action)
        if not 0 <= action < 5:
            self._refuse_action(action)
        if self.steps is None:
            raise ResetNeeded("Highway.step: call reset() before step()")
        u = self.np_random.random((1, 3, self.n_cars + 1))  # this step's draws
        taken = self.roads.advance(int(action), u)
        self.steps += 1
        self.window.push(self._patch(), [int(action)])
        speed = float(self.roads.v[0, 0])
        info = {"speed": speed, "action": int(taken[0, 0])}
        return self.window.obs()[0], speed / SPEED_LIMIT, False, False, info

    @property
    def grid(self):
        """The lecture's full map around the red car, (60, 7) in mph (:func:`occupancy_grid`)."""
        if self.steps is None:
            raise ResetNeeded("Highway.grid: call reset() first")
        from tinyrl.envs.highway_obs import occupancy_grid  # it imports this module

        r = self.roads
        return occupancy_grid(r.lane, r.x, r.v, r.active)[0, :, MAX_SIDE:-MAX_SIDE]

    def _patch(self):
        return self.roads.patch(self.lanes_side, self.patches_ahead, self.patches_behind)

    def render(self):
        if self.render_mode is None:
            return None
        from tinyrl.envs.highway_render import highway_frame

        return highway_frame(self)
