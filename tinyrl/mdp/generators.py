"""Random MDPs for tests and exercises."""

import numpy as np

from .model import SparseMDP

__all__ = ["random_mdp"]


def random_mdp(n_states, n_actions, *, seed, n_successors=None, n_terminal=0,
               discount=0.9, reward_scale=1.0, sparse=False):
    """A random MDP for tests and exercises.

    Each (s, a) goes to ``n_successors`` distinct random states with Dirichlet(1) probabilities
    and has a reward drawn uniformly from ``[-reward_scale, reward_scale]``.

    Parameters
    ----------
    n_states, n_actions : int >= 1
    seed : int or numpy.random.Generator
    n_successors : int in [1, n_states], optional
        Successors per (s, a); default all states (a fully dense MDP).
    n_terminal : int in [0, n_states), default 0
        The last ``n_terminal`` states are terminal.
    discount : float in [0, 1], default 0.9
    reward_scale : float >= 0, default 1.0
    sparse : bool, default False
        Return a :class:`SparseMDP` instead of a :class:`TabularMDP`.

    Returns
    -------
    TabularMDP or SparseMDP

    Examples
    --------
    >>> mdp = random_mdp(5, 2, seed=0)
    >>> mdp.transitions.shape, np.allclose(mdp.transitions.sum(-1), 1)
    ((5, 2, 5), True)
    """
    for name, value, low in [("n_states", n_states, 1), ("n_actions", n_actions, 1)]:
        if int(value) != value or value < low:
            raise ValueError(f"{name}: expected an integer >= {low}, got {value!r}")
    K = n_states if n_successors is None else n_successors
    if not 1 <= K <= n_states:
        raise ValueError(f"n_successors: expected an integer in [1, {n_states}], got {K!r}")
    if not 0 <= n_terminal < n_states:
        raise ValueError(f"n_terminal: expected an integer in [0, {n_states}), got {n_terminal!r}")
    rng = np.random.default_rng(seed)
    S, A = n_states, n_actions
    # K distinct successors per (s, a): the first K of a random permutation of the states.
    successors = np.argsort(rng.random((S, A, S)), axis=-1)[..., :K]   # (S, A, K)
    probabilities = rng.dirichlet(np.ones(K), size=(S, A))              # (S, A, K)
    rewards = rng.uniform(-reward_scale, reward_scale, size=(S, A))
    terminal = np.arange(S) >= S - n_terminal
    mdp = SparseMDP(successors, probabilities, rewards, terminal=terminal, discount=discount)
    return mdp if sparse else mdp.to_dense()
