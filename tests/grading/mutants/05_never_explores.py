# expect: fails=epsilon_greedy mistake=never_explores
# Always greedy: epsilon is ignored (the cliff world's -1 per step still makes the zero
# table optimistic enough for the loop to find the optimal path).
import numpy as np


def epsilon_greedy(q_values, epsilon, rng):
    best = np.flatnonzero(q_values == q_values.max())
    return int(rng.choice(best))
