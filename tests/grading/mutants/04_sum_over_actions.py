# expect: fails=bellman_backup,value_iteration,value_iteration_room mistake=sum_over_actions
# The backup adds the actions' values up instead of taking the best one.
import numpy as np


def bellman_backup(T, R, V, gamma, terminal):
    return q_values(T, R, V, gamma, terminal).sum(axis=1)
