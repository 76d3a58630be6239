# expect: fails=gae mistake=gae_bootstraps_terminated
# Bootstraps from V(s') at every step, terminated or not (the trace still stops at episode ends).
import numpy as np


def gae(rewards, values, next_values, terminated, truncated, gamma, lam):
    delta = rewards + gamma * next_values - values
    not_done = ~(terminated | truncated)
    A = np.zeros_like(delta, dtype=float)
    running = np.zeros_like(A[0])
    for t in reversed(range(len(delta))):
        running = delta[t] + gamma * lam * not_done[t] * running
        A[t] = running
    return A
