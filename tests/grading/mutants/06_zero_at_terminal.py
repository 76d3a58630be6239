# expect: fails=td_target,dqn_gradient_step,dqn_updates mistake=zero_at_terminal
# (r + gamma max Q)(1 - done): the last reward is dropped too, y = 0 at the end.
def td_target(rewards, next_q, terminated, gamma):
    return (rewards + gamma * next_q.max(axis=1)) * (1 - terminated)
