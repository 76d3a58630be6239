"""The hyper-parameters of :class:`~tinyrl.agents.ppo.PPO`: a frozen dataclass checked on creation.

Two presets: :meth:`PPOConfig.thesis` is the racing thesis's ML-Agents configuration, field by
field; :meth:`PPOConfig.pendulum` is a configuration for gymnasium's Pendulum-v1 (how it was
chosen: its docstring). A bad value raises a ``ValueError`` naming the field.

>>> c = PPOConfig.thesis()
>>> c.batch_size, c.buffer_size, c.epsilon, c.beta, c.lam, c.gamma, c.lr, c.epochs
(1024, 10240, 0.2, 0.001, 0.95, 0.99, 0.0003, 3)
>>> c.hidden, c.time_horizon, c.lr_schedule, c.normalize_obs
((128, 128), 64, 'linear', True)
>>> PPOConfig(batch_size=100, buffer_size=1000).batch_size
100
>>> PPOConfig(batch_size=300, buffer_size=1000)
Traceback (most recent call last):
...
ValueError: batch_size: expected an int >= 1 that divides buffer_size = 1000, got 300
"""

from __future__ import annotations

from dataclasses import dataclass

from tinyrl._checks import (
    ArgumentTypeError,
    check_bool,
    check_choice,
    check_gamma,
    check_int,
    check_number,
    fail,
)

__all__ = ["PPOConfig", "ACTIVATIONS", "LR_SCHEDULES"]

ACTIVATIONS = ("tanh", "relu")
LR_SCHEDULES = ("linear", "constant")


@dataclass(frozen=True)
class PPOConfig:
    """The hyper-parameters of :class:`PPO`, one line each (thesis names in brackets).

    The defaults are Stable-Baselines3's PPO defaults (the tool a user would pick instead),
    except that observations are normalised.
    """

    hidden: tuple = (
        64,
        64,
    )  # hidden widths of the policy and of the value network [hidden_units, num_layers]
    activation: str = "tanh"  # hidden activation of both networks: "tanh" or "relu"
    lr: float = 3e-4  # Adam's learning rate at step 0 [learning_rate]
    lr_schedule: str = "linear"  # "linear": lr decays to 0 at total_steps; "constant"
    total_steps: int | None = None  # steps over which lr decays (None: constant lr)
    gamma: float = 0.99  # discount factor [gamma]
    lam: float = 0.95  # GAE's lambda [lambda]
    epsilon: float = 0.2  # clip range of the ratio, equation (23) [epsilon]
    beta: float = 0.0  # weight of the entropy bonus [beta]
    vf_coef: float = 0.5  # weight of the value loss 1/2 (V - R)^2
    buffer_size: int = 2048  # environment steps (all copies) per update [buffer_size]
    batch_size: int = 64  # samples per gradient step; must divide buffer_size [batch_size]
    epochs: int = 10  # passes over the buffer per update [num_epoch]
    time_horizon: int | None = None  # steps per copy after which GAE bootstraps [time_horizon]
    normalize_obs: bool = True  # observations standardised by running statistics [normalize]
    normalize_advantages: bool = True  # A standardised per minibatch
    normalize_rewards: bool = False  # rewards divided by the running std of the return
    max_grad_norm: float | None = 0.5  # clip the global gradient norm (None: no clipping)
    log_std_init: float = 0.0  # initial log sigma of the Gaussian policy
    sde_sample_freq: int | None = None  # gSDE: noise phi(s) E, E redrawn every k steps (gsde.py)
    dtype: str = "float64"  # "float64" or "float32"

    @classmethod
    def thesis(cls, **overrides) -> PPOConfig:
        """The thesis's configuration (its ``trainer_config.yaml``, ``MyAgentBehavior``).

        batch 1024, buffer 10240, epsilon 0.2, beta 1e-3, lambda 0.95, gamma 0.99, lr 3e-4
        decaying linearly, 3 epochs, 2 hidden layers of 128, time horizon 64, normalised
        observations. ML-Agents' other defaults of that version are kept as they were:
        no gradient clipping, advantages normalised. ``total_steps`` (the thesis's
        ``max_steps`` 1.5e6) is set by whoever knows the budget (``train_ppo`` does).
        """
        thesis = dict(
            batch_size=1024,
            beta=1e-3,
            buffer_size=10240,
            epsilon=0.2,
            hidden=(128, 128),
            lam=0.95,
            lr=3e-4,
            lr_schedule="linear",
            normalize_obs=True,
            epochs=3,
            time_horizon=64,
            gamma=0.99,
            max_grad_norm=None,
        )
        return cls(**{**thesis, **overrides})

    @classmethod
    def thesis_gail(cls, **overrides) -> PPOConfig:
        """The thesis's GAIL configuration (its ``GAIL.yaml``, ``CAIL``): :meth:`thesis`
        with beta 5e-3 and observations not normalised. (Its ``memory_size`` 256 belongs to
        a recurrent policy, which ``use_recurrent: false`` switches off.) The GAIL reward
        signal's own settings are :meth:`tinyrl.agents.gail.GAILConfig.thesis`.
        """
        return cls.thesis(**{"beta": 5e-3, "normalize_obs": False, **overrides})

    @classmethod
    def pendulum(cls, **overrides) -> PPOConfig:
        """A configuration for gymnasium's Pendulum-v1, with 4 copies (``num_envs=4``).

        rl-baselines3-zoo's Pendulum-v1 PPO entry: 1024 steps per copy per update,
        minibatches of 64, 10 epochs, lambda 0.95, lr 1e-3 decaying linearly, no entropy
        bonus, and its state-dependent exploration (gSDE, matrices redrawn every 4 steps:
        :mod:`tinyrl.agents.gsde`); observations normalised (zoo: not); gamma 0.98, not the
        zoo's 0.9. Without gSDE, on fresh seeds 11-15 with a 200k-step budget, 3 of 5
        reached a 20-episode greedy mean of -200; the others stayed on a plateau near -570
        and -590 from 50k steps on. With gSDE at gamma 0.9, fresh seeds 31-35 all left the
        plateau but ended at -158 to -258 (1 of 5 at -200). Gamma, on tuning seeds 0-4
        (final greedy means over 20 episodes): 0.9 gave -164, -166, -196, -216, -218; 0.95
        -150, -166, -172, -135, -205; 0.98 -143, -151, -175, -135, -201. (Also tried at 0.9:
        hidden (128, 128), no observation normalisation; neither helped.)
        """
        pendulum = dict(
            buffer_size=4096,
            batch_size=64,
            epochs=10,
            gamma=0.98,
            lam=0.95,
            lr=1e-3,
            beta=0.0,
            sde_sample_freq=4,
        )
        return cls(**{**pendulum, **overrides})

    def __post_init__(self):
        def set_(name, value):
            object.__setattr__(self, name, value)  # the dataclass is frozen

        hidden = self.hidden
        if isinstance(hidden, (str, bytes)) or not hasattr(hidden, "__iter__"):
            fail("hidden", "a tuple of ints >= 1", hidden, error=ArgumentTypeError)
        set_("hidden", tuple(check_int(f"hidden[{i}]", h, low=1) for i, h in enumerate(hidden)))
        check_choice("activation", self.activation, ACTIVATIONS)
        check_choice("lr_schedule", self.lr_schedule, LR_SCHEDULES)
        set_("lr", check_number("lr", self.lr, low=0, low_open=True))
        set_("total_steps", check_int("total_steps", self.total_steps, low=1, allow_none=True))
        set_("gamma", check_gamma(self.gamma))
        set_("lam", check_gamma(self.lam, "lam"))
        set_("epsilon", check_number("epsilon", self.epsilon, low=0, high=1, low_open=True))
        set_("beta", check_number("beta", self.beta, low=0))
        set_("vf_coef", check_number("vf_coef", self.vf_coef, low=0, low_open=True))
        set_("buffer_size", check_int("buffer_size", self.buffer_size, low=1))
        set_("epochs", check_int("epochs", self.epochs, low=1))
        batch = self.batch_size
        expected = f"an int >= 1 that divides buffer_size = {self.buffer_size}"
        set_("batch_size", check_int("batch_size", batch, low=1))
        if self.buffer_size % self.batch_size:  # a last, smaller minibatch would weigh more
            fail("batch_size", expected, batch)
        set_("time_horizon", check_int("time_horizon", self.time_horizon, low=1, allow_none=True))
        for name in ("normalize_obs", "normalize_advantages", "normalize_rewards"):
            set_(name, check_bool(name, getattr(self, name)))
        set_(
            "max_grad_norm",
            check_number(
                "max_grad_norm", self.max_grad_norm, low=0, low_open=True, allow_none=True
            ),
        )
        set_("log_std_init", check_number("log_std_init", self.log_std_init, low=-20, high=5))
        set_(
            "sde_sample_freq",
            check_int("sde_sample_freq", self.sde_sample_freq, low=1, allow_none=True),
        )
        check_choice("dtype", self.dtype, ("float32", "float64"))
