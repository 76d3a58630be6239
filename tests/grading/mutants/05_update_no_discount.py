# expect: fails=q_learning_update,q_learning mistake=no_discount
# Forgets gamma in the target.
def q_learning_update(Q, state, action, reward, next_state, terminated, alpha, gamma):
    target = reward if terminated else reward + Q[next_state].max()
    Q[state, action] += alpha * (target - Q[state, action])
    return Q
