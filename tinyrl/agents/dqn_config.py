"""The hyper-parameters of :class:`~tinyrl.agents.dqn.DQN`: one frozen dataclass, checked on creation.

Every field has one line saying what it is; a bad value raises a ``ValueError`` that names the
field, the range it must lie in and the value it got, before any network is built.

>>> DQNConfig(hidden=(64, 64), lr=5e-4).hidden
(64, 64)
>>> DQNConfig(gamma=1.5)
Traceback (most recent call last):
...
ValueError: gamma must be a number in [0.0, 1.0], got 1.5
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl.nn import losses, optim
from tinyrl.nn.layers import INITIALISERS

__all__ = ["DQNConfig", "OPTIMIZERS", "LOSSES", "INITS", "is_int"]

OPTIMIZERS = {"adam": optim.Adam, "rmsprop": optim.RMSprop}
LOSSES = {"huber": losses.huber, "mse": losses.quadratic}
INITS = INITIALISERS  # Dense initialisers by name


@dataclass(frozen=True)
class DQNConfig:
    """The hyper-parameters of :class:`DQN`, one line each; validated on construction.

    The defaults are rl-baselines3-zoo's CartPole-v1 setting (rounds of 128 gradient steps
    every 256 environment steps, against a target network refreshed just before each round,
    since ``target_update_interval`` < ``train_freq``) with four changes: a 128-128
    network (half the time per step of 256-256), double DQN, the lecture's squared-error
    loss instead of Huber, and a learning rate of 1e-3 instead of 2.3e-3. The last two were
    chosen so that the policy *holds* once CartPole is solved (DQN's return is not
    monotone). With ``benchmarks/bench_dqn.py``'s protocol (50,000 steps, 100-episode
    greedy means), on the tuning seeds 100-119 every seed reached 475 and 19 of 20 were
    still at or above it at the end (Huber and 2.3e-3: 5 of 10 on seeds 100-109). On seeds
    0-19 and 200-219, not used for tuning, 40 of 40 reached 475 and 29 of 40 held it;
    Stable-Baselines3's zoo DQN, on the same seeds, 40 of 40 and 24 of 40.

    The lecture's one gradient step per environment step is ``train_freq=1,
    gradient_steps=1`` with, e.g., ``target_update_interval=500``.
    """

    hidden: tuple = (128, 128)      # widths of the Q-network's hidden ReLU layers
    init: str = "glorot"            # Dense initialiser: "glorot", "he", "normal" or "pytorch"
    lr: float = 1e-3                # learning rate of the optimiser
    optimizer: str = "adam"         # "adam" or "rmsprop"
    gamma: float = 0.99             # discount factor of the TD target
    buffer_size: int = 100_000      # capacity of the replay memory, in transitions
    batch_size: int = 64            # transitions per gradient step
    learning_starts: int = 1_000    # environment steps before the first gradient step
    train_freq: int = 256           # environment steps between two rounds of training
    gradient_steps: int = 128       # gradient steps per round of training
    target_update_interval: int = 10  # environment steps between target-network updates
    tau: float = 1.0                # 1: hard copy theta^- <- theta; < 1: soft (Polyak) update
    loss: str = "mse"               # "mse" (the lecture's (1/2)(y - Q)^2) or "huber"
    double: bool = True             # double DQN: online net picks a', target net evaluates it
    reward_clip: float | None = None  # clip rewards to [-c, c] in the target (c=1: the lecture's)
    max_grad_norm: float | None = 10.0  # clip the global gradient norm (None: no clipping)
    epsilon_start: float = 1.0      # exploration rate at step 0
    epsilon_end: float = 0.04       # exploration rate after the decay
    exploration_steps: int = 8_000  # environment steps of the linear decay of epsilon
    dtype: str = "float32"          # "float32" (fast) or "float64" (for gradient checks)

    def __post_init__(self):
        set_ = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen)
        hidden = self.hidden if isinstance(self.hidden, (tuple, list)) else (self.hidden,)
        if not all(is_int(h) and h > 0 for h in hidden):
            raise ValueError(f"hidden must be a tuple of positive ints, got {self.hidden!r}")
        set_("hidden", tuple(int(h) for h in hidden))
        for name in ("buffer_size", "batch_size", "train_freq", "gradient_steps",
                     "target_update_interval", "exploration_steps"):
            if not (is_int(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"{name} must be a positive int, got {getattr(self, name)!r}")
        if not (is_int(self.learning_starts) and self.learning_starts >= 0):
            raise ValueError(f"learning_starts must be an int >= 0, got {self.learning_starts!r}")
        _check_range("lr", self.lr, 0.0, None, low_open=True)
        _check_range("gamma", self.gamma, 0.0, 1.0)
        _check_range("tau", self.tau, 0.0, 1.0, low_open=True)
        _check_range("epsilon_start", self.epsilon_start, 0.0, 1.0)
        _check_range("epsilon_end", self.epsilon_end, 0.0, 1.0)
        for name in ("reward_clip", "max_grad_norm"):
            if getattr(self, name) is not None:
                _check_range(name, getattr(self, name), 0.0, None, low_open=True)
        for name, choices in (("optimizer", OPTIMIZERS), ("loss", LOSSES), ("init", INITS)):
            if getattr(self, name) not in choices:
                raise ValueError(f"{name} must be one of {sorted(choices)}, got {getattr(self, name)!r}")
        dtype = np.dtype(self.dtype).name if self.dtype in (np.float32, np.float64) else self.dtype
        if dtype not in ("float32", "float64"):
            raise ValueError(f"dtype must be 'float32' or 'float64', got {self.dtype!r}")
        set_("dtype", dtype)
        set_("double", bool(self.double))


def is_int(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def _check_range(name, value, low, high, low_open=False):
    """Raise a ValueError naming ``name`` unless ``value`` is a number in the range."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    ok = ok and (value > low if low_open else value >= low) and (high is None or value <= high)
    if not ok:
        interval = f"{'(' if low_open else '['}{low}, {'inf)' if high is None else f'{high}]'}"
        raise ValueError(f"{name} must be a number in {interval}, got {value!r}")
