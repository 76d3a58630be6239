# expect: fails=dqn_gradient_step,dqn_updates mistake=no_half
# The loss without its 1/2, and its gradient 2 delta / B.
import numpy as np


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)
    q = online.forward(obs)
    rows = np.arange(len(actions))
    delta = q[rows, actions] - y
    grad_q = np.zeros_like(q)
    grad_q[rows, actions] = 2 * delta / len(delta)
    online.backward(grad_q)
    gradients = online.gradients()
    for name, p in online.parameters().items():
        p -= lr * gradients[name]
    return float(np.mean(delta**2))
