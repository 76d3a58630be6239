# expect: fails=dqn_gradient_step,dqn_updates mistake=gradient_all_actions
# The error (Q(s, .) - y) / B is sent back for every action, not only the one taken.
import numpy as np


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    y = td_target(rewards, target.forward(next_obs), terminated, gamma)
    q = online.forward(obs)
    online.backward((q - y[:, None]) / len(y))
    gradients = online.gradients()
    for name, p in online.parameters().items():
        p -= lr * gradients[name]
    return float(0.5 * np.mean((q[np.arange(len(y)), actions] - y) ** 2))
