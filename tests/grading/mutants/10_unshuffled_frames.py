# expect: fails=bc_epoch mistake=unshuffled_frames
# Cloning on consecutive frames: minibatches taken in the recording's order (the seed unused).
def bc_epoch(W, b, obs, actions, lr, batch_size, seed):
    losses = []
    for start in range(0, len(obs), batch_size):
        loss, W, b = bc_step(
            W, b, obs[start : start + batch_size], actions[start : start + batch_size], lr
        )
        losses.append(loss)
    return W, b, float(np.mean(losses))
