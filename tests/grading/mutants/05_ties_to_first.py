# expect: fails=epsilon_greedy mistake=ties_to_first
# np.argmax breaks every tie towards the first best action.
import numpy as np


def epsilon_greedy(q_values, epsilon, rng):
    if rng.random() < epsilon:
        return int(rng.integers(len(q_values)))
    return int(np.argmax(q_values))
