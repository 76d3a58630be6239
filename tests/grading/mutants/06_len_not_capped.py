# expect: fails=buffer_ring mistake=len_not_capped
# Counts every transition ever added: len grows past the capacity.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def __init__(self, capacity, obs_dim):
        super().__init__(capacity, obs_dim)
        self.count = 0

    def add(self, obs, action, reward, next_obs, terminated):
        super().add(obs, action, reward, next_obs, terminated)
        self.count += 1

    def __len__(self):
        return self.count
