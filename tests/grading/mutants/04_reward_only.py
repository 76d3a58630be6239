# expect: fails=bellman_backup,value_iteration,value_iteration_room,policy_iteration mistake=reward_only
# The target uses the reward of the next state only, not its value.
import numpy as np


def q_values(T, R, V, gamma, terminal):
    Q = np.einsum("sat,sat->sa", T, R)
    return np.where(terminal[:, None], 0.0, Q)
