# expect: fails=bc_loss,bc_step,bc_epoch mistake=loss_no_half
# The mean squared error without the lecture's 1/2 (bc_step and bc_epoch return this loss).
def bc_loss(pred, actions):
    return float(np.sum((pred - actions) ** 2)) / len(pred)
