# expect: fails=buffer_sample mistake=mixed_fields
# A fresh set of indices for every field: a sampled row mixes transitions.
_ReplayBuffer = ReplayBuffer


class ReplayBuffer(_ReplayBuffer):
    def sample(self, batch_size, rng):
        def pick(x):
            return x[rng.integers(0, self.size, size=batch_size)]

        return (
            pick(self.obs),
            pick(self.actions),
            pick(self.rewards),
            pick(self.next_obs),
            pick(self.terminated),
        )
