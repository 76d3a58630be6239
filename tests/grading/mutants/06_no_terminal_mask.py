# expect: fails=td_target,dqn_gradient_step,dqn_updates mistake=no_terminal_mask
# Bootstraps from every next state, terminal ones included.
import numpy as np


def td_target(rewards, next_q, terminated, gamma):
    return rewards + gamma * next_q.max(axis=1)
