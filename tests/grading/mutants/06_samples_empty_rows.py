# expect: fails=buffer_sample mistake=samples_empty_rows
# Samples indices over the whole capacity, including rows never written.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def sample(self, batch_size, rng):
        i = rng.integers(0, self.capacity, size=batch_size)
        return self.obs[i], self.actions[i], self.rewards[i], self.next_obs[i], self.terminated[i]
