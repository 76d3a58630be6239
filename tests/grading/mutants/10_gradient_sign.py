# expect: fails=bc_loss_gradient,bc_step,bc_epoch mistake=gradient_sign
# The target minus the prediction (bc_step then climbs the loss).
def bc_loss_gradient(pred, actions):
    return (actions - pred) / len(pred)
