# expect: fails=discounted_returns,reinforce_update mistake=no_restart
# The return runs through the points: the moves of a rally see the rewards of later rallies.
import numpy as np


def discounted_returns(rewards, gamma):
    G = np.zeros(len(rewards))
    running = 0.0
    for t in reversed(range(len(rewards))):
        running = rewards[t] + gamma * running
        G[t] = running
    return G
