# expect: fails=bellman_backup,value_iteration,value_iteration_room,policy_iteration mistake=reward_not_weighted
# The expected reward adds R(s, a, s') over every s' instead of weighting it by T(s, a, s').
import numpy as np


def q_values(T, R, V, gamma, terminal):
    V_next = np.where(terminal, 0.0, V)
    Q = R.sum(axis=2) + gamma * T @ V_next
    return np.where(terminal[:, None], 0.0, Q)
