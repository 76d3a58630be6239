"""PPO's mathematics as plain functions, in the thesis's notation (chapter 3.2.5).

Generalised advantage estimation, GAE(gamma, lambda) (Schulman et al., 2016):

    delta_t = r_t + gamma (1 - terminated_t) V(s_{t+1}) - V(s_t)
    A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1},    done_t = terminated_t or truncated_t

The clipped surrogate objective, the thesis's equation (23), with r_t = pi_theta(a_t|s_t) /
pi_theta_old(a_t|s_t):

    L^CLIP = min( r_t A_t,  clip(r_t, 1 - epsilon, 1 + epsilon) A_t )          (23)
           = min( r_t A_t,  g(epsilon, A_t) ),
    g(epsilon, A) = (1 + epsilon) A if A >= 0 else (1 - epsilon) A

and its gradient dL/dr = A where r A < g(epsilon, A), 0 where the ratio is clipped in the
direction of the advantage (r > 1 + epsilon with A >= 0, r < 1 - epsilon with A < 0): there
the policy gains nothing by moving further from the old one.

The policies' log-probabilities and entropies, with their gradients: a diagonal Gaussian
N(mu, sigma^2), sigma = exp(log_std), for Box actions, and a categorical softmax(logits) for
Discrete ones.

>>> import numpy as np
>>> clipped_surrogate(np.array([0.5, 1.0, 1.5]), np.array([1.0, 1.0, 1.0]), 0.2).tolist()
[0.5, 1.0, 1.2]
>>> clipped_surrogate_gradient(np.array([0.5, 1.0, 1.5]), np.array([1.0, 1.0, 1.0]), 0.2).tolist()
[1.0, 1.0, 0.0]
"""

from __future__ import annotations

import math

import numpy as np

from tinyrl._checks import (
    ArgumentTypeError,
    check_finite_array,
    check_int,
    check_observation,
    config_from,
    fail,
)
from tinyrl.agents.gsde import (
    sample_exploration_matrices,
    sde_entropy,
    sde_entropy_gradient,
    sde_log_prob,
    sde_log_prob_gradient,
    sde_noise,
)
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.agents.ppo_parts import RunningMeanStd, check_spaces, flat_parameters, make_network
from tinyrl.agents.ppo_rollout import Rollout
from tinyrl.nn.optim import Adam, clip_grad_norm

__all__ = [
    "PPO",
    "PPOConfig",
    "gae",
    "g",
    "clipped_surrogate",
    "clipped_surrogate_g",
    "clipped_surrogate_gradient",
    "normalize_advantages",
    "gaussian_log_prob",
    "gaussian_log_prob_gradient",
    "gaussian_entropy",
    "categorical_log_prob",
    "categorical_log_prob_gradient",
    "categorical_entropy",
    "categorical_entropy_gradient",
]

LOG_2PI = math.log(2.0 * math.pi)


def gae(rewards, values, next_values, terminated, truncated, gamma, lam):
    """Advantages A_t by GAE(gamma, lambda), one backward pass over time.

    Parameters
    ----------
    rewards, values, next_values : ndarray of shape (T,) or (T, num_envs)
        r_t, V(s_t) and V(s_{t+1}); s_{t+1} is the true next state, also when the episode
        ended at t (a vector env's ``final_obs``), so a truncated step can bootstrap from it.
        Axis 0 is time; each column of a vector env is its own sequence.
    terminated : bool ndarray, same shape
        s_{t+1} is terminal: worth 0, so delta_t does not bootstrap.
    truncated : bool ndarray, same shape
        A time limit (or the end of a time horizon) cut the episode at s_{t+1}: delta_t
        bootstraps from V(s_{t+1}), but the trace stops, since row t+1 starts a new episode.
    gamma, lam : float
        Discount and GAE's lambda (lambda = 0: the TD error; 1: Monte Carlo minus V).

    Returns
    -------
    ndarray of the shape of ``rewards``
        A_t; A_t + V(s_t) is the lambda-return, the value network's target. After the last
        row A_T = 0, so the last row's advantage is its delta (bootstrapped from V(s_T)).
    """
    terminated = np.asarray(terminated, dtype=bool)
    done = terminated | np.asarray(truncated, dtype=bool)
    delta = rewards + gamma * ~terminated * next_values - values  # delta_t, (T, ...)
    advantages = np.zeros_like(delta, dtype=np.float64)
    running = np.zeros_like(advantages[0])  # A_{t+1}, (...)
    for t in range(len(delta) - 1, -1, -1):
        running = delta[t] + gamma * lam * ~done[t] * running
        advantages[t] = running
    return advantages


def g(epsilon, A):
    """The thesis's g(epsilon, A) = (1 + epsilon) A if A >= 0, else (1 - epsilon) A.

    ``A`` : ndarray of any shape; returns an ndarray of its shape.
    """
    return np.where(A >= 0, (1.0 + epsilon) * A, (1.0 - epsilon) * A)


def clipped_surrogate(ratio, A, epsilon):
    """L^CLIP per sample, equation (23): min(r A, clip(r, 1 - epsilon, 1 + epsilon) A).

    Parameters
    ----------
    ratio : ndarray of shape (batch,)
        r_t = pi_theta(a_t|s_t) / pi_theta_old(a_t|s_t) = exp(log pi - log pi_old).
    A : ndarray of shape (batch,)
        Advantages A_t.
    epsilon : float

    Returns
    -------
    ndarray of shape (batch,); PPO maximises its mean.
    """
    return np.minimum(ratio * A, np.clip(ratio, 1.0 - epsilon, 1.0 + epsilon) * A)


def clipped_surrogate_g(ratio, A, epsilon):
    """L^CLIP in the thesis's simplified form min(r A, g(epsilon, A)); equal to (23)."""
    return np.minimum(ratio * A, g(epsilon, A))


def clipped_surrogate_gradient(ratio, A, epsilon):
    """dL^CLIP/dr per sample: A where r A < g(epsilon, A), else 0 (clipped).

    Zero exactly where the ratio is past the clip range in the direction the advantage
    pushes it (r >= 1 + epsilon for A > 0, r <= 1 - epsilon for A < 0). Shapes as
    :func:`clipped_surrogate`.
    """
    return np.where(ratio * A < g(epsilon, A), A, 0.0)


def normalize_advantages(A):
    """(A - mean A) / (std A + 1e-8) over a minibatch (batch,): the step size of the policy
    then does not depend on the scale of the rewards."""
    return (A - A.mean()) / (A.std() + 1e-8)


# -- the Gaussian policy (Box actions) -------------------------------------------------------
def gaussian_log_prob(a, mu, log_std):
    """log N(a; mu, diag(sigma^2)) = sum_j [-z_j^2 / 2 - log sigma_j - log(2 pi) / 2],
    z_j = (a_j - mu_j) / sigma_j.

    Parameters
    ----------
    a, mu : ndarray of shape (batch, act_dim)
    log_std : ndarray of shape (act_dim,)
        log sigma, the same for every state (a learned parameter, not a network output).

    Returns
    -------
    ndarray of shape (batch,)
    """
    z = (a - mu) / np.exp(log_std)  # (B, act_dim)
    return -0.5 * (z * z).sum(axis=-1) - log_std.sum() - 0.5 * LOG_2PI * len(log_std)


def gaussian_log_prob_gradient(a, mu, log_std):
    """(d log pi / d mu, d log pi / d log_std) per sample: ((a - mu) / sigma^2, z^2 - 1),
    with z = (a - mu) / sigma; each of shape (batch, act_dim)."""
    inv_sigma = np.exp(-log_std)  # (act_dim,)
    z = (a - mu) * inv_sigma  # (B, act_dim)
    return z * inv_sigma, z * z - 1.0


def gaussian_entropy(log_std):
    """H = sum_j log sigma_j + log(2 pi e) / 2: the same in every state; dH/dlog_std = 1."""
    return float(np.sum(log_std) + 0.5 * (LOG_2PI + 1.0) * len(log_std))


# -- the categorical policy (Discrete actions) -----------------------------------------------
def _log_softmax(logits):
    shifted = logits - logits.max(axis=-1, keepdims=True)  # stable: no overflow in exp
    return shifted - np.log(np.exp(shifted).sum(axis=-1, keepdims=True))  # (B, n)


def categorical_log_prob(logits, actions):
    """log softmax(logits)[a]: ``logits`` (batch, n), int ``actions`` (batch,) -> (batch,)."""
    return _log_softmax(logits)[np.arange(len(actions)), actions]


def categorical_log_prob_gradient(logits, actions):
    """d log pi(a) / d logits = onehot(a) - pi, of shape (batch, n)."""
    grad = -np.exp(_log_softmax(logits))  # -pi, (B, n)
    grad[np.arange(len(actions)), actions] += 1.0
    return grad


def categorical_entropy(logits):
    """H = -sum_k pi_k log pi_k per row: (batch, n) -> (batch,)."""
    log_p = _log_softmax(logits)
    return -(np.exp(log_p) * log_p).sum(axis=-1)


def categorical_entropy_gradient(logits):
    """dH / d logits = -pi (log pi + H), of shape (batch, n)."""
    log_p = _log_softmax(logits)
    p = np.exp(log_p)
    H = -(p * log_p).sum(axis=-1, keepdims=True)  # (B, 1)
    return -p * (log_p + H)


# -- the agent -------------------------------------------------------------------------------
class PPO:
    """Proximal policy optimisation (PPO-Clip) with GAE, following the batch-agent protocol.

    The thesis's pseudocode: collect ``buffer_size`` steps with the current policy pi_old
    (from one env or a vector of copies: ``act_batch`` / ``observe_batch``); compute A_t by
    :func:`gae` with the value network V; then ``epochs`` passes over the buffer in shuffled
    minibatches of ``batch_size``, each one Adam step on

        loss = -mean L^CLIP(theta) - beta mean H[pi_theta] + vf_coef mean (V(s_t) - R_t)^2,

    R_t = A_t + V_old(s_t) (the lambda-return). ``act`` / ``observe`` are a batch of one, so
    the single-env ``train`` drives it too.

    **Box actions: clipped, not squashed.** The Gaussian sample a ~ N(mu(s), sigma^2) is
    stored and scored as drawn; the environment gets clip(a, low, high). Squashing with tanh
    would change the density (a Jacobian term in log pi) and leave the entropy without the
    closed form the exercise and the tests check; clipping keeps log pi Gaussian, and it is
    what ML-Agents (the thesis's trainer) and Stable-Baselines3 do.

    Parameters
    ----------
    observation_space : Box of shape (n_features,)
    action_space : Box of shape (act_dim,) or Discrete
    config : PPOConfig, optional
        All hyper-parameters (e.g. ``PPOConfig.thesis()``); keyword arguments override fields.
    seed : int >= 0, optional
        Seeds the initial weights, the action samples and the minibatch order.

    Attributes
    ----------
    policy, value : tinyrl.nn.MLP
        mu(s) (or the logits) of shape (batch, act_dim or n), and V(s) of shape (batch, 1).
    log_std : ndarray of shape (act_dim,), or (features, act_dim) with gSDE
        log sigma of the Gaussian policy (Box actions only); with ``sde_sample_freq`` set,
        the sigma of the exploration matrices (:mod:`tinyrl.agents.gsde`).
    steps, updates : int
        Environment steps observed (all copies) and updates (rollouts learned from).

    >>> from tinyrl.envs.spaces import Box
    >>> agent = PPO(Box(-1.0, 1.0, shape=(3,)), Box(-2.0, 2.0, shape=(1,)), seed=0)
    >>> agent.act_batch(np.zeros((4, 3))).shape
    (4, 1)
    """

    def __init__(self, observation_space, action_space, *, config=None, seed=None, **overrides):
        self.config = c = config_from("PPO", PPOConfig, config, overrides)
        self.observation_space, self.action_space = observation_space, action_space
        self.obs_shape, self.spec = check_spaces(observation_space, action_space)
        self.seed = check_int("seed", seed, low=0, allow_none=True)
        net_seed, act_seed, batch_seed = np.random.SeedSequence(self.seed).spawn(3)
        net_rng = np.random.default_rng(net_seed)
        self.rng = np.random.default_rng(act_seed)  # action samples
        self.batch_rng = np.random.default_rng(batch_seed)  # minibatch order
        d, dtype = self.obs_shape[0], np.dtype(c.dtype)
        self.policy = make_network(
            [d, *c.hidden, self.spec.size], c.activation, 0.01, net_rng, dtype
        )
        self.value = make_network([d, *c.hidden, 1], c.activation, 1.0, net_rng, dtype)
        if c.sde_sample_freq is not None and self.spec.discrete:
            fail("sde_sample_freq", "None for Discrete actions", c.sde_sample_freq)
        # log sigma: (act_dim,), or (features, act_dim) with gSDE (features: last hidden layer)
        shape = (c.hidden[-1] if c.hidden else d, self.spec.size)
        if c.sde_sample_freq is None:
            shape = shape[1:] if not self.spec.discrete else (0,)
        log_std = np.full(shape, c.log_std_init)
        # one vector of all weights and log sigma, one of their gradients (ppo_parts)
        self.theta, self.grad, self.log_std, self._dlog_std = flat_parameters(
            [self.policy, self.value], log_std
        )
        self.optimizer = Adam(lr=c.lr, eps=1e-5)
        self.obs_rms = RunningMeanStd(self.obs_shape)  # frozen during a rollout
        self.steps = self.updates = 0
        self.num_envs = self.rollout = None  # set by the first observe_batch
        self._last_raw = None  # the unclipped Gaussian sample of the last act_batch
        self._sde_matrices, self._sde_age = None, 0  # gSDE: E per copy, steps since drawn

    def __repr__(self):
        kind = "Discrete" if self.spec.discrete else "Box"
        return (
            f"PPO(obs_shape={self.obs_shape}, actions={kind}({self.spec.size}), "
            f"steps={self.steps}, updates={self.updates}, config={self.config})"
        )

    # -- acting -------------------------------------------------------------------------
    def normalize(self, obs):
        """Observations as the networks see them: standardised by the running statistics
        (frozen during a rollout, refreshed after each update), or as given."""
        return self.obs_rms.normalize(obs) if self.config.normalize_obs else obs

    def _check_obs(self, name, obs, n=None):
        """obs as a finite array of shape (n, *obs_shape) (any n if None); cheap per step."""
        obs = np.asarray(obs)
        if n is None:
            if obs.ndim != len(self.obs_shape) + 1:
                shape = ", ".join(map(str, self.obs_shape))
                raise ValueError(
                    f"{name}: expected an array of shape (batch, {shape}), got shape {obs.shape}"
                )
            n = len(obs)
        return check_observation(name, obs, (n, *self.obs_shape))

    def act_batch(self, obs, explore: bool = True):
        """Actions for a batch of observations (num_envs, n_features).

        ``explore``: a sample of pi(.|s) (Gaussian clipped to the bounds, or categorical);
        else the mean mu(s) (clipped) or the most probable action. Returns (num_envs,
        act_dim) actions in the space's dtype, or (num_envs,) ints.
        """
        obs = self._check_obs("obs", obs)
        out = self.policy.forward(self.normalize(obs))  # mu or logits, (N, act_dim or n)
        spec = self.spec
        if spec.discrete:
            if not explore:
                return out.argmax(axis=1) + spec.start
            p = np.exp(out - out.max(axis=1, keepdims=True))
            cdf = np.cumsum(p / p.sum(axis=1, keepdims=True), axis=1)  # (N, n)
            a = (self.rng.random((len(out), 1)) > cdf).sum(axis=1)  # inverse-CDF sample
            return np.minimum(a, spec.size - 1) + spec.start
        if not explore:
            raw = out
        elif self.config.sde_sample_freq is None:
            raw = out + np.exp(self.log_std) * self.rng.standard_normal(out.shape)
        else:
            raw = out + self._state_dependent_noise(len(out))
        self._last_raw = raw
        return np.clip(raw, spec.low, spec.high).astype(spec.dtype)

    def _features(self):
        """phi(s): the input of the policy's output (Dense) layer at its last forward, (B, F)."""
        return next(layer for layer in reversed(self.policy.layers) if hasattr(layer, "W"))._x

    def _state_dependent_noise(self, n):
        """phi(s) E for n copies; each copy's E is redrawn every ``sde_sample_freq`` steps."""
        E = self._sde_matrices
        if E is None or len(E) != n or self._sde_age >= self.config.sde_sample_freq:
            E = self._sde_matrices = sample_exploration_matrices(self.rng, self.log_std, n)
            self._sde_age = 0
        self._sde_age += 1
        return sde_noise(self._features(), E)

    def act(self, obs, explore: bool = True):
        """One action for one observation (n_features,): an int, or an (act_dim,) array."""
        obs = check_observation("obs", obs, self.obs_shape)  # names the user's shape
        a = self.act_batch(obs[None], explore)[0]
        return int(a) if self.spec.discrete else a

    # -- learning -----------------------------------------------------------------------
    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """One transition as a batch of one (:meth:`observe_batch`)."""
        action = np.asarray(action)
        shape_ok = action.shape == (() if self.spec.discrete else (self.spec.size,))
        return self.observe_batch(
            np.asarray(obs)[None],
            action[None] if shape_ok else action,
            np.array([reward], dtype=object),
            np.asarray(next_obs)[None],
            np.array([terminated]),
            np.array([truncated]),
            _names=("obs", "action", "reward", "next_obs", "terminated", "truncated"),
        )

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated, *, _names=None):
        """Store one vector step; after ``buffer_size // num_envs`` of them, learn.

        Row i is copy i's transition; ``next_obs[i]`` is its true next observation (the
        last one when the episode ended). Returns the update's scalars when this step
        filled the buffer (``policy_loss``, ``value_loss``, ``entropy``, ``approx_kl``,
        ``clip_fraction``, ``lr``), else ``{}``.
        """
        names = _names or ("obs", "actions", "rewards", "next_obs", "terminated", "truncated")
        obs = self._check_obs(names[0], obs)
        n = len(obs)
        if self.num_envs is None:
            self._allocate(n)
        if n != self.num_envs:
            raise ValueError(
                f"{names[0]}: expected a batch of {self.num_envs} observations (one per copy, as "
                f"in the first batch), got shape {obs.shape}"
            )
        next_obs = self._check_obs(names[3], next_obs, n)
        raw = self._check_actions(names[1], actions, n)
        rewards = check_finite_array(names[2], rewards, shape=(n,))
        flags = [np.asarray(f) for f in (terminated, truncated)]
        for name, f in zip(names[4:], flags):
            if f.shape != (n,) or f.dtype != np.bool_:
                fail(name, f"a bool array of shape ({n},)", f, error=ArgumentTypeError)
        terminated, truncated = flags
        rollout = self.rollout
        rollout.add(obs, self.normalize(obs), self.normalize(next_obs), raw, rewards, *flags)
        self.steps += n
        if not rollout.full:
            return {}
        rollout.t = 0
        return self.update()

    def _allocate(self, n):
        c, spec = self.config, self.spec
        self.rollout = Rollout(
            n,
            c.buffer_size,
            self.obs_shape,
            () if spec.discrete else (spec.size,),
            np.int64 if spec.discrete else np.float64,
            dtype=np.dtype(c.dtype),
            gamma=c.gamma,
            time_horizon=c.time_horizon,
            normalize_rewards=c.normalize_rewards,
        )
        self.num_envs = n

    def _check_actions(self, name, actions, n):
        spec = self.spec
        if spec.discrete:
            a = np.asarray(actions)
            if a.shape != (n,) or a.dtype.kind not in "iu":
                fail(name, f"an int array of shape ({n},)", actions, error=ArgumentTypeError)
            if np.any(a < spec.start) or np.any(a >= spec.start + spec.size):
                fail(name, f"actions in [{spec.start}, {spec.start + spec.size - 1}]", a)
            return a - spec.start
        a = check_finite_array(name, actions, shape=(n, spec.size))
        last = self._last_raw
        if last is not None and last.shape == a.shape:
            if np.array_equal(np.clip(last, spec.low, spec.high).astype(spec.dtype), a):
                return last  # the action act_batch sampled, before clipping: what pi scored
        return a

    def log_prob_and_entropy(self, out, actions):
        """(log pi(a|s) of shape (batch,), mean entropy) from the policy output ``out``."""
        if self.spec.discrete:
            return categorical_log_prob(out, actions), float(categorical_entropy(out).mean())
        if self.config.sde_sample_freq is not None:  # phi of the forward that gave ``out``
            phi = self._features()
            return sde_log_prob(actions, out, phi, self.log_std), sde_entropy(phi, self.log_std)
        return gaussian_log_prob(actions, out, self.log_std), gaussian_entropy(self.log_std)

    def _policy_output_gradient(self, out, actions, dloss_dlogp):
        """dloss/d out (batch, size) and dloss/d log_std; loss includes -beta mean H."""
        beta, B = self.config.beta, len(out)
        if self.spec.discrete:
            grad = dloss_dlogp[:, None] * categorical_log_prob_gradient(out, actions)
            return grad - beta / B * categorical_entropy_gradient(out), None
        if self.config.sde_sample_freq is not None:
            phi = self._features()
            dmu, dlog_std = sde_log_prob_gradient(actions, out, phi, self.log_std, dloss_dlogp)
            return dloss_dlogp[:, None] * dmu, dlog_std - beta * sde_entropy_gradient(
                phi, self.log_std
            )
        dmu, dlog_std = gaussian_log_prob_gradient(actions, out, self.log_std)  # (B, act_dim)
        return dloss_dlogp[:, None] * dmu, dloss_dlogp @ dlog_std - beta  # dH/dlog_std = 1

    def update(self) -> dict:
        """Learn from the full buffer: GAE, then ``epochs`` passes of minibatch Adam steps."""
        c = self.config
        ro = self.rollout
        T, n = ro.rewards.shape
        B = T * n
        obs = ro.obs.reshape(B, -1)
        values = self.value.forward(obs)[:, 0].reshape(T, n)  # V_old(s_t)
        next_values = self.value.forward(ro.next_obs.reshape(B, -1))[:, 0].reshape(T, n)
        adv = gae(ro.rewards, values, next_values, ro.terminated, ro.truncated, c.gamma, c.lam)
        returns = (adv + values).reshape(B)  # R_t, the value targets
        adv = adv.reshape(B)
        actions = ro.actions.reshape(B, *ro.actions.shape[2:])
        old_logp, _ = self.log_prob_and_entropy(self.policy.forward(obs), actions)  # pi_old
        if c.lr_schedule == "linear" and c.total_steps is not None:
            self.optimizer.lr = c.lr * max(1.0 - self.steps / c.total_steps, 0.0)
        sums = dict.fromkeys(
            ("policy_loss", "value_loss", "entropy", "approx_kl", "clip_fraction"), 0.0
        )
        count = 0
        for _ in range(c.epochs):
            order = self.batch_rng.permutation(B)
            for start in range(0, B, c.batch_size):
                idx = order[start : start + c.batch_size]  # (b,)
                logs = self._minibatch_step(
                    obs[idx], actions[idx], adv[idx], returns[idx], old_logp[idx]
                )
                for k in sums:
                    sums[k] += logs[k]
                count += 1
        if c.normalize_obs:  # the statistics move only between rollouts
            self.obs_rms.update(ro.raw_obs.reshape(B, -1))
        self._sde_matrices = None  # gSDE: each rollout starts with new matrices
        self.updates += 1
        return {**{k: v / count for k, v in sums.items()}, "lr": self.optimizer.lr}

    def loss_gradient(self, obs, actions, A, R, old_logp) -> tuple[float, dict]:
        """The loss of one minibatch, its gradient written into ``self.grad``, and its logs.

        loss = -mean L^CLIP - beta H + vf_coef mean (V(s) - R)^2, with A standardised over
        the minibatch if ``normalize_advantages``. obs (b, n_features), actions (b, act_dim)
        or (b,), A, R and old_logp (b,).
        """
        c = self.config
        b = len(A)
        if c.normalize_advantages:
            A = normalize_advantages(A)
        out = self.policy.forward(obs)  # mu or logits, (b, size)
        logp, entropy = self.log_prob_and_entropy(out, actions)
        ratio = np.exp(logp - old_logp)  # r_t(theta), (b,)
        surrogate = clipped_surrogate(ratio, A, c.epsilon)  # L^CLIP, (b,)
        dloss_dlogp = -clipped_surrogate_gradient(ratio, A, c.epsilon) * ratio / b  # dr/dlogp = r
        grad_out, dlog_std = self._policy_output_gradient(out, actions, dloss_dlogp)
        self.policy.backward(grad_out, input_grad=False)
        if dlog_std is not None:
            self._dlog_std[...] = dlog_std
        v = self.value.forward(obs)[:, 0]  # V(s), (b,)
        self.value.backward((2.0 * c.vf_coef / b * (v - R))[:, None], input_grad=False)
        logs = {
            "policy_loss": -float(surrogate.mean()),
            "value_loss": float(np.mean((v - R) ** 2)),
            "entropy": entropy,
            "approx_kl": float(np.mean(ratio - 1.0 - (logp - old_logp))),  # >= 0, unbiased
            "clip_fraction": float(np.mean(np.abs(ratio - 1.0) > c.epsilon)),
        }
        loss = logs["policy_loss"] - c.beta * entropy + c.vf_coef * logs["value_loss"]
        return loss, logs

    def _minibatch_step(self, *minibatch) -> dict:
        _, logs = self.loss_gradient(*minibatch)
        if self.config.max_grad_norm is not None:
            clip_grad_norm({"theta": self.grad}, self.config.max_grad_norm)
        self.optimizer.step({"theta": self.theta}, {"theta": self.grad})
        return logs

    # -- files --------------------------------------------------------------------------
    def save(self, path) -> None:
        """Save the hyper-parameters, spaces, normalisation statistics and weights (``.npz``)."""
        from tinyrl.agents import ppo_files

        ppo_files.save(self, path)

    @classmethod
    def load(cls, path) -> PPO:
        """A PPO saved by :meth:`save`; any other file is a ``ValueError`` naming it."""
        from tinyrl.agents import ppo_files

        return ppo_files.load(cls, path)
