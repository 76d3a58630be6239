# expect: fails=td_target mistake=invert_ints
# ~terminated: right for bools, -1 and -2 for 0/1 integers.
def td_target(rewards, next_q, terminated, gamma):
    return rewards + gamma * next_q.max(axis=1) * ~terminated
