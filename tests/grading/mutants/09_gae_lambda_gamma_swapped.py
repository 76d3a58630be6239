# expect: fails=gae mistake=lambda_gamma_swapped
# The TD error discounts V(s') by lambda and the trace by lambda * gamma (the thesis's own text
# calls lambda "the regularization parameter gamma").
import numpy as np


def gae(rewards, values, next_values, terminated, truncated, gamma, lam):
    delta = rewards + lam * ~terminated * next_values - values
    not_done = ~(terminated | truncated)
    A = np.zeros_like(delta, dtype=float)
    running = np.zeros_like(A[0])
    for t in reversed(range(len(delta))):
        running = delta[t] + lam * gamma * not_done[t] * running
        A[t] = running
    return A
