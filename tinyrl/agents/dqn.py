"""Deep Q-learning (DQN): Q-learning with a neural network, experience replay and a target net.

The lecture's algorithm (MIT 6.S094, "Deep Q-Learning Algorithm"; "Reinforcement learning
from zero to deep", "Fixed Target Q-Network"), as :meth:`DQNConfig.lecture` runs it:

    initialise the replay memory D and Q_theta with random weights; theta^- <- theta
    every step: a = epsilon-greedy in Q_theta(s, .); take a, observe r, s'; store it in D;
                once D holds learning_starts transitions, one gradient step on a
                mini-batch (s, a, r, s', terminated) from D:
                    y          = td_target(clip(r, -1, 1), Q_theta^-(s', .), terminated, gamma)
                    L, dL/dQ   = q_loss_gradient(Q_theta(s, .), a, y)
                    theta     <- one optimiser step on dL/dtheta (backprop of dL/dQ
                                 through Q_theta): Adam (or RMSprop), the lecture's
                                 "variants of gradient descent" theta - lr * dL/dtheta
                every C steps: theta^- <- theta

The target ``y`` is a *label* from the frozen theta^-: it is not differentiated, so only the
output Q(s, a) of the action taken gets a gradient. ``terminated`` (the pole fell: s' is worth
0) stops the bootstrap; ``truncated`` (a time limit cut the episode) does not. Options
(:class:`DQNConfig`): rounds of several gradient steps, double DQN, the Huber loss, reward
and gradient-norm clipping, soft target updates, Adam or RMSprop (the default is Adam).
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import (
    check_choice,
    check_index,
    check_int,
    check_observation,
    config_from,
)
from tinyrl.agents import dqn_files
from tinyrl.agents.dqn_config import LOSSES, OPTIMIZERS, DQNConfig
from tinyrl.agents.dqn_inputs import check_spaces
from tinyrl.agents.exploration import EpsilonGreedy
from tinyrl.agents.replay import ReplayBuffer
from tinyrl.agents.schedules import Linear
from tinyrl.nn import MLP
from tinyrl.nn.optim import clip_grad_norm

__all__ = ["DQN", "DQNConfig", "td_target", "double_td_target", "q_loss_gradient"]


def td_target(r, q_next, terminated, gamma):
    """The TD target  y = r + gamma * (1 - terminated) * max_a' Q_target(s', a').

    Parameters
    ----------
    r : ndarray of shape (batch,)
    q_next : ndarray of shape (batch, n_actions)
        Q_theta^-(s', .) from the target network: a constant, y is not differentiated.
    terminated : ndarray of shape (batch,), bool
        s' is terminal, so y = r. A truncated s' (time limit) is not terminal: it bootstraps.
    gamma : float

    Returns
    -------
    ndarray of shape (batch,)
    """
    not_terminal = ~np.asarray(terminated, dtype=bool)  # (1 - terminated), (B,)
    return r + gamma * q_next.max(axis=1) * not_terminal


def double_td_target(r, q_next, q_next_online, terminated, gamma):
    """Double DQN's target  y = r + gamma * (1 - terminated) * Q_target(s', a*),
    a* = argmax_a' Q_theta(s', a'): the online net picks a', the target net evaluates it
    (van Hasselt et al., 2016), which removes the upward bias of max. Shapes as
    :func:`td_target`; ``q_next_online`` is Q_theta(s', .), of shape (batch, n_actions).
    """
    best = q_next_online.argmax(axis=1)  # a*, (B,)
    not_terminal = ~np.asarray(terminated, dtype=bool)  # (1 - terminated), (B,)
    return r + gamma * q_next[np.arange(len(best)), best] * not_terminal


def q_loss_gradient(q, actions, y, loss="mse", *, out=None):
    """The TD loss of a batch and its gradient dL/dQ(s, .), the target y held constant.

    With delta_i = Q(s_i, a_i) - y_i:

        "mse":    L = 1/(2B) sum_i delta_i^2,   dL/dQ(s_i, a_i) = delta_i / B
        "huber":  L = 1/B sum_i (delta_i^2 / 2 if |delta_i| <= 1 else |delta_i| - 1/2),
                  dL/dQ(s_i, a_i) = clip(delta_i, -1, 1) / B

    and dL/dQ(s_i, a) = 0 for every other action a: only the action taken is in the loss.

    Parameters
    ----------
    q : ndarray of shape (batch, n_actions)
        Q_theta(s_i, .), the online network's output.
    actions : int ndarray of shape (batch,)
    y : ndarray of shape (batch,)
    loss : {"mse", "huber"}
    out : ndarray of shape (batch, n_actions), optional
        Written with the gradient and returned (a training loop reuses one array).

    Returns
    -------
    loss : float
    grad_q : ndarray of shape (batch, n_actions)
    """
    B = len(y)
    rows = np.arange(B)
    delta = q[rows, actions] - y  # (B,)
    if check_choice("loss", loss, LOSSES) == "mse":
        value, slope = 0.5 * float(np.vdot(delta, delta)) / B, delta
    else:
        abs_delta = np.abs(delta)
        value = float(np.where(abs_delta <= 1.0, 0.5 * delta * delta, abs_delta - 0.5).sum()) / B
        slope = np.clip(delta, -1.0, 1.0)
    grad_q = np.zeros_like(q) if out is None else out  # (B, A)
    grad_q.fill(0.0)
    grad_q[rows, actions] = slope / B
    return value, grad_q


class DQN:
    """A DQN agent following the agent protocol of :func:`tinyrl.agents.train`.

    Parameters
    ----------
    observation_space : Box of shape (n_features,)
        tinyrl's or gymnasium's.
    action_space : Discrete
        One Q-value is learned per action; any other space raises ``TypeError``.
    config : DQNConfig, optional
        All hyper-parameters at once (e.g. ``DQNConfig.lecture()``); keyword arguments
        override its fields.
    seed : int >= 0, optional
        Seeds the initial weights, the exploration and the replay sampling.
    **hyperparameters
        Any field of :class:`DQNConfig`, e.g. ``hidden=(64, 64), lr=5e-4, double=False``.

    Attributes
    ----------
    q_network, target_network : tinyrl.nn.MLP
        Q_theta and Q_theta^-, mapping (batch, n_features) to (batch, n_actions).
    buffer : ReplayBuffer
    exploration : EpsilonGreedy
        epsilon decays linearly over ``exploration_steps`` steps.
    steps, updates : int
        Transitions observed and gradient steps taken so far.
    epsilon : float
        The current exploration rate.

    >>> from tinyrl.envs import make
    >>> env = make("CartPole-v1")
    >>> agent = DQN(env.observation_space, env.action_space, hidden=(32,), seed=0)
    >>> obs, _ = env.reset(seed=0)
    >>> agent.act(obs) in (0, 1), agent.epsilon
    (True, 1.0)
    """

    def __init__(
        self,
        observation_space,
        action_space,
        *,
        config: DQNConfig | None = None,
        seed=None,
        **hyperparameters,
    ):
        self.config = c = config_from("DQN", DQNConfig, config, hyperparameters)
        self.observation_space, self.action_space = observation_space, action_space
        self.obs_shape, self.n_actions, self._first_action = check_spaces(
            observation_space, action_space
        )
        self.seed = seed = check_int("seed", seed, low=0, allow_none=True)
        net_seed, buffer_seed, act_seed = np.random.SeedSequence(seed).spawn(3)
        self.rng = np.random.default_rng(act_seed)
        self.q_network = MLP(
            [self.obs_shape[0], *c.hidden, self.n_actions],
            activation="relu",
            init=c.init,
            seed=net_seed.generate_state(1)[0],
            dtype=c.dtype,
        )
        self.target_network = self.q_network.copy()  # theta^- <- theta
        self.buffer = ReplayBuffer(
            c.buffer_size,
            self.obs_shape,
            dtype=c.dtype,
            n_actions=self.n_actions,
            rng=np.random.default_rng(buffer_seed),
        )
        self.optimizer = OPTIMIZERS[c.optimizer](lr=c.lr)
        self.exploration = EpsilonGreedy(
            Linear(start=c.epsilon_start, end=c.epsilon_end, duration=c.exploration_steps)
        )
        self.steps = 0
        self.updates = 0
        self.epsilon = self.exploration.rate(0)
        # preallocated arrays of the hot paths
        self._params = self.q_network.parameters()
        self._grads = self.q_network.gradients()
        self._batch = self.buffer.empty_batch(c.batch_size)
        self._grad_q = np.zeros((c.batch_size, self.n_actions), dtype=c.dtype)  # (B, A)
        self._obs_row = np.zeros((1, *self.obs_shape), dtype=c.dtype)  # (1, n_features)

    def __repr__(self):
        return (
            f"DQN(obs_shape={self.obs_shape}, n_actions={self.n_actions}, steps={self.steps}, "
            f"updates={self.updates}, epsilon={self.epsilon:.3g}, config={self.config})"
        )

    # -- acting -------------------------------------------------------------------------
    def q_values(self, obs) -> np.ndarray:
        """Q_theta(s, .) of one observation (n_features,) or a batch (batch, n_features).

        Returns an ndarray of shape (n_actions,) or (batch, n_actions).
        """
        obs = np.asarray(obs, dtype=self.config.dtype)
        if obs.shape == self.obs_shape:
            return self.q_network.forward(obs[None])[0]
        if obs.ndim != 2 or obs.shape[1:] != self.obs_shape:
            raise ValueError(
                f"obs: expected an array of shape {self.obs_shape} or (batch, "
                f"{self.obs_shape[0]}), got shape {obs.shape}"
            )
        return self.q_network.forward(obs)

    def act(self, obs, explore: bool = True) -> int:
        """epsilon-greedy in Q_theta(obs, .) when ``explore``, else greedy (argmax).

        Exploring steps skip the forward pass (but not the check of ``obs``). Network
        outputs hardly ever tie, so the greedy action is the first argmax (no tie-breaking
        draw).

        Parameters
        ----------
        obs : ndarray of shape (n_features,)
            Finite numbers; another shape, NaN or inf is a ``ValueError``.
        explore : bool
        """
        obs = check_observation("obs", obs, self.obs_shape)
        a = (
            self.exploration.random_action(self.rng, self.epsilon, self.n_actions)
            if explore
            else None
        )
        if a is None:
            self._obs_row[0] = obs
            a = int(self.q_network.forward(self._obs_row).argmax())  # (1, n_actions) -> index
        return self._first_action + a

    # -- learning -----------------------------------------------------------------------
    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """Store the transition; train and update the target network when it is time.

        An action outside the space, or a NaN or infinite observation or reward, is a
        ``ValueError`` (one of them would turn every weight into NaN).

        Returns
        -------
        dict
            ``{"loss", "td_error", "q"}`` of the last gradient step when one was taken on
            this step (loss, mean ``|y - Q(s, a)|``, mean Q(s, a)), else ``{}``.
        """
        c = self.config
        a = check_index("action", action, self.n_actions, start=self._first_action)
        self.buffer.add(obs, a, reward, next_obs, terminated, truncated)
        self.steps += 1
        self.epsilon = self.exploration.rate(self.steps)
        logs = {}
        if (
            self.steps >= c.learning_starts
            and self.steps % c.train_freq == 0
            and len(self.buffer) >= c.batch_size
        ):
            for _ in range(c.gradient_steps):
                logs = self.update()
        if self.steps % c.target_update_interval == 0:
            self.sync_target()
        return logs

    def update(self) -> dict:
        """One gradient step on a mini-batch from the replay memory; returns its logs."""
        c = self.config
        batch = self.buffer.sample(c.batch_size, out=self._batch)
        loss, grad_q, info = self.loss_gradient(batch)  # y, L and dL/dQ(s, .)
        self.q_network.backward(grad_q, input_grad=False)  # dL/dtheta
        if c.max_grad_norm is not None:
            clip_grad_norm(self._grads, c.max_grad_norm)
        self.optimizer.step(self._params, self._grads)
        self.updates += 1
        return {"loss": loss, **info}

    def td_targets(self, rewards, next_obs, terminated) -> np.ndarray:
        """y of shape (batch,): :func:`td_target` (or :func:`double_td_target`) of rewards
        (batch,) clipped to +-reward_clip if set, next_obs (batch, n_features), terminated
        (batch,), with the target network (and the online one for double DQN)."""
        c = self.config
        if c.reward_clip is not None:
            rewards = np.clip(rewards, -c.reward_clip, c.reward_clip)  # the lecture's clipping
        q_next = self.target_network.forward(next_obs)  # (B, A), frozen theta^-
        if c.double:
            return double_td_target(
                rewards, q_next, self.q_network.forward(next_obs), terminated, c.gamma
            )
        return td_target(rewards, q_next, terminated, c.gamma)

    def loss_gradient(self, batch):
        """``(loss, grad_q, info)`` of a ``replay.Batch``: :func:`q_loss_gradient` of Q_theta(s, .)
        against :meth:`td_targets`. ``grad_q`` (batch, n_actions) is reused by the next call
        (``backward`` it right away); ``info`` holds ``td_error`` (mean ``|y - Q(s, a)|``) and
        ``q`` (mean Q(s, a))."""
        y = self.td_targets(batch.rewards, batch.next_obs, batch.terminated)  # (B,)
        q = self.q_network.forward(batch.obs)  # (B, A); the forward backward differentiates
        out = self._grad_q if len(batch) == len(self._grad_q) else None
        loss, grad_q = q_loss_gradient(q, batch.actions, y, self.config.loss, out=out)
        q_taken = q[np.arange(len(batch)), batch.actions]  # Q_theta(s_i, a_i), (B,)
        return (
            loss,
            grad_q,
            {"td_error": float(np.abs(y - q_taken).mean()), "q": float(q_taken.mean())},
        )

    def sync_target(self) -> None:
        """theta^- <- tau theta + (1 - tau) theta^- (a hard copy when tau = 1)."""
        self.target_network.load_parameters_from(self.q_network, tau=self.config.tau)

    # -- files --------------------------------------------------------------------------
    def save(self, path) -> None:
        """Save the hyper-parameters, the spaces and both networks' weights to one ``.npz``.

        The replay memory and the optimiser state are not saved: a loaded agent acts like
        the saved one, and continues learning with a fresh memory.
        """
        dqn_files.save(self, path)

    @classmethod
    def load(cls, path) -> DQN:
        """A DQN saved by :meth:`save`; any other file is a ``ValueError`` naming it."""
        return dqn_files.load(cls, path)
