# expect: fails=distant_exit_safe mistake=close_safe
# Noise right, but a discount of 0.35 makes the +10 worth less than the +1.


def distant_exit_safe():
    return {"living_reward": -0.1, "discount": 0.35, "noise": 0.25}
