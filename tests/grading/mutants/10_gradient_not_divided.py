# expect: fails=bc_loss_gradient,bc_step,bc_epoch mistake=gradient_not_divided
# The derivative of one pair's error, not of the mean.
def bc_loss_gradient(pred, actions):
    return pred - actions
