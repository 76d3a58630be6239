# expect: fails=q_learning_update,q_learning mistake=td_error_sign
# TD error taken as Q(s, a) - target: every update moves away from the target.
import numpy as np


def q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    target = reward if terminated else reward + gamma * Q[next_state].max()
    Q[state, action] += alpha * (Q[state, action] - target)
    return Q
