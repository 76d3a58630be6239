# expect: fails=bc_epoch mistake=drops_last_batch
# Only whole minibatches: N // batch_size steps, the remainder is never used.
def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    order = np.random.default_rng(seed).permutation(len(obs))
    losses = []
    for k in range(len(obs) // batch_size):
        idx = order[k * batch_size : (k + 1) * batch_size]
        loss, W, b = bc_step(W, b, obs[idx], actions[idx], lr)
        losses.append(loss)
    return W, b, float(np.mean(losses))
