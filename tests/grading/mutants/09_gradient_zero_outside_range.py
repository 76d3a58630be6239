# expect: fails=clipped_surrogate_gradient,ppo_policy_loss mistake=gradient_zero_outside_range
# Zero gradient whenever the ratio is outside [1 - eps, 1 + eps], on both sides.
import numpy as np


def clipped_surrogate_gradient(ratio, A, epsilon):
    return np.where((ratio > 1 - epsilon) & (ratio < 1 + epsilon), A, 0.0)
