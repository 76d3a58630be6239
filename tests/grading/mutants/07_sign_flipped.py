# expect: fails=policy_gradient,reinforce_update mistake=sign_flipped
# The gradient of +sum_t G_t log pi(a_t | s_t): descending on it makes bad moves likelier.
import numpy as np


def policy_gradient(logits, actions, returns):
    e = np.exp(logits - logits.max(axis=1, keepdims=True))
    pi = e / e.sum(axis=1, keepdims=True)
    onehot = np.eye(logits.shape[1])[actions]
    return (onehot - pi) * returns[:, None]
