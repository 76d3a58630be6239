# expect: fails=buffer_ring mistake=overwrites_last_row
# The write position stops at the last row instead of wrapping around to 0.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def add(self, obs, action, reward, next_obs, terminated):
        i = self.position
        self.obs[i], self.actions[i], self.rewards[i] = obs, action, reward
        self.next_obs[i], self.terminated[i] = next_obs, terminated
        self.position = min(i + 1, self.capacity - 1)
        self.size = min(self.size + 1, self.capacity)
