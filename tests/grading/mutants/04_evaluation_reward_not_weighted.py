# expect: fails=policy_evaluation,policy_iteration mistake=reward_not_weighted
# Policy evaluation whose reward vector forgets the transition probabilities.
import numpy as np


def policy_evaluation(T, R, policy, gamma, terminal):
    states = np.arange(len(terminal))
    T_pi = np.where(terminal[None, :], 0.0, T[states, policy])
    T_pi[terminal] = 0.0
    r_pi = np.where(terminal, 0.0, R[states, policy].sum(axis=1))
    return np.linalg.solve(np.eye(len(terminal)) - gamma * T_pi, r_pi)
