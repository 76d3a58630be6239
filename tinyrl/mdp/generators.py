"""Random MDPs for tests and exercises."""

import numpy as np

from tinyrl._checks import check_int, check_number
from tinyrl.mdp.sparse import SparseMDP

__all__ = ["random_mdp"]


def random_mdp(
    n_states,
    n_actions,
    *,
    seed,
    n_successors=None,
    n_terminal=0,
    discount=0.9,
    reward_scale=1.0,
    sparse=False,
):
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
    n_states = check_int("n_states", n_states, low=1)
    n_actions = check_int("n_actions", n_actions, low=1)
    K = (
        n_states
        if n_successors is None
        else check_int("n_successors", n_successors, low=1, high=n_states)
    )
    n_terminal = check_int("n_terminal", n_terminal, low=0, high=n_states - 1)
    reward_scale = check_number("reward_scale", reward_scale, low=0)
    rng = np.random.default_rng(seed)
    S, A = n_states, n_actions
    # K distinct successors per (s, a): the first K of a random permutation of the states.
    successors = np.argsort(rng.random((S, A, S)), axis=-1)[..., :K]  # (S, A, K)
    probabilities = rng.dirichlet(np.ones(K), size=(S, A))  # (S, A, K)
    rewards = rng.uniform(-reward_scale, reward_scale, size=(S, A))
    terminal = np.arange(S) >= S - n_terminal
    mdp = SparseMDP(successors, probabilities, rewards, terminal=terminal, discount=discount)
    return mdp if sparse else mdp.to_dense()
