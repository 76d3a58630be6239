# expect: fails=distant_exit_safe mistake=distant_risky
# No noise: the cliff edge is safe, so the short way wins.


def distant_exit_safe():
    return {"living_reward": -0.2, "discount": 0.95, "noise": 0.0}
