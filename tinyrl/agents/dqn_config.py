"""The hyper-parameters of :class:`~tinyrl.agents.dqn.DQN`: a frozen dataclass checked on creation.

Every field has one line saying what it is; a bad value raises a ``ValueError`` that names the
field, the range it must lie in and the value it got, before any network is built. The
defaults are tuned for CartPole-v1 (how: ``benchmarks/bench_dqn.py``);
:meth:`DQNConfig.lecture` is the lecture's plain algorithm.

>>> DQNConfig(hidden=(64, 64), lr=5e-4).hidden
(64, 64)
>>> DQNConfig.lecture().train_freq, DQNConfig.lecture().double
(1, False)
>>> DQNConfig(gamma=1.5)
Traceback (most recent call last):
...
ValueError: gamma: expected a number in [0, 1], got 1.5
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import (
    check_bool,
    check_choice,
    check_gamma,
    check_int,
    check_number,
    check_probability,
    fail,
)
from tinyrl.nn import optim
from tinyrl.nn.layers import INITIALISERS

__all__ = ["DQNConfig", "OPTIMIZERS", "LOSSES", "INITS"]

OPTIMIZERS = {"adam": optim.Adam, "rmsprop": optim.RMSprop}
LOSSES = ("mse", "huber")  # the names dqn.q_loss_gradient knows
INITS = INITIALISERS  # Dense initialisers by name

_COUNTS = (
    "buffer_size",
    "batch_size",
    "train_freq",
    "gradient_steps",
    "target_update_interval",
    "exploration_steps",
)


@dataclass(frozen=True)
class DQNConfig:
    """The hyper-parameters of :class:`DQN`, one line each; validated on construction.

    The defaults (rl-baselines3-zoo's CartPole-v1 schedule of 128 gradient steps every 256
    environment steps, with a 128-128 network, double DQN, the squared error and lr 1e-3)
    were tuned on CartPole-v1; ``benchmarks/bench_dqn.py``'s docstring tells how.
    :meth:`lecture` gives the lecture's algorithm instead.
    """

    hidden: tuple = (128, 128)  # widths of the Q-network's hidden ReLU layers (any int sequence)
    init: str = "glorot"  # Dense initialiser: "glorot", "he", "normal" or "pytorch"
    lr: float = 1e-3  # learning rate of the optimiser
    optimizer: str = "adam"  # "adam" or "rmsprop"
    gamma: float = 0.99  # discount factor of the TD target
    buffer_size: int = 100_000  # capacity of the replay memory, in transitions
    batch_size: int = 64  # transitions per gradient step (at most buffer_size)
    learning_starts: int = 1_000  # environment steps before the first gradient step
    train_freq: int = 256  # environment steps between two rounds of training
    gradient_steps: int = 128  # gradient steps per round of training
    target_update_interval: int = 10  # environment steps between target-network updates (C)
    tau: float = 1.0  # 1: hard copy theta^- <- theta; < 1: soft (Polyak) update
    loss: str = "mse"  # "mse" (the lecture's (1/2)(y - Q)^2) or "huber"
    double: bool = True  # double DQN: online net picks a', target net evaluates it
    reward_clip: float | None = None  # clip rewards to [-c, c] in the target (lecture(): c=1)
    max_grad_norm: float | None = 10.0  # clip the global gradient norm (None: no clipping)
    epsilon_start: float = 1.0  # exploration rate at step 0
    epsilon_end: float = 0.04  # exploration rate after the decay
    exploration_steps: int = 8_000  # environment steps of the linear decay of epsilon
    dtype: str = "float32"  # "float32" (fast) or "float64" (for gradient checks)

    @classmethod
    def lecture(cls, **overrides) -> DQNConfig:
        """The lecture's DQN: after every environment step one gradient step on the squared
        error, against a target network copied (theta^- <- theta) every C = 500 steps, with
        rewards clipped to [-1, 1]; no double DQN, no gradient clipping. ``overrides``
        change any field, e.g. ``C``: ``DQNConfig.lecture(target_update_interval=1000)``.

        "Reinforcement learning from zero to deep" (``seeds/002``) counts reward clipping
        among Deep Q-learning's three techniques, with experience replay and the fixed
        target network (a positive reward becomes 1, a negative one -1: the same as
        clipping for Atari's whole-point scores); CartPole's rewards of 1 are unchanged.
        What the preset keeps of the defaults: the gradient step is one of Adam (the
        lecture: "various variants of gradient descent"), and the first one waits for
        ``learning_starts`` = 1,000 transitions in the replay memory.
        """
        lecture = dict(
            train_freq=1,
            gradient_steps=1,
            target_update_interval=500,
            tau=1.0,
            double=False,
            loss="mse",
            reward_clip=1.0,
            max_grad_norm=None,
        )
        return cls(**{**lecture, **overrides})

    def __post_init__(self):
        def set_(name, value):
            object.__setattr__(self, name, value)  # the dataclass is frozen

        hidden = self.hidden
        if not (
            isinstance(hidden, (tuple, list, range))
            or (isinstance(hidden, np.ndarray) and hidden.ndim == 1)
        ):
            hidden = (hidden,)  # one int: one hidden layer
        try:
            set_("hidden", tuple(check_int("hidden", h, low=1) for h in hidden))
        except ValueError:
            fail("hidden", "a tuple of ints >= 1", self.hidden)
        for name in _COUNTS:
            set_(name, check_int(name, getattr(self, name), low=1))
        set_("learning_starts", check_int("learning_starts", self.learning_starts, low=0))
        if self.batch_size > self.buffer_size:  # else no batch is ever drawn: no learning
            fail("batch_size", f"an int <= buffer_size = {self.buffer_size}", self.batch_size)
        set_("lr", check_number("lr", self.lr, low=0, low_open=True))
        set_("gamma", check_gamma(self.gamma))
        set_("tau", check_number("tau", self.tau, low=0, high=1, low_open=True))
        set_("epsilon_start", check_probability("epsilon_start", self.epsilon_start))
        set_("epsilon_end", check_probability("epsilon_end", self.epsilon_end))
        for name in ("reward_clip", "max_grad_norm"):
            set_(
                name, check_number(name, getattr(self, name), low=0, low_open=True, allow_none=True)
            )
        check_choice("optimizer", self.optimizer, OPTIMIZERS)
        check_choice("loss", self.loss, LOSSES)
        check_choice("init", self.init, INITS)
        dtype = self.dtype
        if dtype is np.float32 or dtype is np.float64 or isinstance(dtype, np.dtype):
            dtype = np.dtype(dtype).name
        set_("dtype", check_choice("dtype", dtype, ("float32", "float64")))
        set_("double", check_bool("double", self.double))
