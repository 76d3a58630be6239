# expect: fails=policy_iteration mistake=one_improvement
# The return is indented into the loop: policy iteration stops after one improvement.
import numpy as np


def policy_iteration(T, R, gamma, terminal, max_iterations=1000):
    policy = np.zeros(len(terminal), dtype=int)
    for _ in range(max_iterations):
        V = policy_evaluation(T, R, policy, gamma, terminal)
        Q = q_values(T, R, V, gamma, terminal)
        keep = Q[np.arange(len(policy)), policy] >= Q.max(axis=1) - 1e-12
        improved = np.where(keep, policy, Q.argmax(axis=1))
        if np.array_equal(improved, policy):
            break
        policy = improved
        return V, policy
    return V, policy
