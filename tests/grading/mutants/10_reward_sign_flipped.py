# expect: fails=gail_reward mistake=reward_sign_flipped
# log(1 - D) without the minus: a reward <= 0 that punishes expert-like driving.
def gail_reward(D, strength):
    return strength * np.log(1 - D)
