# expect: fails=dqn_updates mistake=reward_sign
# np.sign instead of np.clip: 0.3 becomes 1.
import numpy as np


def dqn_updates(online, target, batches, gamma, lr, target_every):
    losses = []
    for k, (obs, actions, rewards, next_obs, terminated) in enumerate(batches, start=1):
        clipped = np.sign(rewards)
        losses.append(
            dqn_gradient_step(
                online, target, obs, actions, clipped, next_obs, terminated, gamma, lr
            )
        )
        if k % target_every == 0:
            sync_target(online, target)
    return losses
