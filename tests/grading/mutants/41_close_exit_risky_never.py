# expect: fails=close_exit_risky mistake=never
# Noise 0.3 and a tiny discount: every exit looks out of reach, the agent stays.


def close_exit_risky():
    return {"living_reward": -0.5, "discount": 0.25, "noise": 0.3}
