# expect: fails=bc_step,bc_epoch mistake=mutates_input
# Right values, but W and b are updated in the caller's arrays (bc_epoch then changes its W too).
def bc_step(W, b, obs, actions, lr):
    pred = obs @ W + b
    G = bc_loss_gradient(pred, actions)
    W -= lr * obs.T @ G
    b -= lr * G.sum(axis=0)
    return bc_loss(pred, actions), W, b
