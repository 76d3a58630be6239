# expect: fails=bc_step,bc_epoch mistake=step_bias_fixed
# Updates W only; the bias keeps its value.
def bc_step(W, b, obs, actions, lr):
    pred = obs @ W + b
    G = bc_loss_gradient(pred, actions)
    return bc_loss(pred, actions), W - lr * obs.T @ G, b.copy()
