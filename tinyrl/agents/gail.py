"""GAIL's discriminator and its reward, as plain functions first (the thesis, chapter 3.3.2).

Generative adversarial imitation learning (Ho & Ermon, 2016) as the thesis's trainer,
ML-Agents, implements it: a discriminator network D(s, a) in (0, 1), the probability that
the pair (s, a) came from the expert's demonstrations E rather than from the policy pi, is
trained to tell them apart, and the agent is rewarded for pairs D takes for the expert's.

With logits z = f(s, a) and D = sigmoid(z), the discriminator minimises the binary
cross-entropy with label 1 for expert pairs and 0 for the policy's:

    L_D = - mean_{(s,a) in E} log D(s, a) - mean_{(s,a) in pi} log(1 - D(s, a))
    dL_D/dz = (D - 1) / |E|   on expert pairs,     D / |pi|   on policy pairs

and the GAIL reward of a policy pair, scaled by the reward signal's strength (0.2 in the
thesis, beside the extrinsic reward's 1.0), is

    r_GAIL(s, a) = strength * (-log(1 - D(s, a))) = strength * log(1 + e^z)

Which form, and why: ML-Agents (hence the thesis) uses -log(1 - D), with D the expert
probability; it is >= 0 and grows without bound as D -> 1. Ho & Ermon's cost log D(s, a)
of the policy pair (reward -log D with their D = P(policy)) is the same function of the
expert probability, so the two agree; the other common form, log D_expert, is <= 0 and
would pay the car to end its episodes early (a crash stops the penalties), which on a race
track is the wrong lesson. It is computed from the logit as softplus(z), stably.

ML-Agents' discriminator also has a gradient penalty and an optional variational
bottleneck; neither is here (the thesis does not mention them).

>>> import numpy as np
>>> D = np.array([0.0, 0.5, 0.9])
>>> gail_reward(D, 0.2).round(4).tolist()
[0.0, 0.1386, 0.4605]
>>> round(discriminator_loss(np.array([0.0]), np.array([0.0])), 4)  # D = 1/2: 2 log 2
1.3863
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_finite_array, check_gamma, check_int, check_number, fail
from tinyrl.nn import MLP
from tinyrl.nn.activations import sigmoid
from tinyrl.nn.optim import Adam

__all__ = [
    "discriminator_loss",
    "discriminator_loss_gradient",
    "gail_reward",
    "gail_reward_from_logits",
    "check_strength",
    "Discriminator",
    "GAILConfig",
]

EPSILON = 1e-7  # D is kept below 1 - EPSILON, so -log(1 - D) stays finite


def discriminator_loss(z_expert, z_policy) -> float:
    """L_D from the logits of expert pairs (n_E,) and policy pairs (n_pi,).

    -log D = log(1 + e^-z) and -log(1 - D) = log(1 + e^z), with ``np.logaddexp``: no overflow.
    """
    return float(np.mean(np.logaddexp(0.0, -z_expert)) + np.mean(np.logaddexp(0.0, z_policy)))


def discriminator_loss_gradient(z_expert, z_policy):
    """(dL_D/dz on the expert pairs (n_E,), on the policy pairs (n_pi,)): (D - 1)/n_E, D/n_pi."""
    return (sigmoid(z_expert) - 1.0) / len(z_expert), sigmoid(z_policy) / len(z_policy)


def check_strength(strength, name="strength") -> float:
    """A reward signal's strength: a number >= 0 (a ValueError naming ``name`` otherwise)."""
    return check_number(name, strength, low=0)


def gail_reward(D, strength=0.2):
    """r_GAIL = strength * -log(1 - D): ``D`` (any shape) the discriminator's expert
    probability; D is kept below 1 - 1e-7. Increasing in D, 0 at D = 0."""
    D = np.minimum(np.asarray(D, dtype=np.float64), 1.0 - EPSILON)
    return check_strength(strength) * -np.log1p(-D)


def gail_reward_from_logits(z, strength=0.2):
    """r_GAIL from the logits: strength * log(1 + e^z) (= :func:`gail_reward` of sigmoid(z))."""
    return check_strength(strength) * np.logaddexp(0.0, z)


@dataclass(frozen=True)
class GAILConfig:
    """The GAIL reward signal's settings (the thesis's ``reward_signals`` of ``CAIL``).

    ``thesis()`` is the thesis's: strength 0.2 beside an extrinsic strength of 1.0, gamma
    0.99, a discriminator with hidden layers of ``encoding_size`` 128. The discriminator's
    own optimisation (Adam, lr 3e-4, ``epochs`` passes over each rollout in minibatches
    of ``batch_size`` policy pairs beside as many expert pairs) follows ML-Agents' defaults.
    """

    strength: float = 0.2  # weight of r_GAIL [gail: strength]
    extrinsic_strength: float = 1.0  # weight of the env's reward [extrinsic: strength]
    gamma: float = 0.99  # [gail: gamma]; one critic, so it must equal PPO's gamma
    encoding_size: int = 128  # hidden width of the discriminator [encoding_size]
    num_layers: int = 2  # hidden layers of the discriminator
    lr: float = 3e-4  # Adam's learning rate for the discriminator
    batch_size: int = 1024  # policy pairs per discriminator step (and as many expert pairs)
    epochs: int = 3  # passes over each rollout's pairs

    @classmethod
    def thesis(cls, **overrides) -> GAILConfig:
        """The thesis's GAIL reward signal (its defaults are the thesis's)."""
        return cls(**overrides)

    def __post_init__(self):
        def set_(name, value):
            object.__setattr__(self, name, value)  # the dataclass is frozen

        set_("strength", check_strength(self.strength))
        set_("extrinsic_strength", check_strength(self.extrinsic_strength, "extrinsic_strength"))
        set_("gamma", check_gamma(self.gamma))
        set_("encoding_size", check_int("encoding_size", self.encoding_size, low=1))
        set_("num_layers", check_int("num_layers", self.num_layers, low=1))
        set_("lr", check_number("lr", self.lr, low=0, low_open=True))
        set_("batch_size", check_int("batch_size", self.batch_size, low=1))
        set_("epochs", check_int("epochs", self.epochs, low=1))


class Discriminator:
    """D(s, a) = sigmoid(f(s, a)), an MLP on the concatenated pair, trained on L_D.

    Parameters
    ----------
    n_features, act_dim : int
        Sizes of an observation and an action; the input is their concatenation.
    hidden : tuple of int, default (128, 128)
    lr : float, default 3e-4
    scale : (centre, half_range) of arrays of shape (n_features + act_dim,), optional
        Fixed input scaling x -> (x - centre) / half_range (GAIL maps the spaces' bounds
        to [-1, 1]); default none.
    seed : int, optional

    >>> d = Discriminator(3, 1, hidden=(8,), seed=0)
    >>> d.probability(np.zeros((2, 3)), np.zeros((2, 1))).shape
    (2,)
    """

    def __init__(self, n_features, act_dim, *, hidden=(128, 128), lr=3e-4, scale=None, seed=None):
        self.n_features = check_int("n_features", n_features, low=1)
        self.act_dim = check_int("act_dim", act_dim, low=1)
        n_in = self.n_features + self.act_dim
        seed = check_int("seed", seed, low=0, allow_none=True)
        self.net = MLP([n_in, *hidden, 1], activation="relu", init="glorot", seed=seed)
        self.optimizer = Adam(lr=check_number("lr", lr, low=0, low_open=True))
        if scale is None:
            scale = (np.zeros(n_in), np.ones(n_in))
        self.mean = check_finite_array("scale[0]", scale[0], shape=(n_in,))
        self.std = check_finite_array("scale[1]", scale[1], shape=(n_in,))
        if np.any(self.std <= 0):
            fail("scale[1]", "standard deviations > 0", self.std)

    def _inputs(self, obs, actions):
        x = np.concatenate([np.asarray(obs, np.float64), np.asarray(actions, np.float64)], 1)
        return (x - self.mean) / self.std  # (b, n_features + act_dim)

    def logits(self, obs, actions):
        """z = f(s, a): obs (b, n_features), actions (b, act_dim) -> (b,)."""
        return self.net.forward(self._inputs(obs, actions))[:, 0]

    def probability(self, obs, actions):
        """D(s, a) = sigmoid(z), the probability that each pair is the expert's: (b,)."""
        return sigmoid(self.logits(obs, actions))

    def train_step(self, expert_obs, expert_actions, policy_obs, policy_actions) -> dict:
        """One Adam step on L_D; returns the loss and the mean D of each side before it.

        ``expert_estimate`` and ``policy_estimate`` are the thesis's training-graph curves
        "GAIL expert estimate" and "GAIL policy estimate".
        """
        n_e = len(expert_obs)
        x = np.vstack(
            [self._inputs(expert_obs, expert_actions), self._inputs(policy_obs, policy_actions)]
        )
        z = self.net.forward(x)[:, 0]  # (n_E + n_pi,)
        z_e, z_p = z[:n_e], z[n_e:]
        g_e, g_p = discriminator_loss_gradient(z_e, z_p)
        self.net.backward(np.concatenate([g_e, g_p])[:, None], input_grad=False)
        self.optimizer.step(self.net.parameters(), self.net.gradients())
        return {
            "discriminator_loss": discriminator_loss(z_e, z_p),
            "expert_estimate": float(sigmoid(z_e).mean()),
            "policy_estimate": float(sigmoid(z_p).mean()),
        }
