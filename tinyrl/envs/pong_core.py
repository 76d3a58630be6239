"""The rules of Pong as NumPy operations on N games at once (the engine of Pong and VectorPong).

One game is the N = 1 case of the same arrays, so :class:`tinyrl.envs.Pong` and
:class:`tinyrl.envs.VectorPong` play identical games for the same seeds: elementwise float
operations give the same bits on arrays of any length.

The court is the unit square, x from 0 (left) to 1 (right), y from 0 (top) to 1 (bottom),
whatever the frame size; ``frame_shape`` only sets how finely it is drawn. Per step:

    agent paddle (right):  y_a <- clip(y_a + v_a (a - 1), h, 1 - h)   a: 0 up, 1 stay, 2 down
    opponent (left):       y_o <- clip(y_o + clip(y_ball - y_o, -v_o, v_o), h, 1 - h)
    ball:                  (x, y) <- (x, y) + (vx, vy), reflected off the top and bottom walls
    paddle hit:            vx <- -vx,  vy <- max_vy * clip((y - y_paddle) / (h + r), -1, 1)
    point:                 the ball leaves the court: +1 past the opponent, -1 past the agent

The opponent tracks the ball, but its speed v_o is below the ball's steepest vertical speed
max_vy: only a ball hit near a paddle's end (a steep shot) can outrun it (the talk's point).
"""

from __future__ import annotations

import numpy as np

__all__ = ["PongCore"]

PADDLE_HALF = 0.1  # h: half the paddle's height (court units)
BALL_RADIUS = 0.0125  # r: half the ball's side
PADDLE_WIDTH = 0.025
AGENT_X = 0.95  # the agent paddle's left face (the ball's right edge hits it)
OPPONENT_X = 0.05  # the opponent paddle's right face
PADDLE_SPEED = 0.04  # the agent's paddle speed per step
BALL_VX = 0.03  # horizontal ball speed per step (about 30 steps from paddle to paddle)
MAX_VY = 0.045  # vertical ball speed after a hit at a paddle's very end
SERVE_VY = 0.01  # a serve heads up or down at most this fast (the opponent keeps up)


def _clip(x, low, high):
    """np.clip(x, low, high, out=x) for an array x (ten times faster on small arrays)."""
    return np.minimum(np.maximum(x, low, out=x), high, out=x)


class PongCore:
    """N games of Pong: state arrays of shape (N,), one generator per game, frames (N, H, W).

    Parameters
    ----------
    n : int
    frame_shape : (int, int)
    points_to_win : int
    opponent_speed : float
        v_o, the opponent paddle's top speed per step.
    """

    def __init__(self, n, frame_shape, points_to_win, opponent_speed):
        self.n, self.frame_shape = n, frame_shape
        self.points_to_win, self.opponent_speed = points_to_win, opponent_speed
        self.rngs = [np.random.default_rng() for _ in range(n)]
        z = np.zeros(n)
        self.ball_x, self.ball_y, self.vx, self.vy = z.copy(), z.copy(), z.copy(), z.copy()
        self.agent_y, self.opponent_y = z + 0.5, z + 0.5
        self.score = np.zeros((n, 2), dtype=np.int64)  # (N, 2): agent's points, opponent's
        H, W = frame_shape
        self._paddle_rows = max(1, round(2 * PADDLE_HALF * H))
        self._ball_rows = max(1, round(2 * BALL_RADIUS * H))
        self._ball_cols = max(1, round(2 * BALL_RADIUS * W))
        paddle_cols = max(1, round(PADDLE_WIDTH * W))
        self._agent_cols = np.arange(paddle_cols) + min(int(AGENT_X * W), W - paddle_cols)
        self._opponent_cols = np.arange(paddle_cols) + max(int(OPPONENT_X * W) - paddle_cols, 0)

    def new_game(self, games) -> None:
        """Start games ``games`` (int index array): score 0-0, paddles centred, a serve."""
        self.score[games] = 0
        self.agent_y[games] = 0.5
        self.opponent_y[games] = 0.5
        self.serve(games)

    def serve(self, games) -> None:
        """Put the ball of each game in ``games`` at the centre line, heading left or right.

        Three uniform draws from the game's own generator: the height (0.25 to 0.75), the
        direction and the vertical speed (up to max_vy / 2 either way).
        """
        for i in games:  # once per point, so a loop over the games that serve is cheap
            u = self.rngs[i].uniform(size=3)
            self.ball_x[i], self.ball_y[i] = 0.5, 0.25 + 0.5 * u[0]
            self.vx[i] = BALL_VX if u[1] < 0.5 else -BALL_VX
            self.vy[i] = SERVE_VY * (2 * u[2] - 1)

    def step(self, actions):
        """Advance every game by one step; returns the rewards, shape (N,) float64.

        Games whose point ended are served again; a game won (``points_to_win``) is not:
        the caller ends it.
        """
        h, r = PADDLE_HALF, BALL_RADIUS
        # np.minimum/np.maximum: np.clip costs ~10x more on arrays this small
        self.agent_y += PADDLE_SPEED * (actions - 1)  # 0 up (y shrinks), 1 stay, 2 down
        _clip(self.agent_y, h, 1 - h)
        v = self.opponent_speed
        self.opponent_y += np.minimum(np.maximum(self.ball_y - self.opponent_y, -v), v)
        _clip(self.opponent_y, h, 1 - h)
        x_old = self.ball_x.copy()
        self.ball_x += self.vx
        self.ball_y += self.vy
        # reflection off the walls: y -> 2 * wall - y, vy -> -vy
        for wall, beyond in ((r, self.ball_y < r), (1 - r, self.ball_y > 1 - r)):
            if beyond.any():
                self.ball_y[beyond] = 2 * wall - self.ball_y[beyond]
                self.vy[beyond] = -self.vy[beyond]
        # a paddle hit: the ball's leading edge crosses the paddle's face within its height
        for face, sign, paddle_y in ((AGENT_X, 1, self.agent_y), (OPPONENT_X, -1, self.opponent_y)):
            edge = face - sign * r  # where the ball's centre is when its edge touches the face
            crossing = (sign * (x_old - edge) <= 0) & (sign * (self.ball_x - edge) > 0)
            if not crossing.any():
                continue
            offset = self.ball_y - paddle_y
            hit = crossing & (sign * self.vx > 0) & (np.abs(offset) <= h + r)
            if hit.any():
                self.ball_x[hit] = 2 * edge - self.ball_x[hit]
                self.vx[hit] = -self.vx[hit]
                self.vy[hit] = MAX_VY * _clip(offset[hit] / (h + r), -1.0, 1.0)
        rewards = (self.ball_x < 0).astype(np.float64) - (self.ball_x > 1)  # (N,)
        scored = np.flatnonzero(rewards)
        if scored.size:
            self.score[scored, (rewards[scored] < 0).astype(np.int64)] += 1
            playing = self.score[scored].max(axis=1) < self.points_to_win
            self.serve(scored[playing])
        return rewards

    def won(self) -> np.ndarray:
        """(N,) bool: the games that reached ``points_to_win``."""
        return self.score.max(axis=1) >= self.points_to_win

    def draw(self, out) -> np.ndarray:
        """Draw every game into ``out`` of shape (N, H, W): 1 where a paddle or the ball is."""
        H, W = self.frame_shape
        out.fill(0)
        games = np.arange(self.n)[:, None, None]  # (N, 1, 1)
        P = self._paddle_rows
        for cols, y in ((self._agent_cols, self.agent_y), (self._opponent_cols, self.opponent_y)):
            top = _clip(np.rint((y - PADDLE_HALF) * H), 0, H - P).astype(np.int64)  # (N,)
            rows = top[:, None, None] + np.arange(P)[None, :, None]  # (N, P, 1)
            out[games, rows, cols[None, None, :]] = 1  # (N, P, paddle width)
        inside = np.flatnonzero((self.ball_x >= 0) & (self.ball_x <= 1))
        if inside.size:
            b_rows, b_cols = self._ball_rows, self._ball_cols
            top = _clip(np.floor((self.ball_y[inside] - BALL_RADIUS) * H), 0, H - b_rows)
            left = _clip(np.floor((self.ball_x[inside] - BALL_RADIUS) * W), 0, W - b_cols)
            rows = top.astype(np.int64)[:, None, None] + np.arange(b_rows)[None, :, None]
            cols = left.astype(np.int64)[:, None, None] + np.arange(b_cols)[None, None, :]
            out[inside[:, None, None], rows, cols] = 1  # (k, ball rows, ball cols)
        return out
