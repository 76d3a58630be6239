# expect: fails=buffer_ring mistake=float_actions
# np.zeros(capacity) for the actions: they come back as floats, useless as indices.
import numpy as np

_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def __init__(self, capacity, obs_dim):
        super().__init__(capacity, obs_dim)
        self.actions = np.zeros(capacity)
