"""Behavioural cloning: a policy fitted to an expert's (observation, action) pairs by regression.

The first kind of imitation learning in the thesis (chapter 2.2): "the agent takes
state-action pairs and uses supervised learning on them", learning a policy pi(s) from the
expert's pairs D = {(s_t, a_t)}. For continuous actions (throttle and steering) that is
least squares, with the lecture's quadratic cost (chapter 2 of the nn lectures):

    L(theta) = 1/(2N) sum_t || pi_theta(s_t) - a_t ||^2
    dL/d pi_theta(s_t) = (pi_theta(s_t) - a_t) / N

minimised by minibatch gradient descent (Adam) on *shuffled* minibatches: consecutive frames
of a recording are nearly the same picture, so an unshuffled minibatch is one stretch of
road and its gradient a biased estimate of the whole recording's.

The thesis's warning is a thing to measure, not to assume: a cloned driver has only seen the
states the expert visited, so a small deviation leads it into states it never saw, where its
error grows (compounding errors), and it may drive well only on the track it was shown.

>>> import numpy as np
>>> pred, a = np.array([[0.5, 0.0]]), np.array([[1.0, 0.0]])
>>> float(bc_loss(pred, a)), bc_loss_gradient(pred, a).tolist()
(0.125, [[-0.5, 0.0]])
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np
from tqdm.auto import tqdm

from tinyrl._checks import check_int, check_number, check_observation, fail
from tinyrl.agents.demonstrations import check_fits
from tinyrl.agents.ppo_parts import check_spaces
from tinyrl.nn import MLP, Standardiser, minibatches
from tinyrl.nn.optim import Adam

__all__ = ["BehaviouralCloning", "BCHistory", "bc_loss", "bc_loss_gradient", "bc_step"]

FORMAT = "tinyrl-behavioural-cloning-1"


def bc_loss(pred, actions) -> float:
    """L = 1/(2N) sum_t ||pi(s_t) - a_t||^2; ``pred`` and ``actions`` of shape (N, act_dim)."""
    diff = pred - actions  # (N, act_dim)
    return 0.5 * float(np.sum(diff * diff)) / len(diff)


def bc_loss_gradient(pred, actions):
    """dL/d pi(s_t) = (pi(s_t) - a_t) / N, of shape (N, act_dim)."""
    return (pred - actions) / len(pred)


def bc_step(net, optimizer, obs, actions) -> float:
    """One gradient step of L on a minibatch; returns L before the step.

    ``net`` a tinyrl.nn network (obs (b, n_features) -> (b, act_dim)), ``optimizer`` a
    tinyrl.nn optimiser; obs (b, n_features) and actions (b, act_dim).
    """
    pred = net.forward(obs)  # pi_theta(s_t), (b, act_dim)
    net.backward(bc_loss_gradient(pred, actions), input_grad=False)
    optimizer.step(net.parameters(), net.gradients())
    return bc_loss(pred, actions)


@dataclass
class BCHistory:
    """What :meth:`BehaviouralCloning.fit` returns (one entry per epoch in each list).

    ``train_loss`` is the mean minibatch loss of the epoch, ``val_loss`` L on the validation
    pairs after it; ``best_epoch`` (1-based) is the epoch whose weights were kept, and
    ``stopped_early`` says whether ``patience`` epochs without improvement ended training.
    """

    train_loss: list = field(default_factory=list)
    val_loss: list = field(default_factory=list)
    best_epoch: int = 0
    stopped_early: bool = False


class BehaviouralCloning:
    """A deterministic policy pi_theta(s) (an MLP) fitted to demonstrations by least squares.

    Parameters
    ----------
    observation_space : Box of shape (n_features,)
    action_space : Box of shape (act_dim,)
    hidden : tuple of int, default (128, 128)
        Hidden widths (the thesis's networks: 2 layers of 128).
    activation : str, default "tanh"
    lr : float, default 1e-3
        Adam's learning rate.
    batch_size : int, default 64
    epochs : int, default 200
        At most this many passes over the training pairs.
    val : float in (0, 1), default 0.2
        Share of the pairs held out for validation: the *last* ones of the recording, a
        block of consecutive frames, so that validation frames are not the near-copies of
        training frames a random split would give.
    patience : int, default 10
        Stop when the validation loss has not improved for this many epochs; the weights
        of the best epoch are kept (early stopping).
    normalize_obs : bool, default True
        Standardise observations with the training pairs' mean and std.
    seed : int, optional
        Seeds the initial weights and the minibatch order.

    ``act(obs)`` is pi_theta(s) clipped to the action bounds (there is nothing to explore:
    ``explore`` is accepted for the agent protocol and ignored).
    """

    def __init__(
        self,
        observation_space,
        action_space,
        *,
        hidden=(128, 128),
        activation="tanh",
        lr=1e-3,
        batch_size=64,
        epochs=200,
        val=0.2,
        patience=10,
        normalize_obs=True,
        seed=None,
    ):
        self.obs_shape, self.spec = check_spaces(observation_space, action_space)
        if self.spec.discrete:
            raise TypeError(
                f"action_space: expected a Box (cloning regresses continuous actions), "
                f"got {action_space!r}"
            )
        self.observation_space, self.action_space = observation_space, action_space
        hidden = tuple(check_int(f"hidden[{i}]", h, low=1) for i, h in enumerate(hidden))
        self.lr = check_number("lr", lr, low=0, low_open=True)
        self.batch_size = check_int("batch_size", batch_size, low=1)
        self.epochs = check_int("epochs", epochs, low=1)
        self.val = check_number("val", val, low=0, high=1, low_open=True, high_open=True)
        self.patience = check_int("patience", patience, low=1)
        self.normalize_obs = bool(normalize_obs)
        self.hidden, self.activation = hidden, activation
        self.seed = check_int("seed", seed, low=0, allow_none=True)
        net_seed, batch_seed = np.random.SeedSequence(self.seed).spawn(2)
        self.net = MLP(
            [self.obs_shape[0], *hidden, self.spec.size],
            activation=activation,
            init="glorot",
            seed=int(np.random.default_rng(net_seed).integers(2**31)),
        )
        self.rng = np.random.default_rng(batch_seed)
        self.scaler = None  # a Standardiser once fitted

    def _inputs(self, obs):
        obs = np.asarray(obs, dtype=np.float64)
        return self.scaler.transform(obs) if self.scaler is not None else obs

    def fit(self, demonstrations, *, verbose=0) -> BCHistory:
        """Fit pi_theta to ``demonstrations`` (a :class:`Demonstrations` that fits the spaces).

        Each epoch: shuffled minibatches of the training pairs, one :func:`bc_step` each;
        then L on the validation pairs. Returns a :class:`BCHistory`; the network keeps the
        weights of the epoch with the lowest validation loss.
        """
        demos = check_fits(
            "demonstrations", demonstrations, self.observation_space, self.action_space
        )
        n = len(demos)
        n_val = int(round(self.val * n))
        if n_val < 1 or n - n_val < 1:
            raise ValueError(
                f"demonstrations: expected enough pairs for a validation share of {self.val} "
                f"(at least one each side), got {n} pairs"
            )
        obs, actions = demos.observations.astype(np.float64), demos.actions
        X, Y = obs[: n - n_val], actions[: n - n_val]  # (n_train, n_features), (n_train, act_dim)
        X_val, Y_val = obs[n - n_val :], actions[n - n_val :]
        self.scaler = Standardiser().fit(X) if self.normalize_obs else None
        X, X_val = self._inputs(X), self._inputs(X_val)
        optimizer = Adam(lr=self.lr)
        history = BCHistory()
        best, best_params, waited = np.inf, None, 0
        bar = tqdm(range(1, self.epochs + 1), desc="cloning", unit="epoch", disable=not verbose)
        for epoch in bar:
            losses = [
                bc_step(self.net, optimizer, xb, yb)
                for xb, yb in minibatches(X, Y, batch_size=self.batch_size, rng=self.rng)
            ]
            val_loss = bc_loss(self.net.forward(X_val), Y_val)
            history.train_loss.append(float(np.mean(losses)))
            history.val_loss.append(val_loss)
            bar.set_postfix(loss=f"{history.train_loss[-1]:.4f}", val_loss=f"{val_loss:.4f}")
            if val_loss < best:
                best, waited, history.best_epoch = val_loss, 0, epoch
                best_params = {k: v.copy() for k, v in self.net.parameters().items()}
            else:
                waited += 1
                if waited >= self.patience:
                    history.stopped_early = True
                    break
        bar.close()
        self.net.set_parameters(best_params)
        return history

    def act_batch(self, obs, explore: bool = True):
        """pi_theta(s) clipped to the action bounds: obs (N, n_features) -> (N, act_dim)."""
        obs = np.asarray(obs)
        if obs.ndim != 2 or obs.shape[1:] != self.obs_shape:
            raise ValueError(
                f"obs: expected an array of shape (batch, {self.obs_shape[0]}), got shape "
                f"{obs.shape}"
            )
        check_observation("obs", obs, obs.shape)  # finite
        out = self.net.forward(self._inputs(obs))  # (N, act_dim)
        return np.clip(out, self.spec.low, self.spec.high).astype(self.spec.dtype)

    def act(self, obs, explore: bool = True):
        """pi_theta(s) for one observation (n_features,): an (act_dim,) array."""
        obs = check_observation("obs", obs, self.obs_shape)
        return self.act_batch(obs[None])[0]

    # -- files ----------------------------------------------------------------------------
    def save(self, path) -> None:
        """Write the spaces, architecture, scaler and weights to ``path`` (``.npz``, no pickle)."""
        meta = {
            "format": FORMAT,
            "hidden": list(self.hidden),
            "activation": self.activation,
            "spaces": [
                [np.asarray(s.low).tolist(), np.asarray(s.high).tolist()]
                for s in (self.observation_space, self.action_space)
            ],
        }
        arrays = {f"param/{k}": v for k, v in self.net.parameters().items()}
        if self.scaler is not None:
            arrays["scaler/mean"], arrays["scaler/scale"] = self.scaler.mean_, self.scaler.scale_
        np.savez(path, meta=np.array(json.dumps(meta)), **arrays)

    @classmethod
    def load(cls, path) -> BehaviouralCloning:
        """A clone saved by :meth:`save`; any other file is a ``ValueError`` naming ``path``."""
        from tinyrl.envs.spaces import Box

        try:
            with np.load(path, allow_pickle=False) as data:
                arrays = {key: data[key] for key in data.files}
            meta = json.loads(str(arrays.pop("meta")))
            if meta.get("format") != FORMAT:
                raise ValueError(f"format {meta.get('format')!r}")
            spaces = [
                Box(np.array(lo), np.array(hi), dtype=np.float32) for lo, hi in meta["spaces"]
            ]
            clone = cls(*spaces, hidden=tuple(meta["hidden"]), activation=meta["activation"])
            clone.net.set_parameters(
                {k.removeprefix("param/"): v for k, v in arrays.items() if k.startswith("param/")}
            )
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
            fail("path", f"a file written by BehaviouralCloning.save ({error})", str(path))
        if "scaler/mean" in arrays:
            clone.scaler = Standardiser()
            clone.scaler.mean_, clone.scaler.scale_ = arrays["scaler/mean"], arrays["scaler/scale"]
        return clone
