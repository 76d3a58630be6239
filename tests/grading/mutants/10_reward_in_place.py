# expect: fails=gail_reward mistake=mutates_input
# Right values, computed in the caller's array D (the rollout's discriminator outputs).
def gail_reward(D, strength):
    np.negative(D, out=D)
    np.log1p(D, out=D)
    D *= -strength
    return D
