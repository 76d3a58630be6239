"""Exercise 06, DQN: the replay buffer, the TD target, one gradient step with the target fixed.

The student writes a ``ReplayBuffer`` class (``add``, ``sample(batch_size, rng)``, ``len``;
storage arrays ``obs``, ``actions``, ``rewards``, ``next_obs``, ``terminated`` whose row
``t % capacity`` holds the t-th transition added), ``td_target(rewards, next_q, terminated,
gamma)`` and ``dqn_gradient_step(online, target, obs, actions, rewards, next_obs,
terminated, gamma, lr)``, which works on two :class:`tinyrl.nn.MLP` networks (students
legitimately call ``tinyrl.nn``, so only ``tinyrl.agents`` counts as handing in tinyrl's
answer). The references are :class:`tinyrl.agents.ReplayBuffer` and the plain functions of
:mod:`tinyrl.agents.dqn`: :func:`~tinyrl.agents.dqn.td_target` (plain, not double, DQN) and
:func:`~tinyrl.agents.dqn.q_loss_gradient` with the squared error
``L = 1/(2B) sum_i (Q(s_i, a_i) - y_i)^2``, then a plain SGD step.
"""
import numpy as np

from tinyrl.agents import ReplayBuffer
from tinyrl.agents.dqn import q_loss_gradient, td_target
from tinyrl.grading.spec import Check, Exercise, Mistake
from tinyrl.nn import optim


# -- the replay buffer ---------------------------------------------------------------------
def fill_buffer(cls, capacity, obs, actions, rewards, next_obs, terminated):
    """Add the transitions in order; return len and the filled rows of the storage."""
    buffer = cls(capacity, obs.shape[1])
    for t in range(len(actions)):
        buffer.add(obs[t], int(actions[t]), float(rewards[t]), next_obs[t], bool(terminated[t]))
    n = len(buffer)
    return (n, np.asarray(buffer.obs)[:n], np.asarray(buffer.actions)[:n],
            np.asarray(buffer.rewards)[:n], np.asarray(buffer.next_obs)[:n],
            np.asarray(buffer.terminated)[:n])


def sample_from_buffer(cls, capacity, n, seed):
    """Sample 2000 transitions from a buffer holding n < capacity numbered transitions.

    Returns the sample's obs shape, how often each stored transition came out, and the
    fractions of sampled rows that are empty (never added) or mixed up across fields.
    """
    buffer = cls(capacity, 2)
    for t in range(n):
        buffer.add(np.array([t + 1.0, -t]), t % 3, 0.5 * t, np.array([t + 2.0, t]), t % 2 == 0)
    obs, actions, rewards, next_obs, terminated = (
        np.asarray(x) for x in buffer.sample(2000, np.random.default_rng(seed)))
    ids = np.rint(obs[:, 0]).astype(int) - 1 if obs.ndim == 2 else np.full(len(actions), -1)
    valid = (ids >= 0) & (ids < n)
    t = np.where(valid, ids, 0)
    same_row = (actions == t % 3) & np.isclose(rewards, 0.5 * t) \
        & np.isclose(next_obs[:, 0], t + 2.0) & (terminated == (t % 2 == 0))
    counts = np.bincount(t[valid], minlength=n)[:n]
    return (np.array(obs.shape), counts / 2000, float(np.mean(~valid)),
            float(np.mean(valid & ~same_row)))


class ReferenceBuffer(ReplayBuffer):
    """tinyrl's ReplayBuffer with the exercise's constructor and ``sample(batch_size, rng)``."""

    def __init__(self, capacity, obs_dim):
        super().__init__(capacity, (obs_dim,), dtype=np.float64)

    def sample(self, batch_size, rng):
        self.rng = rng
        b = super().sample(batch_size)
        return b.obs, b.actions, b.rewards, b.next_obs, b.terminated


class NeverOverwrites(ReferenceBuffer):
    """Stops storing once full, so it keeps the oldest transitions."""

    def add(self, *transition):
        if len(self) < self.capacity:
            super().add(*transition)


class OverwritesLastRow(ReferenceBuffer):
    """Once full, writes every new transition into the last row."""

    def add(self, *transition):
        if len(self) == self.capacity:
            self._pos = self.capacity - 1
        super().add(*transition)


class SamplesEmptyRows(ReferenceBuffer):
    """Draws indices over the whole capacity, empty rows included."""

    def sample(self, batch_size, rng):
        i = rng.integers(0, self.capacity, size=batch_size)
        return self.obs[i], self.actions[i], self.rewards[i], self.next_obs[i], self.terminated[i]


def fill_inputs(rng):
    capacity = int(rng.integers(4, 8))
    n, d = int(rng.integers(capacity + 2, 3 * capacity)), 3            # more than fit: wraps
    return (capacity, rng.normal(size=(n, d)), rng.integers(0, 3, n), rng.normal(size=n),
            rng.normal(size=(n, d)), rng.random(n) < 0.3)


def sample_inputs(rng):
    capacity = int(rng.integers(8, 12))
    return capacity, int(rng.integers(3, capacity - 3)), int(rng.integers(2**31))


def sampled_like(output, expected):
    """Same sample shape; no empty or mixed-up rows (when expected has none); uniform."""
    shape, freq, empty, mixed = output
    if tuple(np.asarray(shape)) != tuple(expected[0]):
        return (f"sample returned obs of shape {tuple(np.asarray(shape))}; expected "
                f"{tuple(expected[0])}")
    if expected[2] == 0 and empty > 0:
        return (f"{empty:.0%} of the sampled rows were never added: sample only from the "
                f"filled rows")
    if expected[3] == 0 and mixed > 0:
        return (f"{mixed:.0%} of the sampled rows mix fields of different transitions: use "
                f"the same indices for every field")
    if max(abs(empty - expected[2]), abs(mixed - expected[3])) > 0.05 or \
            np.max(np.abs(np.asarray(freq) - expected[1])) > 0.05:
        return "the stored transitions do not come out uniformly at random"
    return None


# -- the TD target (reference: tinyrl.agents.dqn.td_target) ---------------------------------
def td_inputs(rng):
    B, A = int(rng.integers(5, 10)), int(rng.integers(2, 4))
    terminated = rng.random(B) < 0.4
    terminated[:2] = True, False                        # both kinds in every case
    return rng.normal(size=B), rng.normal(size=(B, A)), terminated, float(rng.uniform(0.8, 0.99))


def _no_terminal_mask(rewards, next_q, terminated, gamma):
    return rewards + gamma * next_q.max(axis=1)


NO_TERMINAL_MASK = Mistake(
    "no_terminal_mask", "your target bootstraps from terminal states: when terminated, "
    "y = r (the pole has fallen; s' has no future), else r + gamma max_a' Q_target(s', a')",
    _no_terminal_mask)


# -- one gradient step ---------------------------------------------------------------------
def dqn_step(f, part, sizes, seeds, obs, actions, rewards, next_obs, terminated, gamma, lr):
    """One call of the gradient step on two seeded tinyrl MLPs; return the ``part`` asked for:
    ``"online"`` -> (online weights after the step, flattened; the loss), ``"target"`` ->
    the target network's weights after the step."""
    from tinyrl.nn import MLP
    online = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[0]))
    target = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[1]))
    loss = f(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr)
    if part == "target":
        return np.concatenate([p.ravel() for p in target.parameters().values()])
    return np.concatenate([p.ravel() for p in online.parameters().values()]), float(loss)


def _step_inputs(part, rng):
    d, h, A, B = int(rng.integers(3, 5)), int(rng.integers(5, 9)), int(rng.integers(2, 4)), 8
    terminated = rng.random(B) < 0.4
    terminated[:2] = True, False
    return (part, (d, h, A), rng.integers(2**31, size=2), rng.normal(size=(B, d)),
            rng.integers(0, A, B), rng.normal(size=B), rng.normal(size=(B, d)), terminated,
            float(rng.uniform(0.8, 0.99)), float(rng.uniform(0.05, 0.2)))


def step_inputs(rng):
    return _step_inputs("online", rng)


def target_inputs(rng):
    return _step_inputs("target", rng)


def ref_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)           # (B,)
    loss, grad_q = q_loss_gradient(online.forward(obs), actions, y, "mse")        # (B, A)
    online.backward(grad_q, input_grad=False)           # dL/dQ on the taken actions only
    optim.SGD(lr=lr).step(online.parameters(), online.gradients())
    return loss


def _sgd(net, lr, grads=None):
    grads = net.gradients() if grads is None else grads
    for name, p in net.parameters().items():
        p -= lr * grads[name]


def _step_all_actions(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)       # (B,)
    q = online.forward(obs)                                                       # (B, A)
    online.backward((q - y[:, None]) / len(y), input_grad=False)
    _sgd(online, lr)
    return 0.5 * np.mean((q[np.arange(len(y)), actions] - y) ** 2)


def _step_through_target(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    """The full gradient of (Q(s, a) - r - gamma max Q(s', .))^2 / 2B, the target computed by
    the online network and differentiated too."""
    rows = np.arange(len(actions))
    q_next = online.forward(next_obs)                                             # (B, A)
    best = q_next.argmax(axis=1)
    y = rewards + gamma * ~terminated * q_next[rows, best]
    q = online.forward(obs)
    td = (q[rows, actions] - y) / len(y)                                          # (B,)
    grad = np.zeros_like(q)
    grad[rows, actions] = td
    online.backward(grad, input_grad=False)
    at_s = {k: g.copy() for k, g in online.gradients().items()}
    online.forward(next_obs)
    grad = np.zeros_like(q)
    grad[rows, best] = -gamma * ~terminated * td
    online.backward(grad, input_grad=False)
    _sgd(online, lr, {k: g + online.gradients()[k] for k, g in at_s.items()})
    return 0.5 * len(y) * np.sum(td ** 2)


def _step_no_terminal_mask(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    return ref_gradient_step(online, target, obs, actions, rewards, next_obs,
                             np.zeros_like(terminated), gamma, lr)


def _step_updates_target(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    loss = ref_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr)
    target.load_parameters_from(online)
    return loss


EXERCISE = Exercise(
    id="06",
    title="DQN: the replay buffer, the TD target, one gradient step with the target fixed",
    references=("tinyrl.agents",),
    checks=(
        Check("buffer_ring", "ReplayBuffer", 2, fill_inputs, ReferenceBuffer,
              description="when full, overwrite the oldest row: transition t in row t % capacity",
              call=fill_buffer,
              mistakes=(Mistake("never_overwrites", "your buffer stops storing once it is "
                                "full, so it keeps the oldest transitions; a ring buffer "
                                "overwrites the oldest one (row t % capacity)", NeverOverwrites),
                        Mistake("overwrites_last_row", "once full, your buffer writes every "
                                "new transition into its last row; the write position must "
                                "wrap around to 0 (t % capacity)", OverwritesLastRow))),
        Check("buffer_sample", "ReplayBuffer", 1, sample_inputs, ReferenceBuffer,
              description="uniform samples of the filled rows only, fields kept together",
              call=sample_from_buffer, compare=sampled_like,
              mistakes=(Mistake("samples_empty_rows", "your sample draws indices over the "
                                "whole capacity, empty rows included: draw them in 0 .. "
                                "len(buffer) - 1", SamplesEmptyRows),)),
        Check("td_target", "td_target", 2, td_inputs, td_target,
              description="y = r + gamma max_a' Q_target(s', a'), y = r when terminated",
              mistakes=(NO_TERMINAL_MASK,)),
        Check("dqn_gradient_step", "dqn_gradient_step", 3, step_inputs, ref_gradient_step,
              description="one SGD step on 1/(2B) sum (Q(s,a) - y)^2, gradient on Q(s, a) only",
              call=dqn_step,
              mistakes=(Mistake("gradient_all_actions", "your step puts a gradient on every "
                                "action's Q(s, .); only Q(s, a) of the action taken is in the "
                                "loss", _step_all_actions),
                        Mistake("differentiates_through_target", "your step differentiates "
                                "through the target as well (the target computed by the online "
                                "network and treated as a function of its weights); the target "
                                "y is a fixed label from the target network", _step_through_target),
                        Mistake("no_terminal_mask", NO_TERMINAL_MASK.message,
                                _step_no_terminal_mask))),
        Check("dqn_target_fixed", "dqn_gradient_step", 1, target_inputs, ref_gradient_step,
              description="the target network does not move during the step", call=dqn_step,
              mistakes=(Mistake("updates_target", "your step changes the target network; it "
                                "must stay fixed during the step (it is synced with the "
                                "online network only every few hundred steps)",
                                _step_updates_target),)),
    ),
)
