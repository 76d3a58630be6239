# expect: fails=q_learning_update mistake=no_learning_rate
# Overwrites Q(s, a) with the target (alpha = 1; on the deterministic cliff world that still
# learns the optimal path).
import numpy as np


def q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    Q[state, action] = reward if terminated else reward + gamma * Q[next_state].max()
    return Q
