# expect: fails=clipped_surrogate,ppo_policy_loss mistake=clip_advantage
# Clips the advantage instead of the ratio (the policy loss calls this function, so it fails too).
import numpy as np


def clipped_surrogate(ratio, A, epsilon):
    return np.minimum(ratio * A, ratio * np.clip(A, 1 - epsilon, 1 + epsilon))
