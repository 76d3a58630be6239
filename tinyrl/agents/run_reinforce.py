"""A complete REINFORCE job, as ``tinyrl train reinforce Pong-v0`` runs it: train, evaluate, save.

:func:`train_reinforce` plays ``num_envs`` games of :class:`~tinyrl.envs.VectorPong` at once
(frame differences, 40x40 by default) and trains a :class:`~tinyrl.agents.REINFORCE` with the
shared :func:`~tinyrl.agents.train_vector` loop for the whole budget, its learning rate
falling linearly from 3e-3 to 3e-4 over it (:data:`JOB_DEFAULTS`). At a constant 3e-3,
stopped by the rule after 2-5.3 M moves, seeds 32-34 played even (48-53 % of the points of
fresh games; seed 32's confirmations were still at 47-55 % after 5 M moves); resumed at
1e-3, seed 34 went from 51 % to 54-58 % (20 fresh games a probe) after 1.5 M more moves.

While it trains, a stop rule watches: the agent has won more than half of the points of its
last ``window`` training games, *and* then at least ``confirm_fraction`` (55 %) of the points
of ``confirm_games`` fresh games played with its sampled moves; a failed confirmation is
retried after ``window`` more games. When it first passes is recorded (``beaten_at``); it
ends training only with ``stop_when_beaten=True``, because a test retried until it passes
picks a lucky draw: ten games hold about 370 points, so a fraction has a standard error of
about 2.6 points, and seed 32 stopped on its 37th confirmation (55.5 %) and then won 47.9 %
of 10 other fresh games. The verdict is the evaluation's: ``eval_games`` other fresh games
with the sampled policy. It saves the model, the per-game points and the learning curve.
"""

from __future__ import annotations

import json
import os
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from tinyrl._checks import check_bool, check_int, check_number
from tinyrl.agents.history import History
from tinyrl.agents.reinforce import REINFORCE
from tinyrl.agents.vector_training import train_vector
from tinyrl.envs import VectorPong

__all__ = ["REINFORCERun", "train_reinforce", "points_per_game", "play_games", "DEFAULT_STEPS"]

DEFAULT_STEPS = 8_000_000  # moves: tuning seed 5 won 59 % of 30 fresh games' points after them
# The job's REINFORCE settings (notebook 07); lr_decay_moves is the budget. The dense first
# layer (sparse_input=False) is 1.27x faster here than the sparse one on 40x40 frame
# differences (60,000 moves: 7.5 s against 9.5 s of CPU); the two compute the same thing
# (tests/agents/test_reinforce_sparse.py).
JOB_DEFAULTS = {"batch_moves": 5000, "lr": 3e-3, "lr_end": 3e-4, "sparse_input": False}


def points_per_game(returns, points_to_win: int = 21):
    """(won, lost) points of games that ended at ``points_to_win``, from their returns.

    A game ends when one side has ``points_to_win``: the agent won ``P`` points if its return
    ``R = won - lost`` is positive, else ``P + R``. ``returns`` (games,) -> two (games,) arrays.
    """
    R = np.asarray(returns, dtype=np.float64)
    won = np.minimum(points_to_win, points_to_win + R)
    return won, won - R


def play_games(agent, n_games: int = 10, *, seed: int = 0, explore: bool = True, **pong_kwargs):
    """Play ``n_games`` full games (one per copy of a VectorPong); returns (won, lost) (games,).

    The frames have the agent's input shape unless ``pong_kwargs`` say otherwise."""
    pong_kwargs.setdefault("frame_shape", agent.obs_shape)
    envs = VectorPong(n_games, frame_difference=True, **pong_kwargs)
    obs, _ = envs.reset(seed=seed)
    won, lost = np.zeros(n_games), np.zeros(n_games)
    playing = np.ones(n_games, dtype=bool)
    while playing.any():
        obs, r, terminated, truncated, _ = envs.step(agent.act_batch(obs, explore=explore))
        won += (r > 0) & playing
        lost += (r < 0) & playing
        playing &= ~(terminated | truncated)
    return won, lost


@dataclass
class REINFORCERun:
    """What :func:`train_reinforce` returns.

    Attributes
    ----------
    agent : REINFORCE
    history : History
        One entry per game (returns = points won - points lost).
    won, lost : ndarray of shape (games,)
        Points of each training game.
    beaten_at : (moves, seconds) or None
        When the stop rule first passed: the last ``window`` games had more points won
        than lost, and then ``confirm_games`` fresh games at least ``confirm_fraction`` of
        them.
    confirmations : list of (moves, fraction)
        Every confirmation played: when, and the fraction of its points won.
    eval_won, eval_lost : ndarray of shape (eval_games,)
        Points of the fresh evaluation games (sampled moves, as in training).
    train_time : float
    stopped : bool
        The stop rule ended training (only with ``stop_when_beaten=True``); else it ran
        the whole budget (or ``max_seconds``), whatever ``beaten_at`` says.
    """

    agent: REINFORCE
    history: History
    won: np.ndarray
    lost: np.ndarray
    beaten_at: tuple | None
    eval_won: np.ndarray
    eval_lost: np.ndarray
    train_time: float
    confirmations: list = field(default_factory=list)
    stopped: bool = False  # the stop rule ended training (stop_when_beaten=True)

    @property
    def eval_fraction(self) -> float:
        """Fraction of the evaluation points won (> 0.5: the opponent is beaten)."""
        return float(self.eval_won.sum() / max(self.eval_won.sum() + self.eval_lost.sum(), 1))

    def summary(self) -> str:
        """One line: when the stop rule fired (if it did), and the evaluation's verdict.

        The verdict is the evaluation's alone: the stop rule retries its confirmation, so
        the confirmation that stopped the run is a lucky draw more often than not."""
        moves = self.history.total_steps
        if self.stopped:
            when = (
                f"the stop rule fired after {self.beaten_at[0]:,} moves ({self.beaten_at[1]:.0f} s)"
            )
        else:
            rule = (
                f"the stop rule first passed after {self.beaten_at[0]:,} moves"
                if self.beaten_at
                else "the stop rule never passed"
            )
            when = f"trained {moves:,} moves ({self.train_time:.0f} s; {rule})"
        won, lost = self.eval_won.sum(), self.eval_lost.sum()
        verdict = "the opponent is beaten" if won > lost else "the opponent is not beaten"
        return (
            f"REINFORCE on Pong-v0: {when}; {len(self.eval_won)} evaluation games: "
            f"{won:.0f} points won, {lost:.0f} lost ({self.eval_fraction:.1%}): {verdict}"
        )


def train_reinforce(
    *,
    steps: int = DEFAULT_STEPS,
    seed: int = 0,
    num_envs: int = 50,
    frame_shape=(40, 40),
    window: int = 10,
    confirm_games: int = 10,
    confirm_fraction: float = 0.55,
    eval_games: int = 10,
    stop_when_beaten: bool = False,
    max_seconds: float | None = None,
    pong_kwargs: dict | None = None,
    out=None,
    verbose: int = 1,
    **hyperparameters,
) -> REINFORCERun:
    """Train REINFORCE on ``num_envs`` Pong games at once; see the module docstring.

    ``out``: a folder for ``model.npz``, ``games.npz`` (points per game) and
    ``result.json`` (also written every 25 games while training runs);
    ``max_seconds`` stops training after that much wall-clock time; ``stop_when_beaten``
    stops it when the stop rule first passes; ``hyperparameters`` override
    :data:`JOB_DEFAULTS` and the fields of :class:`~tinyrl.agents.REINFORCEConfig` (the
    learning rate decays over ``steps`` unless ``lr_decay_moves`` says otherwise;
    ``lr_end=None`` keeps it constant).
    Confirmation games are seeded ``seed + 30_000 + 100 k`` (the k-th), the evaluation games
    ``seed + 10_000``; ``confirm_games=0`` stops on the training window alone, and
    ``confirm_fraction`` is the share of the confirmation games' points that must be won.
    ``pong_kwargs`` (e.g. ``points_to_win``, ``opponent_speed``) go to every game: training,
    confirmation and evaluation.
    """
    pong_kwargs = dict(pong_kwargs or {})
    steps = check_int("steps", steps, low=1)
    window = check_int("window", window, low=1)
    confirm_games = check_int("confirm_games", confirm_games, low=0)
    confirm_fraction = check_number("confirm_fraction", confirm_fraction, low=0.5, high=1)
    stop_when_beaten = check_bool("stop_when_beaten", stop_when_beaten)
    envs = VectorPong(num_envs, frame_shape=frame_shape, frame_difference=True, **pong_kwargs)
    points_to_win = pong_kwargs.get("points_to_win", 21)
    settings = {**JOB_DEFAULTS, **hyperparameters}
    if settings.get("lr_end") is not None:
        settings.setdefault("lr_decay_moves", steps)
    agent = REINFORCE(
        envs.single_observation_space, envs.single_action_space, seed=seed, **settings
    )
    beaten, confirmations = [], []
    start = time.perf_counter()
    next_try = {"game": window}  # the first game count at which the window may be checked

    def confirmed(moves) -> bool:
        if confirm_games == 0:
            return True
        seed_k = seed + 30_000 + 100 * len(confirmations)
        won, lost = play_games(agent, confirm_games, seed=seed_k, **pong_kwargs)
        fraction = float(won.sum() / max(won.sum() + lost.sum(), 1))
        confirmations.append((moves, fraction))
        return fraction >= confirm_fraction and won.sum() > lost.sum()

    def beaten_yet(event) -> bool:
        won, lost = points_per_game(event.history.returns[-window:], points_to_win)
        games = event.episode + 1
        if not beaten and games >= next_try["game"] and won.sum() > lost.sum():
            next_try["game"] = games + window  # a failed confirmation waits `window` games
            if confirmed(event.total_steps):
                beaten.append((event.total_steps, time.perf_counter() - start))
        elapsed = time.perf_counter() - start
        if out is not None and event.episode % 25 == 24:
            _save(out, seed, event.history, beaten, elapsed, None, confirmations, points_to_win)
        return (bool(beaten) and stop_when_beaten) or (
            max_seconds is not None and elapsed > max_seconds
        )

    history = train_vector(
        envs, agent, total_steps=steps, seed=seed, callbacks=[beaten_yet], verbose=verbose
    )
    train_time = time.perf_counter() - start
    won, lost = points_per_game(history.returns, points_to_win)
    eval_won, eval_lost = play_games(agent, eval_games, seed=seed + 10_000, **pong_kwargs)
    run = REINFORCERun(
        agent,
        history,
        won,
        lost,
        beaten[0] if beaten else None,
        eval_won,
        eval_lost,
        train_time,
        confirmations,
        stopped=bool(beaten) and stop_when_beaten,
    )
    if out is not None:
        _save(out, seed, history, beaten, train_time, agent, confirmations, points_to_win,
              eval_won, eval_lost)  # fmt: skip
    return run


def _save(out, seed, history, beaten, train_time, agent, confirmations, points_to_win,
          eval_won=(), eval_lost=()):  # fmt: skip
    """Write games.npz and result.json (and model.npz when ``agent`` is given) into ``out``."""
    out = pathlib.Path(out)
    os.makedirs(out, exist_ok=True)
    won, lost = points_per_game(history.returns, points_to_win)
    if agent is not None:
        agent.save(out / "model.npz")
    np.savez(out / "games.npz", won=won, lost=lost, lengths=history.lengths,
             eval_won=np.asarray(eval_won), eval_lost=np.asarray(eval_lost))  # fmt: skip
    evaluated = float(np.sum(eval_won) + np.sum(eval_lost))
    result = {
        "seed": seed, "moves": int(history.total_steps), "train_time": train_time,
        "beaten_at_moves": beaten[0][0] if beaten else None,
        "beaten_at_seconds": beaten[0][1] if beaten else None,
        "eval_fraction": float(np.sum(eval_won)) / evaluated if evaluated else None,
        "games": len(won), "finished": agent is not None,
        "confirmations": [[int(m), f] for m, f in confirmations],
    }  # fmt: skip
    (out / "result.json").write_text(json.dumps(result, indent=1))


def run_command(env_id: str, *, steps, seed: int, out, quiet: bool) -> int:
    """``tinyrl train reinforce Pong-v0``: train, print the result, save model and curve."""
    from tinyrl.plot.pong import save_points_curve

    if env_id != "Pong-v0":
        print(f"tinyrl train reinforce: only Pong-v0 is supported, got {env_id}")
        return 2
    run = train_reinforce(steps=steps or DEFAULT_STEPS, seed=seed, out=out, verbose=int(not quiet))
    print(run.summary())
    if len(run.won) == 0:
        moves = run.history.total_steps
        print(f"saved {out}/model.npz; no learning curve: no game finished in {moves:,} moves")
        return 0
    curve = save_points_curve(run.won, os.path.join(out, "learning_curve.png"))
    print(f"saved {out}/model.npz and {curve}")
    return 0
