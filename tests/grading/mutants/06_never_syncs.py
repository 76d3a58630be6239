# expect: fails=dqn_updates mistake=never_syncs
# The sync was forgotten.
import numpy as np


def dqn_updates(online, target, batches, gamma, lr, target_every):
    losses = []
    for k, (obs, actions, rewards, next_obs, terminated) in enumerate(batches, start=1):
        clipped = np.clip(rewards, -1.0, 1.0)
        losses.append(
            dqn_gradient_step(
                online, target, obs, actions, clipped, next_obs, terminated, gamma, lr
            )
        )
    return losses
