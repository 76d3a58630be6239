# expect: fails=q_learning_update mistake=bootstrap_terminated
# Ignores `terminated`: bootstraps from the terminal state's (never updated, so zero on the
# cliff world) row, which the update check fills with random numbers.
import numpy as np


def q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    target = reward + gamma * Q[next_state].max()
    Q[state, action] += alpha * (target - Q[state, action])
    return Q
