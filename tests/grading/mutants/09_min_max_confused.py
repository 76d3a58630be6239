# expect: fails=clipped_surrogate,ppo_policy_loss mistake=min_max_confused
# The max of the two terms: an optimistic bound that rewards moving the ratio without limit.
import numpy as np


def clipped_surrogate(ratio, A, epsilon):
    return np.maximum(ratio * A, np.clip(ratio, 1 - epsilon, 1 + epsilon) * A)
