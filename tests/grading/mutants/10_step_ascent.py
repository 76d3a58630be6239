# expect: fails=bc_step,bc_epoch mistake=step_ascent
# Adds the gradient: gradient ascent on the loss.
def bc_step(W, b, obs, actions, lr):
    pred = obs @ W + b
    G = bc_loss_gradient(pred, actions)
    return bc_loss(pred, actions), W + lr * obs.T @ G, b + lr * G.sum(axis=0)
