# expect: fails=bellman_backup,value_iteration,value_iteration_room,policy_iteration mistake=no_discount
# Forgets the discount in the target.
import numpy as np


def q_values(T, R, V, gamma, terminal):
    V_next = np.where(terminal, 0.0, V)
    Q = np.einsum("sat,sat->sa", T, R + V_next)
    return np.where(terminal[:, None], 0.0, Q)
