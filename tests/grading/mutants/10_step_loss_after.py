# expect: fails=bc_step,bc_epoch mistake=step_loss_after
# Reports the loss of the new parameters.
def bc_step(W, b, obs, actions, lr):
    pred = obs @ W + b
    G = bc_loss_gradient(pred, actions)
    W, b = W - lr * obs.T @ G, b - lr * G.sum(axis=0)
    return bc_loss(obs @ W + b, actions), W, b
