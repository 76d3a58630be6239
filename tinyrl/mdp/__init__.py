"""Tabular MDPs and their exact solvers: the Bellman equation, value and policy iteration.

- ``model``            :class:`TabularMDP`, the dense model (S, A, S)
- ``sparse``           :class:`SparseMDP`, successor lists (S, A, K) for large MDPs
- ``validation``       the checks a model runs on its arrays
- ``generators``       :func:`random_mdp` for tests and exercises
- ``bellman``          the Bellman backups, greedy policy extraction, the :class:`Solution` object
- ``value_iteration``  value iteration and Q-value iteration
- ``policy_iteration`` exact and iterative policy evaluation, policy iteration
- ``divergence``       gamma = 1: the states that never reach a terminal, a proof of divergence
- ``sweeps``           Gauss-Seidel (in-place) sweeps for value iteration
- ``regimes``          how the optimal policy changes with a parameter (the phase diagram)

Every solver accepts either form of model and returns a :class:`Solution`.

>>> from tinyrl.mdp import random_mdp, value_iteration
>>> value_iteration(random_mdp(5, 2, seed=0), gamma=0.9).converged
True
"""

from tinyrl.mdp.bellman import Solution, bellman_backup, greedy_policy
from tinyrl.mdp.divergence import unbounded_states
from tinyrl.mdp.generators import random_mdp
from tinyrl.mdp.model import TabularMDP
from tinyrl.mdp.policy_iteration import policy_evaluation, policy_iteration
from tinyrl.mdp.regimes import Regime, policy_regimes, solve_exactly
from tinyrl.mdp.sparse import SparseMDP
from tinyrl.mdp.value_iteration import q_value_iteration, value_iteration

__all__ = [
    "TabularMDP",
    "SparseMDP",
    "random_mdp",
    "Solution",
    "bellman_backup",
    "greedy_policy",
    "value_iteration",
    "q_value_iteration",
    "unbounded_states",
    "policy_evaluation",
    "policy_iteration",
    "Regime",
    "policy_regimes",
    "solve_exactly",
]
