# expect: fails=bc_loss_gradient,bc_step,bc_epoch mistake=gradient_mean_over_elements
# Divides by pred.size, as if the loss were np.mean over every number.
def bc_loss_gradient(pred, actions):
    return (pred - actions) / pred.size
