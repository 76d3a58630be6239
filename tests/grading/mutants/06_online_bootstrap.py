# expect: fails=dqn_gradient_step,dqn_updates mistake=online_bootstrap
# The target y is computed with the online network (kept as a label, not differentiated).
import numpy as np


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, online.forward(next_obs), terminated, gamma)
    q = online.forward(obs)
    rows = np.arange(len(actions))
    delta = q[rows, actions] - y
    grad_q = np.zeros_like(q)
    grad_q[rows, actions] = delta / len(delta)
    online.backward(grad_q)
    gradients = online.gradients()
    for name, p in online.parameters().items():
        p -= lr * gradients[name]
    return float(0.5 * np.mean(delta**2))
