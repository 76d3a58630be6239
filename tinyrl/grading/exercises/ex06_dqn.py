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
from tinyrl.grading.spec import Check, Exercise, Mistake, allclose
from tinyrl.nn import optim


# -- the replay buffer ---------------------------------------------------------------------
def fill_buffer(cls, capacity, obs, actions, rewards, next_obs, terminated):
    """Add the transitions in order; return len and the filled rows of the storage."""
    buffer = cls(capacity, obs.shape[1])
    for t in range(len(actions)):
        buffer.add(obs[t], int(actions[t]), float(rewards[t]), next_obs[t], bool(terminated[t]))
    n = len(buffer)
    return (
        n,
        np.asarray(buffer.obs)[:n],
        np.asarray(buffer.actions)[:n],
        np.asarray(buffer.rewards)[:n],
        np.asarray(buffer.next_obs)[:n],
        np.asarray(buffer.terminated)[:n],
    )


def sample_from_buffer(cls, capacity, n, seed):
    """Sample 2000 transitions from a buffer holding n < capacity numbered transitions.

    Returns the sample's obs shape, how often each stored transition came out, and the
    fractions of sampled rows that are empty (never added) or mixed up across fields.
    """
    buffer = cls(capacity, 2)
    for t in range(n):
        buffer.add(np.array([t + 1.0, -t]), t % 3, 0.5 * t, np.array([t + 2.0, t]), t % 2 == 0)
    obs, actions, rewards, next_obs, terminated = (
        np.asarray(x) for x in buffer.sample(2000, np.random.default_rng(seed))
    )
    ids = np.rint(obs[:, 0]).astype(int) - 1 if obs.ndim == 2 else np.full(len(actions), -1)
    valid = (ids >= 0) & (ids < n)
    t = np.where(valid, ids, 0)
    same_row = (
        (actions == t % 3)
        & np.isclose(rewards, 0.5 * t)
        & np.isclose(next_obs[:, 0], t + 2.0)
        & (terminated == (t % 2 == 0))
    )
    counts = np.bincount(t[valid], minlength=n)[:n]
    return (
        np.array(obs.shape),
        counts / 2000,
        float(np.mean(~valid)),
        float(np.mean(valid & ~same_row)),
    )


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


class MixesFields(ReferenceBuffer):
    """Draws one set of indices per field: a sampled row mixes transitions."""

    def sample(self, batch_size, rng):
        fields = (self.obs, self.actions, self.rewards, self.next_obs, self.terminated)
        return tuple(x[rng.integers(0, len(self), size=batch_size)] for x in fields)


class WritesAtLen(ReferenceBuffer):
    """Writes to row len(buffer) % capacity: once full, always row 0."""

    def add(self, *transition):
        self._pos = len(self) % self.capacity
        super().add(*transition)


class LenNotCapped(ReferenceBuffer):
    """Counts every transition added: len grows past the capacity."""

    def __init__(self, capacity, obs_dim):
        super().__init__(capacity, obs_dim)
        self.added = 0

    def add(self, *transition):
        super().add(*transition)
        self.added += 1

    def __len__(self):
        return getattr(self, "added", 0)


class FloatActions(ReferenceBuffer):
    """Stores the actions in a float array (np.zeros(capacity))."""

    def __init__(self, capacity, obs_dim):
        super().__init__(capacity, obs_dim)
        self.actions = np.zeros(capacity)


def stored_like(output, expected):
    """The filled rows, as :func:`allclose`, and the actions stored as integers."""
    reason = allclose()(output, expected)
    if reason is None and len(output) == len(expected) == 6:
        got, want = (np.asarray(x).dtype for x in (output[2], expected[2]))
        if np.issubdtype(want, np.integer) and not np.issubdtype(got, np.integer):
            return (
                f"the stored actions have dtype {got}: store them as integers (they "
                f"index the columns of Q(s, .))"
            )
    return reason


def fill_inputs(rng):
    capacity = int(rng.integers(4, 8))
    n, d = int(rng.integers(capacity + 2, 3 * capacity)), 3  # more than fit: wraps
    return (
        capacity,
        rng.normal(size=(n, d)),
        rng.integers(0, 3, n),
        rng.normal(size=n),
        rng.normal(size=(n, d)),
        rng.random(n) < 0.3,
    )


def sample_inputs(rng):
    capacity = int(rng.integers(8, 12))
    return capacity, int(rng.integers(3, capacity - 3)), int(rng.integers(2**31))


def sampled_like(output, expected):
    """Same sample shape; no empty or mixed-up rows (when expected has none); uniform."""
    shape, freq, empty, mixed = output
    if tuple(np.asarray(shape)) != tuple(expected[0]):
        return (
            f"sample returned obs of shape {tuple(np.asarray(shape))}; expected "
            f"{tuple(expected[0])}"
        )
    if expected[2] == 0 and empty > 0:
        return f"{empty:.0%} of the sampled rows were never added: sample only from the filled rows"
    if expected[3] == 0 and mixed > 0:
        return (
            f"{mixed:.0%} of the sampled rows mix fields of different transitions: use "
            f"the same indices for every field"
        )
    if (
        max(abs(empty - expected[2]), abs(mixed - expected[3])) > 0.05
        or np.max(np.abs(np.asarray(freq) - expected[1])) > 0.05
    ):
        return "the stored transitions do not come out uniformly at random"
    return None


FILL = """buffer = ReplayBuffer(capacity, obs.shape[1])
for t in range(len(actions)):
    buffer.add(obs[t], int(actions[t]), float(rewards[t]), next_obs[t], bool(terminated[t]))
len(buffer), buffer.obs, buffer.actions  # transition t in row t % capacity"""
SAMPLE = """buffer = ReplayBuffer(capacity, 2)
for t in range(n):  # transition t: obs [t + 1, -t], action t % 3, reward 0.5 t, ...
    buffer.add(np.array([t + 1.0, -t]), t % 3, 0.5 * t, np.array([t + 2.0, t]), t % 2 == 0)
obs, actions, rewards, next_obs, terminated = buffer.sample(2000, np.random.default_rng(seed))
obs[:, 0] - 1  # the transition each sampled row is: 0 .. n - 1 only, equally often"""


# -- the TD target (reference: tinyrl.agents.dqn.td_target) ---------------------------------
def td_inputs(rng):
    """Rewards and Q-values of size 2 (so that a clipped target shows), both kinds of
    transition in every case, ``terminated`` as bools or (in about half the cases) as 0/1
    integers, which the docstring allows."""
    B, A = int(rng.integers(5, 10)), int(rng.integers(2, 4))
    terminated = rng.random(B) < 0.4
    terminated[:2] = True, False
    if rng.random() < 0.5:
        terminated = terminated.astype(np.int64)
    return (
        2 * rng.normal(size=B),
        2 * rng.normal(size=(B, A)),
        terminated,
        float(rng.uniform(0.8, 0.99)),
    )


def _no_terminal_mask(rewards, next_q, terminated, gamma):
    return rewards + gamma * next_q.max(axis=1)


def _zero_at_terminal(rewards, next_q, terminated, gamma):
    """(r + gamma max Q)(1 - terminated): y = 0 instead of r at the end."""
    return (rewards + gamma * next_q.max(axis=1)) * (1 - np.asarray(terminated, dtype=float))


def _clipped_target(rewards, next_q, terminated, gamma):
    return np.clip(td_target(rewards, next_q, terminated, gamma), -1.0, 1.0)


def _invert_ints(rewards, next_q, terminated, gamma):
    """``~terminated`` on 0/1 integers: -1 and -2, not 1 and 0."""
    return rewards + gamma * next_q.max(axis=1) * ~np.asarray(terminated)


NO_TERMINAL_MASK = Mistake(
    "no_terminal_mask",
    "your target bootstraps from terminal states: when terminated, "
    "y = r (the pole has fallen; s' has no future), else r + gamma max_a' Q_target(s', a')",
    _no_terminal_mask,
)
TD_MISTAKES = (
    NO_TERMINAL_MASK,
    Mistake(
        "zero_at_terminal",
        "your target is 0 at a terminal transition: there y = r "
        "(the reward of the last step still counts); only the bootstrap term "
        "gamma max_a' Q(s', a') is dropped",
        _zero_at_terminal,
    ),
    Mistake(
        "clipped_target",
        "your target is clipped to [-1, 1]: DQN clips the rewards "
        "(and, with the Huber loss, the error's gradient), never the target y itself",
        _clipped_target,
    ),
    Mistake(
        "invert_ints",
        "~terminated on 0/1 integers gives -1 and -2, not 1 and 0: use "
        "np.where(terminated, r, ...), 1 - terminated, or terminated.astype(bool)",
        _invert_ints,
    ),
)


# -- one gradient step ---------------------------------------------------------------------
def dqn_step(f, part, sizes, seeds, obs, actions, rewards, next_obs, terminated, gamma, lr):
    """One call of the gradient step on two seeded tinyrl MLPs; return the ``part`` asked for:
    ``"online"`` -> {"loss": the loss returned, and the online weights after the step by
    name}, ``"target"`` -> the target network's weights after the step by name."""
    from tinyrl.nn import MLP

    online = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[0]))
    target = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[1]))
    loss = f(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr)
    if part == "target":
        return {f"target {k}": p.copy() for k, p in target.parameters().items()}
    return {"loss": float(loss), **{k: p.copy() for k, p in online.parameters().items()}}


def _step_inputs(part, rng):
    d, h, A, B = int(rng.integers(3, 5)), int(rng.integers(5, 9)), int(rng.integers(2, 4)), 8
    terminated = rng.random(B) < 0.4
    terminated[:2] = True, False
    return (
        part,
        (d, h, A),
        rng.integers(2**31, size=2),
        rng.normal(size=(B, d)),
        rng.integers(0, A, B),
        rng.normal(size=B),
        rng.normal(size=(B, d)),
        terminated,
        float(rng.uniform(0.8, 0.99)),
        float(rng.uniform(0.05, 0.2)),
    )


def step_inputs(rng):
    return _step_inputs("online", rng)


def target_inputs(rng):
    return _step_inputs("target", rng)


NETWORKS = """from tinyrl.nn import MLP

online = MLP(sizes, activation="relu", seed=online_seed)
target = MLP(sizes, activation="relu", seed=target_seed)
"""
STEP = (
    NETWORKS
    + """loss = dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated,
                         gamma, lr)
loss, online.parameters()  # the loss before the step, the weights after it"""
)
TARGET = (
    NETWORKS
    + """before = MLP(sizes, activation="relu", seed=target_seed)  # a copy
dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr)
np.allclose(target.forward(obs), before.forward(obs))  # must be True"""
)


def present_step(part, sizes, seeds, obs, actions, rewards, next_obs, terminated, gamma, lr):
    return {
        "sizes": [int(x) for x in sizes],
        "online_seed": int(seeds[0]),
        "target_seed": int(seeds[1]),
        "obs": obs,
        "actions": actions,
        "rewards": rewards,
        "next_obs": next_obs,
        "terminated": terminated,
        "gamma": gamma,
        "lr": lr,
    }


def ref_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)  # (B,)
    loss, grad_q = q_loss_gradient(online.forward(obs), actions, y, "mse")  # (B, A)
    online.backward(grad_q, input_grad=False)  # dL/dQ on the taken actions only
    optim.SGD(lr=lr).step(online.parameters(), online.gradients())
    return loss


def _sgd(net, lr, grads=None):
    grads = net.gradients() if grads is None else grads
    for name, p in net.parameters().items():
        p -= lr * grads[name]


def _step_with(grad_scale=1.0, loss_scale=1.0, bootstrap="target", all_actions=False):
    """The step with one thing changed: the gradient dL/dQ(s, a) scaled (B: no 1/B; 2: the
    loss without 1/2), the loss returned scaled, y bootstrapped from the online network
    (as a label), or a gradient on every action's Q(s, .)."""

    def step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
        net = online if bootstrap == "online" else target
        y = td_target(rewards, net.forward(next_obs), terminated, gamma)  # (B,)
        q = online.forward(obs)  # (B, A)
        rows, B = np.arange(len(y)), len(y)
        delta = q[rows, actions] - y
        grad = np.zeros_like(q)
        if all_actions:
            grad = (q - y[:, None]) / B
        else:
            grad[rows, actions] = delta / B
        online.backward(grad * (B if grad_scale == "B" else grad_scale), input_grad=False)
        _sgd(online, lr)
        return (B if loss_scale == "B" else loss_scale) * 0.5 * float(np.mean(delta**2))

    return step


def _step_through_target(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    """The full gradient of (Q(s, a) - r - gamma max Q(s', .))^2 / 2B, the target computed by
    the online network and differentiated too."""
    rows = np.arange(len(actions))
    q_next = online.forward(next_obs)  # (B, A)
    best = q_next.argmax(axis=1)
    y = rewards + gamma * ~terminated * q_next[rows, best]
    q = online.forward(obs)
    td = (q[rows, actions] - y) / len(y)  # (B,)
    grad = np.zeros_like(q)
    grad[rows, actions] = td
    online.backward(grad, input_grad=False)
    at_s = {k: g.copy() for k, g in online.gradients().items()}
    online.forward(next_obs)
    grad = np.zeros_like(q)
    grad[rows, best] = -gamma * ~terminated * td
    online.backward(grad, input_grad=False)
    _sgd(online, lr, {k: g + online.gradients()[k] for k, g in at_s.items()})
    return 0.5 * len(y) * np.sum(td**2)


def _step_no_terminal_mask(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    return ref_gradient_step(
        online, target, obs, actions, rewards, next_obs, np.zeros_like(terminated), gamma, lr
    )


def _step_updates_target(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    loss = ref_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr)
    target.load_parameters_from(online)
    return loss


STEP_MISTAKES = (
    Mistake(
        "online_bootstrap",
        "your target y comes from the online network: DQN's "
        "y = r + gamma max_a' Q_target(s', a') uses the target network, which stays fixed "
        "between syncs (bootstrapping from the network being trained chases its own "
        "moving estimate)",
        _step_with(bootstrap="online"),
    ),
    Mistake(
        "gradient_all_actions",
        "your step puts a gradient on every action's Q(s, .); "
        "only Q(s, a) of the action taken is in the loss",
        _step_with(all_actions=True),
        also=(_step_with(all_actions=True, loss_scale="B"),),
    ),
    Mistake(
        "differentiates_through_target",
        "your step differentiates through the target "
        "as well (the target computed by the online network and treated as a function of "
        "its weights); the target y is a fixed label from the target network",
        _step_through_target,
    ),
    Mistake("no_terminal_mask", NO_TERMINAL_MASK.message, _step_no_terminal_mask),
    Mistake(
        "no_mean",
        "your gradient is not divided by the batch size B: the loss is the "
        "mean 1/(2B) sum_i (Q(s_i, a_i) - y_i)^2, so dL/dQ(s_i, a_i) = delta_i / B",
        _step_with(grad_scale="B"),
        also=(_step_with(grad_scale="B", loss_scale="B"),),
    ),
    Mistake(
        "no_half",
        "your loss has no 1/2: L = 1/(2B) sum_i (Q(s_i, a_i) - y_i)^2, whose "
        "gradient is delta_i / B (without the 1/2 the loss doubles, and so does the step "
        "if you differentiate it)",
        _step_with(loss_scale=2.0),
        also=(_step_with(loss_scale=2.0, grad_scale=2.0),),
    ),
)


# -- the target network: the copy, and the training loop's sync and reward clipping -----------
def sync_run(f, sizes, seeds, X):
    """Sync two seeded MLPs with ``f``, then move the online one (as a gradient step
    does, in place); return both networks' outputs on X before and after that move."""
    from tinyrl.nn import MLP

    online = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[0]))
    target = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[1]))
    f(online, target)
    out = {"online after the sync": online.forward(X), "target after the sync": target.forward(X)}
    for p in online.parameters().values():
        p += 0.1  # the online network learns on
    out["target after the online network moved"] = target.forward(X)
    return out


def sync_inputs(rng):
    d, h, A = int(rng.integers(3, 5)), int(rng.integers(5, 9)), int(rng.integers(2, 4))
    return (d, h, A), rng.integers(2**31, size=2), rng.normal(size=(6, d))


def ref_sync(online, target):
    target.load_parameters_from(online)


def _sync_aliases(online, target):
    for mine, theirs in zip(target.layers, online.layers):
        for name in ("W", "b"):
            if hasattr(theirs, name):
                setattr(mine, name, getattr(theirs, name))


def _sync_into_dict(online, target):
    """``target.parameters()[k] = ...``: parameters() is a new dict, the network is unchanged."""


def _sync_backwards(online, target):
    online.load_parameters_from(target)


SYNC_MISTAKES = (
    Mistake(
        "aliases",
        "after your sync the target network shares the online network's "
        "arrays (no copy): every later step of the online network moves the target too; "
        "copy the values into the target's own arrays (p[...] = ..., or np.copyto)",
        _sync_aliases,
    ),
    Mistake(
        "no_effect",
        "your sync leaves the target network as it was: assigning into "
        "target.parameters() (a new dict) or rebinding a local name changes nothing; copy "
        "into the arrays themselves (p[...] = ...)",
        _sync_into_dict,
    ),
    Mistake(
        "backwards",
        "your sync copies the target network into the online one; "
        "theta^- <- theta copies the online weights into the target",
        _sync_backwards,
    ),
)
SYNC = (
    NETWORKS
    + """sync_target(online, target)
online.forward(X), target.forward(X)  # must be equal"""
)


def updates_run(f, sizes, seeds, batches, gamma, lr, target_every, X):
    """``f`` (dqn_updates) on two seeded MLPs; the losses and both networks' outputs on X."""
    from tinyrl.nn import MLP

    online = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[0]))
    target = MLP([int(s) for s in sizes], activation="relu", seed=int(seeds[1]))
    losses = f(online, target, batches, gamma, lr, target_every)
    return {
        "losses": np.asarray(losses, dtype=float),
        "online": online.forward(X),
        "target": target.forward(X),
    }


def updates_inputs(rng):
    """2C + 1 batches of 8 (syncs after steps C and 2C; C from 2 to 4), rewards of size 2
    (most outside [-1, 1])."""
    d, h, A, B = int(rng.integers(3, 5)), int(rng.integers(5, 9)), int(rng.integers(2, 4)), 8
    every = int(rng.integers(2, 5))
    batches = []
    for _ in range(2 * every + 1):
        terminated = rng.random(B) < 0.3
        batches.append(
            (
                rng.normal(size=(B, d)),
                rng.integers(0, A, B),
                2 * rng.normal(size=B),
                rng.normal(size=(B, d)),
                terminated,
            )
        )
    return (
        (d, h, A),
        rng.integers(2**31, size=2),
        batches,
        float(rng.uniform(0.8, 0.99)),
        float(rng.uniform(0.05, 0.2)),
        every,
        rng.normal(size=(6, d)),
    )


def _updates_with(clip=np.clip, when=lambda k, every: k % every == 0):
    """DQN's updates with another reward transform or another sync rule (k = 1, 2, ...)."""

    def updates(online, target, batches, gamma, lr, target_every):
        losses = []
        for k, (obs, actions, rewards, next_obs, terminated) in enumerate(batches, start=1):
            losses.append(
                ref_gradient_step(
                    online,
                    target,
                    obs,
                    actions,
                    clip(rewards, -1, 1),
                    next_obs,
                    terminated,
                    gamma,
                    lr,
                )
            )
            if when(k, target_every):
                ref_sync(online, target)
        return losses

    return updates


ref_updates = _updates_with()
UPDATES_MISTAKES = (
    Mistake(
        "no_reward_clipping",
        "your rewards are not clipped: DQN (the lecture) clips "
        "every reward to [-1, 1] before the target, y = clip(r, -1, 1) + gamma max ...",
        _updates_with(clip=lambda r, low, high: r),
    ),
    Mistake(
        "reward_sign",
        "your rewards go through np.sign: clipping keeps a reward inside "
        "[-1, 1] as it is (0.3 stays 0.3); use np.clip(r, -1, 1)",
        _updates_with(clip=lambda r, low, high: np.sign(r)),
    ),
    Mistake(
        "sync_every_step",
        "your target network is synced after every step: then it is "
        "the online network and nothing is held fixed; sync only after every "
        "target_every-th step",
        _updates_with(when=lambda k, every: True),
    ),
    Mistake(
        "never_syncs",
        "your target network is never synced: copy the online weights "
        "into it after every target_every-th step",
        _updates_with(when=lambda k, e: False),
    ),
    Mistake(
        "sync_off_by_one",
        "your target network is synced after steps 1, C + 1, 2C + 1, "
        "... (counting from 0?); sync after steps C, 2C, ... (the k-th step, k = 1, 2, "
        "..., when k % target_every == 0)",
        _updates_with(when=lambda k, every: (k - 1) % every == 0),
        also=(_updates_with(when=lambda k, every: k % every == 1),),
    ),
)
UPDATES = (
    NETWORKS
    + """losses = dqn_updates(online, target, batches, gamma, lr, target_every)
losses, online.forward(X), target.forward(X)"""
)


def present_updates(sizes, seeds, batches, gamma, lr, target_every, X):
    return {
        "sizes": [int(x) for x in sizes],
        "online_seed": int(seeds[0]),
        "target_seed": int(seeds[1]),
        "batches": batches,
        "gamma": gamma,
        "lr": lr,
        "target_every": target_every,
        "X": X,
    }


def present_sync(sizes, seeds, X):
    return {
        "sizes": [int(x) for x in sizes],
        "online_seed": int(seeds[0]),
        "target_seed": int(seeds[1]),
        "X": X,
    }


EXERCISE = Exercise(
    id="06",
    title="DQN: the replay buffer, the TD target, a gradient step, the target network",
    references=("tinyrl.agents",),
    checks=(
        Check(
            "buffer_ring",
            "ReplayBuffer",
            2,
            fill_inputs,
            ReferenceBuffer,
            description="when full, overwrite the oldest row: transition t in row t % capacity",
            call=fill_buffer,
            compare=stored_like,
            template=FILL,
            mistakes=(
                Mistake(
                    "never_overwrites",
                    "your buffer stops storing once it is "
                    "full, so it keeps the oldest transitions; a ring buffer "
                    "overwrites the oldest one (row t % capacity)",
                    NeverOverwrites,
                ),
                Mistake(
                    "overwrites_last_row",
                    "once full, your buffer writes every "
                    "new transition into its last row; the write position must "
                    "wrap around to 0 (t % capacity)",
                    OverwritesLastRow,
                ),
                Mistake(
                    "pointer_from_len",
                    "your write position is len(buffer) % "
                    "capacity: once the buffer is full that is always row 0; keep "
                    "a position of its own that moves on by one (mod capacity) "
                    "after every add",
                    WritesAtLen,
                ),
                Mistake(
                    "len_not_capped",
                    "your len(buffer) counts every transition "
                    "ever added; it is the number stored, at most capacity",
                    LenNotCapped,
                ),
                Mistake(
                    "float_actions",
                    "your buffer stores the actions as floats: "
                    "np.zeros(capacity) is float64; give the actions array "
                    "dtype=np.int64 so that a sampled batch can index Q(s, .)",
                    FloatActions,
                ),
            ),
        ),
        Check(
            "buffer_sample",
            "ReplayBuffer",
            1,
            sample_inputs,
            ReferenceBuffer,
            description="uniform samples of the filled rows only, fields kept together",
            call=sample_from_buffer,
            compare=sampled_like,
            template=SAMPLE,
            mistakes=(
                Mistake(
                    "samples_empty_rows",
                    "your sample draws indices over the "
                    "whole capacity, empty rows included: draw them in 0 .. "
                    "len(buffer) - 1",
                    SamplesEmptyRows,
                ),
                Mistake(
                    "mixed_fields",
                    "your sample draws separate indices for each "
                    "field, so a sampled row mixes different transitions: draw one "
                    "index array and use it for every field",
                    MixesFields,
                ),
            ),
        ),
        Check(
            "td_target",
            "td_target",
            2,
            td_inputs,
            td_target,
            cases=4,
            arguments=("rewards", "next_q", "terminated", "gamma"),
            description="y = r + gamma max_a' Q_target(s', a'), y = r when terminated",
            mistakes=TD_MISTAKES,
        ),
        Check(
            "dqn_gradient_step",
            "dqn_gradient_step",
            3,
            step_inputs,
            ref_gradient_step,
            description="one SGD step on 1/(2B) sum (Q(s,a) - y)^2, gradient on Q(s, a) only",
            call=dqn_step,
            present=present_step,
            template=STEP,
            mistakes=STEP_MISTAKES,
        ),
        Check(
            "dqn_target_fixed",
            "dqn_gradient_step",
            1,
            target_inputs,
            ref_gradient_step,
            description="the target network does not move during the step",
            call=dqn_step,
            present=present_step,
            template=TARGET,
            mistakes=(
                Mistake(
                    "updates_target",
                    "your step changes the target network; it "
                    "must stay fixed during the step (it is synced with the "
                    "online network only every few hundred steps)",
                    _step_updates_target,
                ),
            ),
        ),
        Check(
            "sync_target",
            "sync_target",
            1,
            sync_inputs,
            ref_sync,
            description="theta^- <- theta: a copy of the online weights, not the same arrays",
            call=sync_run,
            present=present_sync,
            template=SYNC,
            mistakes=SYNC_MISTAKES,
        ),
        Check(
            "dqn_updates",
            "dqn_updates",
            2,
            updates_inputs,
            ref_updates,
            description="rewards clipped to [-1, 1], a step per batch, a sync every C steps",
            call=updates_run,
            present=present_updates,
            template=UPDATES,
            mistakes=UPDATES_MISTAKES,
        ),
    ),
)
