# expect: fails=bc_epoch mistake=mixed_pairs
# Shuffles observations and actions separately: each gets its own permutation.
def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    rng = np.random.default_rng(seed)
    obs = obs[rng.permutation(len(obs))]
    actions = actions[rng.permutation(len(actions))]
    losses = []
    for start in range(0, len(obs), batch_size):
        loss, W, b = bc_step(
            W, b, obs[start : start + batch_size], actions[start : start + batch_size], lr
        )
        losses.append(loss)
    return W, b, float(np.mean(losses))
