# expect: fails=dqn_updates mistake=sync_every_step
# The target network is synced after every step.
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
        if True:
            sync_target(online, target)
    return losses
