"""Deep Q-learning (DQN): Q-learning with a neural network, experience replay and a target net.

The lecture's algorithm (MIT 6.S094, "Deep Q-Learning Algorithm"; "Reinforcement learning
from zero to deep", "Fixed Target Q-Network"):

    initialise the replay memory D and Q_theta with random weights; theta^- <- theta
    repeat for every step:
        a = random with probability epsilon, else argmax_a Q_theta(s, a)
        take a, observe r, s'; store (s, a, r, s', terminated) in D
        every train_freq steps, gradient_steps times:
            sample a mini-batch of transitions from D
            y = r + gamma * max_a' Q_theta^-(s', a')      (y = r if s' is terminal)
            one gradient step on  L(theta) = mean (1/2) (y - Q_theta(s, a))^2
        every target_update_interval steps:  theta^- <- tau theta + (1 - tau) theta^-

Two details make or break an implementation, and the tests check both:

* The target ``y`` is a *label*: it is computed from the frozen weights theta^- and is not
  differentiated, so ``dL/dtheta = -(y - Q_theta(s, a)) dQ_theta(s, a)/dtheta``, and only the
  output ``Q(s, a)`` of the action actually taken receives a gradient.
* ``terminated`` (the pole fell: the value of s' is 0) stops the bootstrap;
  ``truncated`` (a time limit cut the episode) does not, since s' still has a future.

Options: the squared error (the default) or the Huber loss (its gradient is the TD error
clipped to [-1, 1]); double DQN (van Hasselt et al., 2016: the online network picks ``a'``,
the target network evaluates it; on by default); reward clipping, gradient-norm clipping,
Adam or RMSprop.

>>> from tinyrl.envs import make
>>> env = make("CartPole-v1")
>>> agent = DQN(env.observation_space, env.action_space, hidden=(32,), seed=0)
>>> obs, _ = env.reset(seed=0)
>>> agent.act(obs) in (0, 1), agent.epsilon
(True, 1.0)
"""
from __future__ import annotations

import dataclasses
import json

import numpy as np

from tinyrl.agents.dqn_config import LOSSES, OPTIMIZERS, DQNConfig, is_int
from tinyrl.agents.replay import ReplayBuffer
from tinyrl.agents.schedules import Linear
from tinyrl.nn import MLP
from tinyrl.nn.optim import clip_grad_norm

__all__ = ["DQN", "DQNConfig"]

def _check_spaces(observation_space, action_space):
    """(obs_shape, n_actions, first action) of a Box observation / Discrete action space."""
    n = getattr(action_space, "n", None)
    if not is_int(n) or getattr(action_space, "shape", ()) != ():
        raise TypeError(f"DQN needs a Discrete action space (one Q-value per action), got "
                        f"{action_space!r}; for continuous actions use a policy-gradient agent")
    shape = getattr(observation_space, "shape", None)
    if shape is None or len(shape) != 1 or not hasattr(observation_space, "low"):
        raise TypeError(f"DQN needs a Box observation space of shape (n_features,), got "
                        f"{observation_space!r}")
    return tuple(shape), int(n), int(getattr(action_space, "start", 0))


class DQN:
    """A DQN agent following the agent protocol of :func:`tinyrl.agents.train`.

    Parameters
    ----------
    observation_space : Box of shape (n_features,)
        tinyrl's or gymnasium's.
    action_space : Discrete
        One Q-value is learned per action; any other space raises ``TypeError``.
    config : DQNConfig, optional
        All hyper-parameters at once; keyword arguments override its fields.
    seed : int, optional
        Seeds the initial weights, the exploration and the replay sampling.
    **hyperparameters
        Any field of :class:`DQNConfig`, e.g. ``hidden=(64, 64), lr=5e-4, double=False``.

    Attributes
    ----------
    q_network, target_network : tinyrl.nn.MLP
        Q_theta and Q_theta^-, mapping (batch, n_features) to (batch, n_actions).
    buffer : ReplayBuffer
    steps : int
        Transitions observed so far (drives learning_starts, train_freq, epsilon).
    updates : int
        Gradient steps taken so far.
    epsilon : float
        The current exploration rate.
    """

    def __init__(self, observation_space, action_space, *, config: DQNConfig | None = None,
                 seed=None, **hyperparameters):
        if config is not None and not isinstance(config, DQNConfig):
            raise TypeError(f"config must be a DQNConfig, got {type(config).__name__}")
        unknown = set(hyperparameters) - {f.name for f in dataclasses.fields(DQNConfig)}
        if unknown:
            raise TypeError(f"unknown DQN hyper-parameter(s) {sorted(unknown)}; the fields of "
                            f"DQNConfig are {[f.name for f in dataclasses.fields(DQNConfig)]}")
        self.config = c = dataclasses.replace(config or DQNConfig(), **hyperparameters)
        self.observation_space, self.action_space = observation_space, action_space
        self.obs_shape, self.n_actions, self._first_action = _check_spaces(observation_space,
                                                                           action_space)
        self.seed = seed
        net_seed, buffer_seed, act_seed = np.random.SeedSequence(seed).spawn(3)
        self.rng = np.random.default_rng(act_seed)
        self.q_network = MLP([self.obs_shape[0], *c.hidden, self.n_actions], activation="relu",
                             init=c.init, seed=net_seed.generate_state(1)[0], dtype=c.dtype)
        self.target_network = self.q_network.copy()       # theta^- <- theta
        self.buffer = ReplayBuffer(c.buffer_size, self.obs_shape, dtype=c.dtype,
                                   rng=np.random.default_rng(buffer_seed))
        self.optimizer = OPTIMIZERS[c.optimizer](lr=c.lr)
        self.loss = LOSSES[c.loss]
        self.epsilon_schedule = Linear(start=c.epsilon_start, end=c.epsilon_end,
                                       duration=c.exploration_steps)
        self.steps = 0
        self.updates = 0
        self.epsilon = self.epsilon_schedule(0)
        # preallocated arrays of the hot paths
        self._params = self.q_network.parameters()
        self._grads = self.q_network.gradients()
        self._batch = self.buffer.empty_batch(c.batch_size)
        self._grad_q = np.zeros((c.batch_size, self.n_actions), dtype=c.dtype)  # (B, A)
        self._obs_row = np.zeros((1, *self.obs_shape), dtype=c.dtype)  # (1, n_features)

    def __repr__(self):
        return (f"DQN(obs_shape={self.obs_shape}, n_actions={self.n_actions}, steps={self.steps}, "
                f"updates={self.updates}, epsilon={self.epsilon:.3g}, config={self.config})")

    # -- acting -------------------------------------------------------------------------
    def q_values(self, obs) -> np.ndarray:
        """Q_theta(s, .) of one observation (n_features,) or a batch (batch, n_features).

        Returns an ndarray of shape (n_actions,) or (batch, n_actions).
        """
        obs = np.asarray(obs, dtype=self.config.dtype)
        if obs.shape == self.obs_shape:
            return self.q_network.forward(obs[None])[0]
        if obs.ndim != 2 or obs.shape[1:] != self.obs_shape:
            raise ValueError(f"obs must have shape {self.obs_shape} or (batch, "
                             f"{self.obs_shape[0]}), got {obs.shape}")
        return self.q_network.forward(obs)

    def act(self, obs, explore: bool = True) -> int:
        """epsilon-greedy in Q_theta(obs, .) when ``explore``, else greedy (argmax).

        Parameters
        ----------
        obs : ndarray of shape (n_features,)
        explore : bool
        """
        # the EpsilonGreedy rule, checked first so that exploring steps skip the forward pass
        if explore and self.rng.random() < self.epsilon:
            return self._first_action + int(self.rng.integers(self.n_actions))
        if np.shape(obs) != self.obs_shape:
            raise ValueError(f"obs must have shape {self.obs_shape}, got {np.shape(obs)}")
        self._obs_row[0] = obs
        q = self.q_network.forward(self._obs_row)          # (1, n_actions)
        return self._first_action + int(q.argmax())

    # -- learning -----------------------------------------------------------------------
    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """Store the transition; train and update the target network when it is time.

        Returns
        -------
        dict
            ``{"loss", "td_error", "q"}`` of the last gradient step when one was taken on
            this step (loss, mean |y - Q(s, a)|, mean Q(s, a)), else ``{}``.
        """
        c = self.config
        self.buffer.add(obs, int(action) - self._first_action, reward, next_obs,
                        terminated, truncated)
        self.steps += 1
        self.epsilon = self.epsilon_schedule(self.steps)
        logs = {}
        if (self.steps >= c.learning_starts and self.steps % c.train_freq == 0
                and len(self.buffer) >= c.batch_size):
            for _ in range(c.gradient_steps):
                logs = self.update()
        if self.steps % c.target_update_interval == 0:
            self.sync_target()
        return logs

    def td_targets(self, rewards, next_obs, terminated) -> np.ndarray:
        """y = r + gamma * (1 - terminated) * max_a' Q_theta^-(s', a'), not differentiated.

        With ``double``: y = r + gamma * (1 - terminated) * Q_theta^-(s', argmax_a' Q_theta(s', a')).
        A truncated transition bootstraps like any non-terminal one.

        Parameters
        ----------
        rewards : ndarray of shape (batch,)
        next_obs : ndarray of shape (batch, n_features)
        terminated : ndarray of shape (batch,), bool

        Returns
        -------
        ndarray of shape (batch,)
        """
        c = self.config
        if c.reward_clip is not None:
            rewards = np.clip(rewards, -c.reward_clip, c.reward_clip)  # the lecture's clipping
        q_next = self.target_network.forward(next_obs)               # (B, A), frozen theta^-
        rows = np.arange(len(q_next))
        if c.double:
            best = self.q_network.forward(next_obs).argmax(axis=1)   # (B,) online net picks a'
            v_next = q_next[rows, best]                              # target net evaluates it
        else:
            v_next = q_next.max(axis=1)                              # (B,)
        return rewards + c.gamma * v_next * ~np.asarray(terminated, dtype=bool)

    def loss_gradient(self, batch):
        """The TD loss of a batch and its gradient with respect to the Q-network's output.

        ``dL/dQ(s_i, a)`` is ``loss'(Q(s_i, a_i) - y_i) / batch`` for the taken action
        ``a = a_i`` and 0 for every other action: the target y is a constant.

        Parameters
        ----------
        batch : replay.Batch

        Returns
        -------
        loss : float
        grad_q : ndarray of shape (batch, n_actions)
            Reused by the next call; ``backward`` it right away.
        info : dict
            ``td_error`` (mean |y - Q(s, a)|) and ``q`` (mean Q(s, a)).
        """
        y = self.td_targets(batch.rewards, batch.next_obs, batch.terminated)  # (B,)
        q = self.q_network.forward(batch.obs)       # (B, A); the forward backward differentiates
        rows = np.arange(len(batch))
        q_taken = q[rows, batch.actions]            # Q_theta(s_i, a_i), (B,)
        loss, grad = self.loss.value_and_gradient(q_taken[:, None], y[:, None])  # grad (B, 1)
        grad_q = self._grad_q if len(batch) == len(self._grad_q) else np.zeros_like(q)
        grad_q.fill(0.0)
        grad_q[rows, batch.actions] = grad[:, 0]    # only Q(s, a) of the taken action
        td = y - q_taken
        return loss, grad_q, {"td_error": float(np.abs(td).mean()), "q": float(q_taken.mean())}

    def update(self) -> dict:
        """One gradient step on a mini-batch from the replay memory; returns its logs."""
        c = self.config
        batch = self.buffer.sample(c.batch_size, out=self._batch)
        loss, grad_q, info = self.loss_gradient(batch)
        self.q_network.backward(grad_q, input_grad=False)
        if c.max_grad_norm is not None:
            clip_grad_norm(self._grads, c.max_grad_norm)
        self.optimizer.step(self._params, self._grads)
        self.updates += 1
        return {"loss": loss, **info}

    def sync_target(self) -> None:
        """theta^- <- tau theta + (1 - tau) theta^- (a hard copy when tau = 1)."""
        self.target_network.load_parameters_from(self.q_network, tau=self.config.tau)

    # -- files --------------------------------------------------------------------------
    def save(self, path) -> None:
        """Save the hyper-parameters, the spaces and both networks' weights to one ``.npz``.

        The replay memory and the optimiser state are not saved: a loaded agent acts like
        the saved one, and continues learning with a fresh memory.
        """
        low, high = self.observation_space.low, self.observation_space.high
        meta = {"config": dataclasses.asdict(self.config), "n_actions": self.n_actions,
                "first_action": self._first_action, "steps": self.steps, "updates": self.updates,
                "seed": self.seed}
        arrays = {f"q/{k}": v for k, v in self._params.items()}
        arrays.update({f"target/{k}": v for k, v in self.target_network.parameters().items()})
        np.savez(path, __dqn__=np.array(json.dumps(meta)), obs_low=low, obs_high=high, **arrays)

    @classmethod
    def load(cls, path) -> "DQN":
        """A DQN saved by :meth:`save` (read with ``allow_pickle=False``)."""
        from tinyrl.envs.spaces import Box, Discrete

        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["__dqn__"]))
            config = DQNConfig(**{**meta["config"], "hidden": tuple(meta["config"]["hidden"])})
            agent = cls(Box(data["obs_low"], data["obs_high"], dtype=data["obs_low"].dtype),
                        Discrete(meta["n_actions"], start=meta["first_action"]),
                        config=config, seed=meta["seed"])
            for prefix, net in (("q/", agent.q_network), ("target/", agent.target_network)):
                net.set_parameters({k[len(prefix):]: data[k] for k in data.files
                                    if k.startswith(prefix)})
        agent.steps, agent.updates = meta["steps"], meta["updates"]
        agent.epsilon = agent.epsilon_schedule(agent.steps)
        return agent
