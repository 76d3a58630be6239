# expect: fails=distant_exit_risky mistake=close_risky
# A discount this low makes the +10 worth less than the +1.


def distant_exit_risky():
    return {"living_reward": -2.0, "discount": 0.2, "noise": 0.0}
