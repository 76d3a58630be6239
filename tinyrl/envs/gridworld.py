"""GridWorld: the lecture's robot in a room, and any grid drawn as an ASCII map.

>>> env = GridWorld(layout="4x3")                 # the room of the lecture
>>> env.shape, env.observation_space, env.action_labels
((3, 4), Discrete(11), ('up', 'right', 'down', 'left'))
>>> obs, info = env.reset(seed=0)
>>> env.cell_of(obs)                              # start: bottom left
(2, 0)
>>> env.render_ansi().splitlines()            # A: the agent
['...+', '.#.-', 'A...']
>>> mdp = env.mdp()                               # the exact model, for value iteration
>>> mdp.transitions.shape
(11, 4, 11)
"""

from __future__ import annotations

import warnings

import numpy as np

from tinyrl._checks import check_int, check_number, check_probability, fail
from tinyrl.envs.core import Env, ResetNeeded
from tinyrl.envs.grid_maps import LAYOUTS, open_grid_layout, parse_map
from tinyrl.envs.rendering import fill_circle
from tinyrl.envs.spaces import Discrete

__all__ = ["GridWorld"]

# (row, col) step of each action: 0 = up, 1 = right, 2 = down, 3 = left (clockwise, so the
# two perpendicular directions of action a are (a + 1) % 4 and (a + 3) % 4)
MOVES = np.array([[-1, 0], [0, 1], [1, 0], [0, -1]])
LABEL_LIMIT = 100_000  # states; above it the models carry no state_labels (memory)
LAYOUT_DEFAULTS = {"living_reward": -0.04, "success_prob": 0.8, "cliff_reward": -100.0}  # a map's
DENSE_LIMIT = 2000  # states; one (S, A, S) float64 array is 128 MB at 2000 states

# rgb_array colours
FREE, WALL, CLIFF, START = (245, 245, 245), (90, 90, 90), (120, 40, 40), (205, 220, 250)
EXIT_GOOD, EXIT_BAD, EXIT_ZERO, AGENT, LINE = (
    (90, 185, 90),
    (215, 80, 80),
    (230, 195, 70),
    (40, 80, 200),
    (160, 160, 160),
)


def slip_model(success_prob):
    """The lecture's slip model: the outcomes of one move as turns and their probabilities.

    The intended direction with probability ``success_prob``, each perpendicular one with
    ``(1 - success_prob) / 2`` (0.8 / 0.1 / 0.1 in the lecture); one outcome when
    ``success_prob == 1``.

    Returns
    -------
    turns : int ndarray of shape (K,)
        Added to the action, modulo 4: 0 = as intended, 1 = clockwise, 3 = anticlockwise.
    probabilities : ndarray of shape (K,)
    """
    if success_prob == 1.0:
        return np.array([0]), np.array([1.0])
    side = (1.0 - success_prob) / 2
    return np.array([0, 1, 3]), np.array([success_prob, side, side])


def _deprecated_slip(slip, success_prob):
    """``(name, value)`` of the success probability given: ``slip=`` (its old name, with a
    DeprecationWarning, and named in error messages) or ``success_prob=``."""
    if slip is None:
        return "success_prob", success_prob
    if success_prob is not None:
        fail("slip", "nothing when success_prob is given (slip is its deprecated name)", slip)
    warnings.warn(_SLIP_DEPRECATED, DeprecationWarning, stacklevel=3)
    return "slip", slip


_SLIP_DEPRECATED = (
    "GridWorld: slip= is deprecated, use success_prob= (the same number: the probability "
    "that a move goes where intended); slip= goes in the next release"
)


class GridWorld(Env):
    """An agent moving up / right / down / left on a grid of cells.

    ## Action Space
    ``Discrete(4)``: 0 = up, 1 = right, 2 = down, 3 = left (``action_labels``, and
    ``action_arrows`` for plots).

    ## Observation Space
    ``Discrete(n_states)``: the index of the agent's cell. States are the cells that are
    neither wall nor cliff, numbered row by row from the top left; ``cell_of(s)`` gives
    ``(row, col)``, ``state_of((row, col))`` the index.

    ## Transitions
    The intended move happens with probability ``success_prob``; each of the two
    perpendicular moves with probability ``(1 - success_prob) / 2`` (the lecture: 0.8 /
    0.1 / 0.1). A move into a
    wall or off the grid leaves the agent where it is. A move into a cliff cell puts the
    agent back on the start cell.

    ## Rewards
    The reward of a transition s -a-> s' is ``living_reward``, plus the exit reward of s'
    when s' is terminal (Russell & Norvig's convention, so that values match their
    published utilities); entering a cliff cell gives ``cliff_reward`` instead.

    ## Episode End
    Terminated on entering a terminal cell. No time limit unless one is given to ``make``.

    Parameters
    ----------
    layout : str or list of str, default "4x3"
        A layout name (``"4x3"``, ``"cliff"``) or an ASCII map (format in
        :mod:`tinyrl.envs.grid_maps`).
    living_reward : float, optional
        Reward of every step; default the layout's (-0.04 for "4x3", -1 for "cliff",
        -0.04 for a map given as strings).
    success_prob : float in [0, 1], optional
        Probability that a move goes where intended (1.0: deterministic moves); default the
        layout's (0.8, or 1.0 for "cliff").
    cliff_reward : float, optional
        Reward for entering a cliff cell; default -100.
    exit_rewards : dict of str to float, optional
        Extra terminal characters of the map and their exit rewards.
    render_mode : {None, "ansi", "rgb_array"}
    slip : float in [0, 1], optional
        Deprecated old name of ``success_prob`` (it was the probability of success, not of
        a slip); still accepted in this release, with a ``DeprecationWarning``.
    """

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}
    action_labels = ("up", "right", "down", "left")
    action_arrows = ("\u2191", "\u2192", "\u2193", "\u2190")

    def __init__(
        self,
        layout="4x3",
        *,
        living_reward=None,
        success_prob=None,
        cliff_reward=None,
        exit_rewards=None,
        render_mode=None,
        slip=None,
    ):
        self._check_render_mode(render_mode)
        if isinstance(layout, str):
            if layout not in LAYOUTS:
                fail(
                    "layout",
                    f"a layout name ({', '.join(map(repr, LAYOUTS))}) or a list of strings",
                    layout,
                )
            defaults = LAYOUTS[layout]
        else:
            defaults = {"layout": list(layout)}
        self.layout = list(defaults["layout"])
        success_name, success_prob = _deprecated_slip(slip, success_prob)
        given = {
            "living_reward": living_reward,
            "success_prob": success_prob,
            "cliff_reward": cliff_reward,
        }
        settings = {
            **LAYOUT_DEFAULTS,
            **defaults,
            **{name: value for name, value in given.items() if value is not None},
        }
        self.living_reward = check_number("living_reward", settings["living_reward"])
        self.success_prob = check_probability(success_name, settings["success_prob"])
        self.cliff_reward = check_number("cliff_reward", settings["cliff_reward"])
        self.grid = parse_map(self.layout, exit_rewards)
        self.shape = self.grid.shape
        self._build_tables()
        turns, probabilities = slip_model(self.success_prob)  # (K,), (K,)
        # (turn, c_k) with c_k the cumulative probability: step() takes the first turn with
        # u < c_k; the last c_k is inf, so round-off in the sum cannot leave u unmatched
        below = np.cumsum(probabilities).tolist()[:-1] + [np.inf]
        self._slip_table = list(zip(turns.tolist(), below, strict=True))
        self.observation_space = Discrete(self.n_states)
        self.action_space = Discrete(4)
        self.state = None
        self._done = True

    @property
    def slip(self) -> float:
        """Deprecated: :attr:`success_prob` (the probability that a move goes where
        intended), under its old name; warns."""
        warnings.warn(_SLIP_DEPRECATED, DeprecationWarning, stacklevel=2)
        return self.success_prob

    @classmethod
    def open_grid(cls, n: int, m: int | None = None, **kwargs) -> GridWorld:
        """An open ``n x m`` grid (default square): start bottom left, +1 exit top right.

        ``GridWorld.open_grid(1000)`` has a million states; use ``mdp(sparse=True)``.
        Keyword arguments go to the constructor.
        """
        return cls(open_grid_layout(n, m), **kwargs)

    # --- the state <-> cell maps and the move tables, built with array operations ----------
    def _build_tables(self):
        g = self.grid
        is_state = ~(g.is_wall | g.is_cliff)  # (rows, cols)
        self.state_cells = np.argwhere(is_state)  # (S, 2), row-major
        self.n_states = len(self.state_cells)
        self.state_index = np.full(self.shape, -1, dtype=np.int64)  # (rows, cols), -1: no state
        self.state_index[is_state] = np.arange(self.n_states)
        self.start_state = int(self.state_index[g.start])
        self.terminal = g.is_terminal[is_state]  # (S,) bool
        # Where each of the 4 moves leads from each state: target cell (S, 4, 2)
        target = self.state_cells[:, None, :] + MOVES[None, :, :]
        rows, cols = target[..., 0], target[..., 1]  # (S, 4) each
        inside = (rows >= 0) & (rows < self.shape[0]) & (cols >= 0) & (cols < self.shape[1])
        rows, cols = np.where(inside, rows, 0), np.where(inside, cols, 0)
        blocked = ~inside | g.is_wall[rows, cols]  # bump: stay put
        cliff = ~blocked & g.is_cliff[rows, cols]  # fall: back to start
        here = np.arange(self.n_states)[:, None]  # (S, 1)
        next_state = np.where(blocked, here, self.state_index[rows, cols])
        next_state[cliff] = self.start_state
        # R(s, a, s') = living reward + exit reward of s' if s' is terminal (R&N)
        reward = self.living_reward + np.where(blocked, 0.0, g.exit_reward[rows, cols])
        reward[cliff] = self.cliff_reward
        self.move_next, self.move_reward = next_state, reward  # (S, 4) each

    def cell_of(self, state) -> tuple:
        """``(row, col)`` of state index ``state``."""
        state = check_int("state", state, low=0, high=self.n_states - 1)
        row, col = self.state_cells[state]
        return int(row), int(col)

    def state_of(self, cell) -> int:
        """State index of ``cell = (row, col)``; walls and cliff cells are not states."""
        row, col = cell
        if (
            not (0 <= row < self.shape[0] and 0 <= col < self.shape[1])
            or self.state_index[row, col] < 0
        ):
            raise ValueError(
                f"GridWorld.state_of: cell {tuple(cell)!r} is not a state of this "
                f"{self.shape[0]}x{self.shape[1]} grid (outside, a wall or a cliff)"
            )
        return int(self.state_index[row, col])

    # --- the exact model ----------------------------------------------------------------------
    def mdp(self, *, sparse: bool = False):
        """The world's exact model, for the MDP solvers.

        Parameters
        ----------
        sparse : bool, default False
            False: a :class:`tinyrl.mdp.TabularMDP` with ``transitions`` and ``rewards`` of
            shape (S, A, S) (at most ``DENSE_LIMIT`` states). True: a
            :class:`tinyrl.mdp.SparseMDP` with ``successors``, ``probabilities`` and
            ``rewards`` of shape (S, A, K), one slot per slip outcome (K = 3, or 1 when
            ``success_prob == 1``); two slots may name the same successor.

        Notes
        -----
        Terminal states absorb with reward 0; ``discount=1.0`` (the lecture's room is
        undiscounted). ``state_labels`` are the ``(row, col)`` cells (None above
        ``LABEL_LIMIT`` states: a million tuples cost more than the model). When two
        outcomes of (s, a) reach the same s' with different rewards (falling off the cliff
        and bumping back onto the start cell), the dense ``rewards[s, a, s']`` is their
        probability-weighted mean, so the expected reward of every (s, a) is exact.
        """
        from tinyrl.mdp import SparseMDP

        turns, probabilities = slip_model(self.success_prob)  # (K,), (K,)
        directions = (np.arange(4)[:, None] + turns) % 4  # (A, K)
        successors = self.move_next[:, directions]  # (S, A, K)
        rewards = self.move_reward[:, directions]  # (S, A, K)
        probabilities = np.broadcast_to(probabilities, successors.shape)
        if not sparse and self.n_states > DENSE_LIMIT:
            raise ValueError(
                f"GridWorld.mdp: {self.n_states} states is too many for the dense "
                f"(S, A, S) model (limit {DENSE_LIMIT}); use mdp(sparse=True)"
            )
        model = SparseMDP(
            successors,
            probabilities,
            rewards,
            terminal=self.terminal,
            discount=1.0,
            action_labels=self.action_labels,
            state_labels=self._state_labels(),
        )
        return model if sparse else model.to_dense()

    def _state_labels(self):
        """``[(row, col), ...]`` per state, or None above LABEL_LIMIT states (use ``cell_of``)."""
        if self.n_states > LABEL_LIMIT:
            return None
        return list(map(tuple, self.state_cells.tolist()))

    # --- the environment ----------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.state = self.start_state
        self._done = False
        return self.state, {}

    def step(self, action):
        if not self.action_space.contains(action):
            self._refuse_action(action)
        if self._done:
            raise ResetNeeded(
                "GridWorld.step: the episode has ended (or reset() was never "
                "called); call reset() before step()"
            )
        u = self.np_random.random()  # slip_model's outcome k when u < c_k
        move = (int(action) + next(turn for turn, below in self._slip_table if u < below)) % 4
        s = self.state
        self.state = int(self.move_next[s, move])
        terminated = bool(self.terminal[self.state])
        self._done = terminated
        return self.state, float(self.move_reward[s, move]), terminated, False, {}

    # --- pictures -----------------------------------------------------------------------------
    def render(self):
        if self.render_mode == "ansi":
            return self.render_ansi()
        if self.render_mode == "rgb_array":
            return self.render_rgb()
        return None

    def render_ansi(self) -> str:
        """The map as text, the agent shown as ``A``; one line per row."""
        chars = self.grid.chars.copy()
        if self.state is not None:
            chars[self.cell_of(self.state)] = "A"
        return "".join("".join(row) + "\n" for row in chars)

    def render_rgb(self, cell_size: int = 48) -> np.ndarray:
        """The grid as an image of shape (rows * cell_size, cols * cell_size, 3), uint8."""
        g = self.grid
        colours = np.empty(self.shape + (3,), dtype=np.uint8)  # (rows, cols, 3)
        colours[:] = FREE
        colours[g.chars == "S"] = START
        colours[g.is_terminal & (g.exit_reward > 0)] = EXIT_GOOD
        colours[g.is_terminal & (g.exit_reward < 0)] = EXIT_BAD
        colours[g.is_terminal & (g.exit_reward == 0)] = EXIT_ZERO
        colours[g.is_cliff] = CLIFF
        colours[g.is_wall] = WALL
        image = colours.repeat(cell_size, axis=0).repeat(cell_size, axis=1)
        image[::cell_size, :] = LINE
        image[:, ::cell_size] = LINE
        if self.state is not None:
            row, col = self.cell_of(self.state)
            fill_circle(
                image, (row + 0.5) * cell_size, (col + 0.5) * cell_size, cell_size / 3, AGENT
            )
        return image
