# expect: fails=epsilon_greedy mistake=explores_non_greedy
# Explores only among the actions that are not best (a common reading of "a random action");
# when every action is best it picks among them all.
import numpy as np


def epsilon_greedy(q_values, epsilon, rng):
    best = np.flatnonzero(q_values == q_values.max())
    others = np.flatnonzero(q_values < q_values.max())
    if rng.random() < epsilon and len(others):
        return int(rng.choice(others))
    return int(rng.choice(best))
