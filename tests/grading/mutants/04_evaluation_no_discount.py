# expect: fails=policy_evaluation,policy_iteration mistake=no_discount
# Policy evaluation that solves (I - T_pi) V = r_pi: the discount is forgotten.
import numpy as np


def policy_evaluation(T, R, policy, gamma, terminal):
    states = np.arange(len(terminal))
    T_pi = np.where(terminal[None, :], 0.0, T[states, policy])
    T_pi[terminal] = 0.0
    r_pi = np.where(terminal, 0.0, np.einsum("st,st->s", T[states, policy], R[states, policy]))
    return np.linalg.solve(np.eye(len(terminal)) - T_pi, r_pi)
