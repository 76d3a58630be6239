# expect: fails=value_iteration,value_iteration_room mistake=one_sweep
# The return is indented into the loop: value iteration stops after one backup.
import numpy as np


def value_iteration(T, R, gamma, terminal, tol=1e-10, max_iterations=100_000):
    V = np.zeros(len(terminal))
    for _ in range(max_iterations):
        V_new = bellman_backup(T, R, V, gamma, terminal)
        converged = np.max(np.abs(V_new - V)) < tol
        V = V_new
        if converged:
            break
        return V, q_values(T, R, V, gamma, terminal).argmax(axis=1)
    return V, q_values(T, R, V, gamma, terminal).argmax(axis=1)
