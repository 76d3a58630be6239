# expect: fails=dqn_updates mistake=sync_off_by_one
# Counts the steps from 0: syncs after steps 1, C + 1, 2C + 1, ...
import numpy as np


def dqn_updates(online, target, batches, gamma, lr, target_every):
    losses = []
    for k, (obs, actions, rewards, next_obs, terminated) in enumerate(batches):
        clipped = np.clip(rewards, -1.0, 1.0)
        losses.append(
            dqn_gradient_step(
                online, target, obs, actions, clipped, next_obs, terminated, gamma, lr
            )
        )
        if k % target_every == 0:
            sync_target(online, target)
    return losses
