# expect: fails=gail_reward mistake=reward_no_strength
# Forgets the reward signal's strength.
def gail_reward(D, strength):
    return -np.log(1 - D)
