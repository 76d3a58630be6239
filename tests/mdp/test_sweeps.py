"""The side modules held to the plain versions: Gauss-Seidel sweeps, the loop of value iteration."""

import numpy as np

from tinyrl.mdp import bellman_backup, random_mdp, value_iteration
from tinyrl.mdp.sweeps import gauss_seidel_sweep


def test_a_gauss_seidel_sweep_is_the_plain_backup_one_state_at_a_time():
    for seed in range(10):
        mdp = random_mdp(9, 3, seed=seed, n_successors=4, n_terminal=1, discount=0.9)
        V = np.random.default_rng(seed).normal(size=9)
        V[mdp.terminal] = 0.0
        before = V.copy()
        expected = V.copy()
        for s in range(9):  # state s sees the values of states 0..s-1 already updated
            expected[s] = bellman_backup(mdp, expected, 0.9)[s]
        for model in (mdp, mdp.to_sparse()):
            assert np.allclose(gauss_seidel_sweep(model, V, 0.9), expected, atol=1e-13)
            assert np.array_equal(V, before)  # the input is not modified


def test_value_iteration_is_the_plain_loop_of_backups_bit_for_bit():
    for seed in range(10):
        mdp = random_mdp(12, 3, seed=seed, n_successors=3, n_terminal=seed % 2, discount=0.95)
        for model in (mdp, mdp.to_sparse()):
            V, k = np.zeros(12), 0
            while True:  # the lecture: V_{k+1} = T V_k until max |change| < tol
                V_new, k = bellman_backup(model, V), k + 1
                done = np.abs(V_new - V).max() < 1e-9
                V = V_new
                if done:
                    break
            sol = value_iteration(model, tol=1e-9)
            assert sol.iterations == k and np.array_equal(sol.V, V)
