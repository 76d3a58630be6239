# expect: fails=dqn_updates mistake=no_reward_clipping
# The rewards go to the step as they are.
import numpy as np


def dqn_updates(online, target, batches, gamma, lr, target_every):
    losses = []
    for k, (obs, actions, rewards, next_obs, terminated) in enumerate(batches, start=1):
        clipped = rewards
        losses.append(
            dqn_gradient_step(
                online, target, obs, actions, clipped, next_obs, terminated, gamma, lr
            )
        )
        if k % target_every == 0:
            sync_target(online, target)
    return losses
