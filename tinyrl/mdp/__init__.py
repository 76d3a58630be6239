"""Tabular MDPs and their exact solvers (the Bellman equation, value and policy iteration).
"""

from .model import SparseMDP, TabularMDP, random_mdp

__all__ = ["TabularMDP", "SparseMDP", "random_mdp"]
