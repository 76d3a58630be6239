# expect: fails=policy_gradient,reinforce_update mistake=supervised_label
# The sampled move used as the label of a supervised net: cross-entropy without the return.
import numpy as np


def policy_gradient(logits, actions, returns):
    e = np.exp(logits - logits.max(axis=1, keepdims=True))
    pi = e / e.sum(axis=1, keepdims=True)
    pi[np.arange(len(actions)), actions] -= 1.0
    return pi
