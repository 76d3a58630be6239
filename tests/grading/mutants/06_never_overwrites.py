# expect: fails=buffer_ring mistake=never_overwrites
# Once full, new transitions are dropped: the buffer keeps the oldest ones.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def add(self, obs, action, reward, next_obs, terminated):
        if self.size < self.capacity:
            super().add(obs, action, reward, next_obs, terminated)
