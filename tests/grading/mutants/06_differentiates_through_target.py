# expect: fails=dqn_gradient_step,dqn_updates mistake=differentiates_through_target
# The target comes from the online network and the step follows the full gradient of
# (Q(s, a) - r - gamma max_a' Q(s', a'))^2 / 2B, through the target as well.
import numpy as np


def dqn_gradient_step(online, target, obs, actions, rewards, next_obs, terminated, gamma, lr):
    rows = np.arange(len(actions))
    q_next = online.forward(next_obs)
    best = q_next.argmax(axis=1)
    y = rewards + gamma * ~terminated * q_next[rows, best]
    q = online.forward(obs)
    delta = (q[rows, actions] - y) / len(y)
    grad_q = np.zeros_like(q)
    grad_q[rows, actions] = delta
    online.backward(grad_q)
    total = {name: g.copy() for name, g in online.gradients().items()}
    online.forward(next_obs)  # d(-gamma max Q(s', .))/d theta as well
    grad_next = np.zeros_like(q)
    grad_next[rows, best] = -gamma * ~terminated * delta
    online.backward(grad_next)
    for name, p in online.parameters().items():
        p -= lr * (total[name] + online.gradients()[name])
    return float(0.5 * len(y) * np.sum(delta**2))
