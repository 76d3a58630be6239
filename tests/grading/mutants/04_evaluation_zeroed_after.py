# expect: fails=policy_evaluation,policy_iteration mistake=bootstrap_terminal
# Solves over every state, then sets the terminal values to 0: too late, the others
# already bootstrapped from them.
import numpy as np


def policy_evaluation(T, R, policy, gamma, terminal):
    states = np.arange(len(terminal))
    T_pi = T[states, policy]
    r_pi = np.einsum("st,st->s", T_pi, R[states, policy])
    V = np.linalg.solve(np.eye(len(terminal)) - gamma * T_pi, r_pi)
    V[terminal] = 0.0
    return V
