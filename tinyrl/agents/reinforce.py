"""REINFORCE: policy gradients from pixels, as the lecture's Pong agent learns.

The talk's algorithm (Gorner, "Tensorflow and deep reinforcement learning, without a PhD";
Karpathy's "Pong from pixels"), in its notation:

    s_t = frame_t - frame_{t-1}                          the difference of two frames
    pi(. | s_t) = softmax(W2 relu(W1 s_t))               200 hidden units, 3 moves: up, stay, down
    a_t ~ pi(. | s_t)                                    sampled, not the argmax
    G_t = r_t + gamma G_{t+1}, restarted (G = r_t) at every t where r_t != 0 (a point)
    G <- (G - mean(G)) / std(G)                          over the batch of moves
    loss = -sum_t G_t log pi(a_t | s_t)                  cross-entropy with the sampled move,
                                                         times that move's discounted reward
    dloss/dlogits_t = (pi(. | s_t) - onehot(a_t)) G_t    then backprop, one RMSprop step
                                                         per batch of ~20,000 moves

A move with positive G_t becomes more likely, one with negative G_t less likely.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tinyrl._checks import (
    check_finite_array,
    check_index,
    check_int,
    config_from,
    fail,
)
from tinyrl.agents.reinforce_config import REINFORCEConfig
from tinyrl.agents.reinforce_sparse import is_sparse, sparse_backward, sparse_forward
from tinyrl.nn import MLP
from tinyrl.nn.optim import Adam, RMSprop
from tinyrl.nn.serialization import load_npz, save_npz

__all__ = [
    "REINFORCE",
    "REINFORCEConfig",
    "discounted_returns",
    "normalise_returns",
    "policy_gradient_loss",
    "sample_actions",
    "softmax",
]


def softmax(logits):
    """pi = exp(z - max z) / sum exp(z - max z) along the last axis; (batch, n_actions)."""
    e = np.exp(logits - logits.max(axis=-1, keepdims=True))
    return e / e.sum(axis=-1, keepdims=True)


def sample_actions(pi, rng):
    """a_t ~ pi(. | s_t): one draw per row of pi (batch, n_actions); returns ints (batch,).

    Inverse-CDF sampling: a_t is the first action whose cumulative probability exceeds a
    uniform u_t (a loaded die, the talk's picture).
    """
    u = rng.random(len(pi))  # (B,)
    cdf = np.cumsum(pi, axis=1)  # (B, A)
    return np.minimum((u[:, None] >= cdf).sum(axis=1), pi.shape[1] - 1)


def discounted_returns(rewards, gamma, *, restart=True):
    """G_t = r_t + gamma G_{t+1} backwards over one episode; rewards (T,) -> G (T,).

    With ``restart``, G restarts at every reward: G_t = r_t wherever r_t != 0, so the moves
    of one point see only that point's reward (Pong's +-1). Without, the ordinary episodic
    return.
    """
    G = np.zeros(len(rewards))
    running = 0.0
    for t in reversed(range(len(rewards))):
        if restart and rewards[t] != 0:
            running = 0.0  # a point was scored: a new rally starts after t
        running = rewards[t] + gamma * running
        G[t] = running
    return G


def normalise_returns(G):
    """(G - mean G) / std G over the batch (only centred if every G is equal); (T,) -> (T,)."""
    G = np.asarray(G, dtype=np.float64) - np.mean(G)
    std = G.std()
    return G / std if std > 0 else G


def policy_gradient_loss(logits, actions, G):
    """loss = -sum_t G_t log pi(a_t | s_t) and its gradient (pi - onehot(a_t)) G_t.

    Parameters
    ----------
    logits : ndarray of shape (T, n_actions)
        The network's outputs z_t; pi = softmax(z_t).
    actions : int ndarray of shape (T,)
        The sampled moves a_t.
    G : ndarray of shape (T,)
        Each move's (normalised) discounted return, a constant.

    Returns
    -------
    loss : float
    grad_logits : ndarray of shape (T, n_actions)
    """
    T = len(actions)
    shifted = logits - logits.max(axis=1, keepdims=True)  # (T, A), stable log-softmax
    log_pi = shifted - np.log(np.exp(shifted).sum(axis=1, keepdims=True))  # (T, A)
    loss = -float(np.sum(G * log_pi[np.arange(T), actions]))
    grad = np.exp(log_pi)  # pi, (T, A)
    grad[np.arange(T), actions] -= 1.0  # pi - onehot(a_t)
    grad *= np.asarray(G)[:, None]  # times G_t
    return loss, grad.astype(logits.dtype, copy=False)


class REINFORCE:
    """A categorical policy on a tinyrl.nn MLP, learning by REINFORCE in batches of moves.

    Follows the batch-agent protocol of :func:`tinyrl.agents.train_vector`
    (``act_batch``/``observe_batch``, one trajectory per copy) and the one of
    :func:`tinyrl.agents.train` (``act``/``observe``: a batch of one). It has no epsilon.

    Parameters
    ----------
    observation_space : Box
        E.g. frames (H, W); flattened into the network's input.
    action_space : Discrete
    config : REINFORCEConfig, optional
    seed : int, optional
        Seeds the weights and the sampling of moves.
    **hyperparameters
        Fields of :class:`REINFORCEConfig` (``hidden``, ``gamma``, ``batch_moves``, ...).

    Attributes
    ----------
    policy : tinyrl.nn.MLP
        (batch, n_pixels) -> logits (batch, n_actions).
    updates, moves : int
        Updates done, moves observed.
    """

    epsilon = None  # a policy-gradient agent explores by sampling, not by epsilon

    def __init__(
        self, observation_space, action_space, *, config=None, seed=None, **hyperparameters
    ):
        self.config = c = config_from("REINFORCE", REINFORCEConfig, config, hyperparameters)
        if not hasattr(observation_space, "shape") or not observation_space.shape:
            fail(
                "observation_space",
                "a Box of frames or features",
                observation_space,
                error=TypeError,
            )
        if not hasattr(action_space, "n"):
            fail("action_space", "a Discrete space", action_space, error=TypeError)
        self.observation_space, self.action_space = observation_space, action_space
        self.obs_shape, self.n_actions = tuple(observation_space.shape), int(action_space.n)
        self.n_in = int(np.prod(self.obs_shape))
        self.seed = check_int("seed", seed, low=0, allow_none=True)
        net_seed, act_seed = np.random.SeedSequence(self.seed).spawn(2)
        self.rng = np.random.default_rng(act_seed)
        self.policy = MLP(
            [self.n_in, *c.hidden, self.n_actions],
            activation="relu",
            init="normal",  # N(0, 1/n_in), Karpathy's; logits start near 0: pi near uniform
            seed=int(net_seed.generate_state(1)[0]),
            dtype=c.dtype,
        )
        self.optimizer = RMSprop(lr=c.lr, rho=c.rho) if c.optimizer == "rmsprop" else Adam(lr=c.lr)
        self.updates = self.moves = 0
        self.baseline = 0.0  # running mean of G (used when config.baseline)
        self._pending = []  # per copy: ([x_t], [a_t], [r_t]) of its unfinished segment
        self._batch = []  # finished segments: (X (T, n_in), a (T,), G (T,))
        self._batch_moves = 0
        self._sparse_cache = None

    def __repr__(self):
        return f"REINFORCE(n_in={self.n_in}, updates={self.updates}, config={self.config})"

    # -- acting -------------------------------------------------------------------------
    def _inputs(self, obs, batch: bool) -> np.ndarray:
        obs = np.asarray(obs)
        if obs.shape[int(batch) :] != self.obs_shape or (
            batch and obs.ndim != len(self.obs_shape) + 1
        ):
            want = (
                f"(batch, {', '.join(map(str, self.obs_shape))})" if batch else str(self.obs_shape)
            )
            raise ValueError(
                f"obs: expected frames of shape {want}, the network's input, got shape {obs.shape}"
            )
        return obs.reshape(-1, self.n_in).astype(self.config.dtype, copy=False)  # (B, n_in)

    def probabilities(self, obs) -> np.ndarray:
        """pi(. | s) for a batch of observations ``(batch, *obs_shape)``; ``(batch, n_actions)``."""
        return softmax(self.logits(self._inputs(obs, True)))

    def logits(self, X) -> np.ndarray:
        """The policy's logits z of inputs X (batch, n_in) -> (batch, n_actions).

        ``self.policy.forward(X)``, or with ``config.sparse_input`` and a mostly-zero X
        (frame differences), the same through :mod:`tinyrl.agents.reinforce_sparse`.
        """
        layers = self.policy.layers
        if not (self.config.sparse_input and is_sparse(X)):
            self._sparse_cache = None
            return self.policy.forward(X)
        Z, self._sparse_cache = sparse_forward(layers[0], X)  # (B, hidden)
        for layer in layers[1:]:
            Z = layer.forward(Z)
        return Z

    def _backward(self, grad_logits) -> None:
        """Backprop dloss/dz of the last :meth:`logits` into the policy's gradients."""
        if self._sparse_cache is None:
            self.policy.backward(grad_logits, input_grad=False)
            return
        grad = grad_logits
        for layer in self.policy.layers[:0:-1]:  # last to second
            grad = layer.backward(grad)
        sparse_backward(self.policy.layers[0], grad, self._sparse_cache)

    def act_batch(self, obs, explore: bool = True) -> np.ndarray:
        """Sampled moves (explore) or the most likely ones; obs ``(N, *obs_shape) -> (N,)``."""
        pi = self.probabilities(obs)  # (N, A)
        return sample_actions(pi, self.rng) if explore else pi.argmax(axis=1)

    def act(self, obs, explore: bool = True) -> int:
        """One move for one observation of shape obs_shape (a batch of one)."""
        self._inputs(obs, False)  # the check, with the single-frame shape in its message
        return int(self.act_batch(np.asarray(obs)[None], explore)[0])

    # -- learning -----------------------------------------------------------------------
    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """One transition of one env: :meth:`observe_batch` with a batch of one."""
        self._inputs(obs, False)
        action = check_index("action", action, self.n_actions)
        return self.observe_batch(
            np.asarray(obs)[None], np.array([action]), np.array([reward], dtype=np.float64),
            None, np.array([terminated]), np.array([truncated]),
        )  # fmt: skip

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated) -> dict:
        """Store one move per copy; update once ``batch_moves`` moves have known returns.

        A copy's moves get their returns when its segment ends: a point (``restart``),
        or the episode's end. ``next_obs`` is not needed (no bootstrapping).
        """
        c = self.config
        X = np.array(self._inputs(obs, True))  # (N, n_in), a copy: envs may reuse buffers
        N = len(X)
        actions = np.asarray(actions)
        if (
            actions.shape != (N,)
            or actions.dtype.kind not in "iu"
            or actions.min() < 0
            or actions.max() >= self.n_actions
        ):
            fail(
                "actions", f"integers in {{0, ..., {self.n_actions - 1}}} of shape ({N},)", actions
            )
        rewards = check_finite_array("rewards", rewards, shape=(N,))
        ends = np.asarray(terminated, bool) | np.asarray(truncated, bool)  # (N,)
        if c.restart:
            ends = ends | (rewards != 0)
        if len(self._pending) != N:  # a new run with another number of copies
            self.drop_unfinished(N)
        for i, (xs, acts, rews) in enumerate(self._pending):
            xs.append(X[i])
            acts.append(actions[i])
            rews.append(rewards[i])
            if ends[i]:
                self._finish(i)
            elif len(xs) > c.batch_moves:
                unit = "point" if c.restart else "episode"
                fail(
                    "batch_moves",
                    f"at least one {unit}'s moves (copy {i} has played {len(xs)} moves "
                    f"in one {unit})",
                    c.batch_moves,
                )
        self.moves += N
        return self.update() if self._batch_moves >= c.batch_moves else {}

    def drop_unfinished(self, num_envs: int = 1) -> None:
        """Forget the moves of unfinished points or episodes (call it before a new run
        on freshly reset envs; done by itself when the number of copies changes)."""
        self._pending = [([], [], []) for _ in range(num_envs)]

    def _finish(self, i: int) -> None:
        """Copy i's segment ended: compute its returns and move it to the batch."""
        xs, acts, rews = self._pending[i]
        G = discounted_returns(np.array(rews), self.config.gamma, restart=self.config.restart)
        self._batch.append((np.stack(xs), np.array(acts), G))
        self._batch_moves += len(xs)
        self._pending[i] = ([], [], [])

    def learning_rate(self) -> float:
        """The learning rate of the next update: ``lr``, or its linear decay at ``self.moves``.

        Written out rather than through :class:`~tinyrl.agents.schedules.Linear`, whose
        rounding differs in the last bit: the shipped Pong runs were made with this order of
        operations, and a bit in the step size changes 8 M moves of training."""
        c = self.config
        if c.lr_decay_moves is None:
            return c.lr
        if self.moves >= c.lr_decay_moves:
            return c.lr_end
        return c.lr + (c.lr_end - c.lr) * self.moves / c.lr_decay_moves

    def update(self) -> dict:
        """One RMSprop step on every finished move: normalise G, loss gradient, backprop."""
        c = self.config
        X = np.concatenate([x for x, _, _ in self._batch])  # (B, n_in)
        A = np.concatenate([a for _, a, _ in self._batch])  # (B,)
        G = np.concatenate([g for _, _, g in self._batch])  # (B,)
        self._batch, self._batch_moves = [], 0
        mean_return = float(G.mean())
        if c.baseline:
            G, self.baseline = G - self.baseline, 0.9 * self.baseline + 0.1 * mean_return
        if c.normalise:
            G = normalise_returns(G)
        grads = self.policy.gradients()
        total = {k: np.zeros_like(v) for k, v in grads.items()}
        loss = entropy = 0.0
        for start in range(0, len(A), c.chunk):  # the sum over moves, a chunk at a time
            rows = slice(start, start + c.chunk)
            logits = self.logits(X[rows])  # (b, A)
            chunk_loss, grad_logits = policy_gradient_loss(logits, A[rows], G[rows])
            self._backward(grad_logits)
            for k in total:
                total[k] += grads[k]
            pi = softmax(logits)
            loss += chunk_loss
            entropy -= float(np.sum(pi * np.log(np.maximum(pi, 1e-12))))
        self.optimizer.lr = self.learning_rate()
        self.optimizer.step(self.policy.parameters(), total)
        self.updates += 1
        B = len(A)
        return {"loss": loss / B, "entropy": entropy / B, "mean_G": mean_return, "moves": B}

    # -- files --------------------------------------------------------------------------
    def save(self, path) -> None:
        """The config, the spaces' shapes and the policy's weights in one ``.npz``."""
        meta = {
            "config": {
                **dataclasses.asdict(self.config),
                "dtype": np.dtype(self.config.dtype).name,
            },
            "obs_shape": list(self.obs_shape),
            "n_actions": self.n_actions,
            "updates": self.updates,
            "moves": self.moves,  # where a decaying learning rate resumes
        }
        save_npz(path, self.policy.parameters(), meta, key="__reinforce__")

    @classmethod
    def load(cls, path) -> REINFORCE:
        """A REINFORCE agent saved by :meth:`save` (a ``ValueError`` naming any other file)."""
        from tinyrl.envs.spaces import Box, Discrete

        data, meta = load_npz(path, key="__reinforce__")
        try:
            config = REINFORCEConfig(
                **{
                    **meta["config"],
                    "hidden": tuple(meta["config"]["hidden"]),
                    "dtype": np.dtype(meta["config"]["dtype"]).type,
                }
            )
            shape = tuple(check_int("obs_shape", s, low=1) for s in meta["obs_shape"])
            agent = cls(
                Box(-np.inf, np.inf, shape=shape),
                Discrete(check_int("n_actions", meta["n_actions"], low=1)),
                config=config,
            )
            agent.policy.set_parameters(data)
            agent.updates = check_int("updates", meta["updates"], low=0)
            agent.moves = check_int("moves", meta.get("moves", 0), low=0)  # older files: 0
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(
                f"{path}: expected a REINFORCE agent saved by REINFORCE.save, got "
                f"{type(error).__name__}: {error}"
            ) from error
        return agent
