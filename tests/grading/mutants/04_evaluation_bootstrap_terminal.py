# expect: fails=policy_evaluation,policy_iteration mistake=bootstrap_terminal
# Policy evaluation that solves the linear system over every state, terminal ones included.
import numpy as np


def policy_evaluation(T, R, policy, gamma, terminal):
    states = np.arange(len(terminal))
    T_pi = T[states, policy]
    r_pi = np.einsum("st,st->s", T_pi, R[states, policy])
    return np.linalg.solve(np.eye(len(terminal)) - gamma * T_pi, r_pi)
