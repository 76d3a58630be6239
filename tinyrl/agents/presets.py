"""Per-environment settings of ``tinyrl train dqn ENV``: observation options, DQN fields, budget.

CartPole trains with :class:`~tinyrl.agents.dqn_config.DQNConfig`'s defaults and needs no row
here. ``Highway-v0`` (DeepTraffic) does: its network sees a taller patch than the lecture's
example (30 cells ahead, 3 from the front back, one lane to each side, one past input), its
inputs divided by the speed limit (``normalize``: inputs near 1, not 80), and its result is
the lecture's score (:func:`~tinyrl.envs.highway_score.evaluate_highway`, median of 10 runs
of 30 simulated minutes) rather than a mean return. The model kept is the best of the
checkpoints taken every 10,000 steps from 30,000 on, scored on validation roads
(``select_*``). What it scores after 200,000 steps (7.6 CPU minutes): 72.0, 71.8 and 70.2 mph
on fresh seeds 21-23, 70.1 on seed 0 (``notebooks/08_deeptraffic.py``).

>>> PRESETS["Highway-v0"].env_kwargs["normalize"]
True
>>> "CartPole-v1" in PRESETS
False
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Preset", "PRESETS", "HIGHWAY_INPUT", "HIGHWAY_DQN"]


@dataclass(frozen=True)
class Preset:
    """What ``train_dqn`` uses for one env id unless the caller says otherwise.

    Attributes
    ----------
    env_kwargs : dict
        Passed to ``make`` (and to the score).
    hyperparameters : dict
        Fields of :class:`~tinyrl.agents.dqn_config.DQNConfig`.
    steps : int
        The default budget of environment steps.
    eval_every, eval_episodes, final_episodes : int
        The periodic and final greedy evaluations of ``train_dqn``.
    score : str or None
        ``"highway"``: also score the agent by the lecture's protocol,
        ``score_runs`` runs of ``score_minutes`` simulated minutes (10 of 30).
    select_every, select_start, select_runs, select_minutes : int, int, int, float
        With ``score="highway"`` and ``select_every`` set, the model kept is the best of
        checkpoints taken every ``select_every`` steps from ``select_start`` on, scored by the
        same protocol on ``select_runs`` validation roads of ``select_minutes`` minutes
        (:class:`~tinyrl.agents.checkpoints.KeepBest`); ``None``: the last network.
    """

    env_kwargs: dict = field(default_factory=dict)
    hyperparameters: dict = field(default_factory=dict)
    steps: int = 50_000
    eval_every: int = 1_000
    eval_episodes: int = 10
    final_episodes: int = 100
    score: str | None = None
    score_runs: int = 10
    score_minutes: float = 30.0
    select_every: int | None = None
    select_start: int = 0
    select_runs: int = 5
    select_minutes: float = 10.0


HIGHWAY_INPUT = dict(
    lanes_side=1, patches_ahead=30, patches_behind=3, temporal_window=1, normalize=True
)
HIGHWAY_DQN = dict(hidden=(64, 64), lr=5e-4, gamma=0.95, exploration_steps=20_000, epsilon_end=0.02)

PRESETS = {
    "Highway-v0": Preset(
        env_kwargs=HIGHWAY_INPUT,
        hyperparameters=HIGHWAY_DQN,
        steps=200_000,
        eval_every=10_000,
        eval_episodes=2,
        final_episodes=10,
        score="highway",
        select_every=10_000,
        select_start=30_000,
    ),
}
