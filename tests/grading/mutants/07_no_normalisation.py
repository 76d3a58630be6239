# expect: fails=reinforce_update mistake=no_normalisation
# The update uses the raw returns, not (G - mean) / std over the batch.
def reinforce_update(net, obs, actions, rewards, gamma, lr):
    G = discounted_returns(rewards, gamma)
    net.backward(policy_gradient(net.forward(obs), actions, G), input_grad=False)
    for name, p in net.parameters().items():
        p -= lr * net.gradients()[name]
