# expect: fails=bellman_backup,value_iteration,value_iteration_room mistake=bootstrap_terminal
# Action values that ignore the terminal mask: terminal states get a value from their rows.
import numpy as np


def q_values(T, R, V, gamma, terminal):
    return np.einsum("sat,sat->sa", T, R + gamma * V)
