# expect: fails=discriminator_loss mistake=discriminator_gradient_sign
# The gradient of the log-likelihood (to maximise) instead of the loss.
def discriminator_loss(z_expert, z_policy):
    loss = np.mean(np.logaddexp(0.0, -z_expert)) + np.mean(np.logaddexp(0.0, z_policy))
    D_expert, D_policy = 1 / (1 + np.exp(-z_expert)), 1 / (1 + np.exp(-z_policy))
    return float(loss), (1 - D_expert) / len(z_expert), -D_policy / len(z_policy)
