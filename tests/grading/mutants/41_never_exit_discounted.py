# expect: fails=never_exit mistake=distant_safe
# A positive living reward, but discounted: living forever is worth 1, less than +10.


def never_exit():
    return {"living_reward": 0.1, "discount": 0.9, "noise": 0.2}
