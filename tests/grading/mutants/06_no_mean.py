# expect: fails=dqn_gradient_step,dqn_updates mistake=no_mean
# The gradient delta is not divided by the batch size (the loss still is a mean).
import numpy as np


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)
    q = online.forward(obs)
    rows = np.arange(len(actions))
    delta = q[rows, actions] - y
    grad_q = np.zeros_like(q)
    grad_q[rows, actions] = delta
    online.backward(grad_q)
    gradients = online.gradients()
    for name, p in online.parameters().items():
        p -= lr * gradients[name]
    return float(0.5 * np.mean(delta**2))
