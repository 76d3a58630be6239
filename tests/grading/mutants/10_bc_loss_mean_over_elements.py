# expect: fails=bc_loss,bc_step,bc_epoch mistake=loss_mean_over_elements
# np.mean over every number of the (N, act_dim) array: divides by N * act_dim.
def bc_loss(pred, actions):
    return 0.5 * float(np.mean((pred - actions) ** 2))
