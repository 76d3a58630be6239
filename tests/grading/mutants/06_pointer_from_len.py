# expect: fails=buffer_ring mistake=pointer_from_len
# Writes to row len(self) % capacity instead of keeping a write position: once the buffer
# is full, every new transition lands in row 0.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def add(self, obs, action, reward, next_obs, terminated):
        i = len(self) % self.capacity
        self.obs[i], self.actions[i], self.rewards[i] = obs, action, reward
        self.next_obs[i], self.terminated[i] = next_obs, terminated
        self.size = min(self.size + 1, self.capacity)
