"""Exercise 08, DeepTraffic: the input patch, the temporal window, the lane-change check, the score.

The student writes, on the lecture's grid (the (60, 7) map of ``Highway().grid`` in mph:
row 50 is the red car's front, rows 50-52 its cells, row 0 is 50 cells ahead):

- ``observation_patch(grid, lane, lanes_side, patches_ahead, patches_behind)``: the cells
  the network sees, 0 off the road (reference :func:`tinyrl.envs.highway_obs.grid_patch`);
- ``network_input(patches, actions)``: the temporal window, the patches oldest first then
  the one-hot past actions oldest first (reference :class:`~tinyrl.envs.highway_obs.InputWindow`);
- ``lane_change_allowed(grid, lane, direction)``: the safety system's check
  (reference :func:`tinyrl.envs.highway_obs.lane_change_allowed`);
- ``deeptraffic_score(speeds)``: the median of the runs' average speeds
  (reference :func:`tinyrl.envs.highway_score.protocol_score`).
"""

import numpy as np

from tinyrl.envs.highway_obs import InputWindow, grid_patch, lane_change_allowed
from tinyrl.envs.highway_score import protocol_score
from tinyrl.grading.spec import Check, Exercise, Mistake

EMPTY, RED_CAR = 80.0, 200.0


def random_grid(rng, n_cars=14):
    """A (60, 7) grid in mph: empty cells 80, cars of 3 cells at 40-70 mph, the red car."""
    grid = np.full((60, 7), EMPTY)
    lane = int(rng.integers(0, 7))
    grid[50:53, lane] = RED_CAR
    for _ in range(n_cars):
        row, other = int(rng.integers(0, 58)), int(rng.integers(0, 7))
        if np.all(grid[row : row + 3, other] == EMPTY):
            grid[row : row + 3, other] = 40.0 + 2 * int(rng.integers(0, 16))
    return grid, lane


# -- the input patch -----------------------------------------------------------------------
def patch_inputs(rng):
    grid, lane = random_grid(rng)
    lane = int(rng.choice([0, 1, 5, 6, lane]))  # near the edges: off-road cells
    return (grid, lane, int(rng.integers(1, 4)), int(rng.integers(3, 51)), int(rng.integers(1, 11)))


def ref_patch(grid, lane, lanes_side, patches_ahead, patches_behind):
    padded = np.pad(grid, ((0, 0), (3, 3)))[None]  # off-road columns read 0
    return grid_patch(padded, np.array([lane]), lanes_side, patches_ahead, patches_behind)[0]


def _patch_off_by_one(grid, lane, lanes_side, patches_ahead, patches_behind):
    padded = np.pad(grid, ((0, 0), (3, 3)))[None]
    shifted = np.concatenate([padded[:, 1:], padded[:, -1:]], axis=1)  # one row further back
    return grid_patch(shifted, np.array([lane]), lanes_side, patches_ahead, patches_behind)[0]


def _patch_mirrored(grid, lane, lanes_side, patches_ahead, patches_behind):
    return ref_patch(grid, lane, lanes_side, patches_ahead, patches_behind)[:, ::-1]


# -- the temporal window -------------------------------------------------------------------
def window_inputs(rng):
    T, S = int(rng.integers(1, 5)), int(rng.integers(3, 12))
    return rng.uniform(0, 80, size=(T + 1, S)), rng.integers(0, 5, size=T)


def ref_window(patches, actions):
    window = InputWindow(len(actions), normalize=False)
    window.start(patches[:1])
    for patch, action in zip(patches[1:], actions):
        window.push(patch[None], [int(action)])
    return window.obs()[0].astype(np.float64)


def _window_oldest_last(patches, actions):
    return ref_window(patches[::-1], actions[::-1])


# -- the lane-change check ----------------------------------------------------------------
def check_many(f, grids, lanes, directions):
    """The student's check on every situation: an array of bools."""
    return np.array([bool(f(g, int(lane), int(d))) for g, lane, d in zip(grids, lanes, directions)])


def lane_inputs(rng):
    """Twelve situations: free, a car beside, a car's tail just ahead of the front, a car just
    behind the tail, a car well clear ahead or behind, the edge of the road."""
    grids, lanes, directions = [], [], []
    fronts = [None, 50, 47, 46, 53, 54, 42, 56, None, 51, 47, 55]  # the other car's front row
    for i, front in enumerate(fronts):
        grid = np.full((60, 7), EMPTY)
        lane = int(rng.integers(1, 6)) if i != 8 else int(rng.choice([0, 6]))
        direction = int(rng.choice([-1, 1])) if i != 8 else (-1 if lane == 0 else 1)
        grid[50:53, lane] = RED_CAR
        if front is not None:
            grid[front : front + 3, lane + direction] = 40.0 + 2 * int(rng.integers(0, 16))
        grids.append(grid)
        lanes.append(lane)
        directions.append(direction)
    return np.stack(grids), np.array(lanes), np.array(directions)


def _into_a_tail(grid, lane, direction):
    target = lane + direction
    return 0 <= target < 7 and bool(np.all(grid[50:55, target] == EMPTY))  # not rows 48-49


# -- the score -----------------------------------------------------------------------------
def score_inputs(rng):
    runs, steps = int(rng.choice([4, 10])), int(rng.integers(50, 200))
    return (rng.uniform(30, 80, size=(runs, steps)) + rng.uniform(-10, 10, size=(runs, 1)),)


def _score_mean(speeds):
    averages = speeds.mean(axis=1)
    return float(averages.mean()), averages


def _score_of_all_steps(speeds):
    return float(np.median(speeds)), speeds.mean(axis=1)


EXERCISE = Exercise(
    id="08",
    title="DeepTraffic: the input patch, the temporal window, the safety check, the score",
    references=("tinyrl.envs",),
    checks=(
        Check(
            "observation_patch",
            "observation_patch",
            3,
            patch_inputs,
            ref_patch,
            description="rows ahead of the front then from the front back, lanes left to "
            "right, 0 off the road",
            mistakes=(
                Mistake(
                    "patch_off_by_one",
                    "your patch is one cell off along the "
                    "road: patches ahead are the rows above the front (row 50), "
                    "patches behind start at the front itself",
                    _patch_off_by_one,
                ),
                Mistake(
                    "lanes_mirrored",
                    "your patch has the lanes mirrored: the "
                    "first column is the leftmost lane, lane - lanes_side",
                    _patch_mirrored,
                ),
            ),
        ),
        Check(
            "network_input",
            "network_input",
            2,
            window_inputs,
            ref_window,
            description="the patches oldest first, then the one-hot actions oldest first",
            mistakes=(
                Mistake(
                    "window_oldest_last",
                    "your window is ordered oldest last: put "
                    "the oldest patch (and action) first and the current patch "
                    "last",
                    _window_oldest_last,
                ),
            ),
        ),
        Check(
            "lane_change_allowed",
            "lane_change_allowed",
            3,
            lane_inputs,
            lane_change_allowed,
            description="the target lane on the road, its cells from 2 ahead of the front "
            "to 2 behind the tail all empty",
            call=check_many,
            mistakes=(
                Mistake(
                    "into_a_tail",
                    "your check lets the car change lanes into the "
                    "tail of a car just ahead in the other lane: the cells the "
                    "car needs start SIDE_MARGIN = 2 rows ahead of its front",
                    _into_a_tail,
                ),
            ),
        ),
        Check(
            "deeptraffic_score",
            "deeptraffic_score",
            2,
            score_inputs,
            protocol_score,
            description="each run's average speed, and their median",
            mistakes=(
                Mistake(
                    "mean_of_runs",
                    "your score averages the runs; the lecture "
                    "takes the median of the runs' average speeds",
                    _score_mean,
                ),
                Mistake(
                    "median_of_steps",
                    "your score is the median over every step; "
                    "average each run first, then take the median of the runs",
                    _score_of_all_steps,
                ),
            ),
        ),
    ),
)
