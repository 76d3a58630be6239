# expect: fails=ppo_policy_loss mistake=advantage_not_normalised
# Uses the raw advantages in the surrogate.
import numpy as np


def ppo_policy_loss(logp, old_logp, A, epsilon):
    ratio = np.exp(logp - old_logp)
    loss = -float(clipped_surrogate(ratio, A, epsilon).mean())
    grad = -clipped_surrogate_gradient(ratio, A, epsilon) * ratio / len(A)
    return loss, grad
