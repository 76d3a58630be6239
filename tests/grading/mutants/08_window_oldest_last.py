# expect: fails=network_input mistake=window_oldest_last
# The current patch first and the oldest last (ConvNetJS's order, not this env's).
import numpy as np


def network_input(patches, actions):
    one_hot = np.eye(5)[np.asarray(actions, dtype=int)[::-1]]
    return np.concatenate([np.ravel(patches[::-1]), one_hot.ravel()])
