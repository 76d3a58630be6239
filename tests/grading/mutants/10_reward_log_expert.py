# expect: fails=gail_reward mistake=reward_log_expert
# The other common form, log D of the expert probability (<= 0: pays the car to crash early).
def gail_reward(D, strength):
    with np.errstate(divide="ignore"):
        return strength * np.log(np.maximum(D, 1e-300))
