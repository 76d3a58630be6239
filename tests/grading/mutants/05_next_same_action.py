# expect: fails=q_learning_update,q_learning mistake=next_same_action
# Bootstraps from Q(s', a) of the action just taken instead of the best one in s'.
def q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    target = reward if terminated else reward + gamma * Q[next_state, action]
    Q[state, action] += alpha * (target - Q[state, action])
    return Q
