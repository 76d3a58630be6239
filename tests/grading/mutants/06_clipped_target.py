# expect: fails=td_target,dqn_gradient_step,dqn_updates mistake=clipped_target
# Clips the target itself instead of the rewards.
import numpy as np


def td_target(rewards, next_q, terminated, gamma):
    y = np.where(terminated, rewards, rewards + gamma * next_q.max(axis=1))
    return np.clip(y, -1, 1)
