# expect: fails=bc_loss,bc_step,bc_epoch mistake=loss_summed
# Half the sum of squares, never divided by N.
def bc_loss(pred, actions):
    return 0.5 * float(np.sum((pred - actions) ** 2))
