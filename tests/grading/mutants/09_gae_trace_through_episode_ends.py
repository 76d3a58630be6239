# expect: fails=gae mistake=trace_through_episode_ends
# Stops bootstrapping at terminated steps but lets the trace run on into the next episode.
import numpy as np


def gae(rewards, values, next_values, terminated, truncated, gamma, lam):
    delta = rewards + gamma * ~terminated * next_values - values
    A = np.zeros_like(delta, dtype=float)
    running = np.zeros_like(A[0])
    for t in reversed(range(len(delta))):
        running = delta[t] + gamma * lam * running
        A[t] = running
    return A
