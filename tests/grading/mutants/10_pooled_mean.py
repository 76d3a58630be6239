# expect: fails=discriminator_loss mistake=pooled_mean
# One binary cross-entropy over all pairs together (labels right, one mean over n_E + n_pi).
def discriminator_loss(z_expert, z_policy):
    z = np.concatenate([z_expert, z_policy])
    y = np.concatenate([np.ones(len(z_expert)), np.zeros(len(z_policy))])
    loss = np.mean(y * np.logaddexp(0.0, -z) + (1 - y) * np.logaddexp(0.0, z))
    grad = (1 / (1 + np.exp(-z)) - y) / len(z)
    return float(loss), grad[: len(z_expert)], grad[len(z_expert) :]
