# expect: fails=discriminator_loss mistake=labels_swapped
# The discriminator trained on the wrong labels: the policy's pairs as 1, the expert's as 0.
def discriminator_loss(z_expert, z_policy):
    loss = np.mean(np.logaddexp(0.0, z_expert)) + np.mean(np.logaddexp(0.0, -z_policy))
    D_expert, D_policy = 1 / (1 + np.exp(-z_expert)), 1 / (1 + np.exp(-z_policy))
    return float(loss), D_expert / len(z_expert), (D_policy - 1) / len(z_policy)
