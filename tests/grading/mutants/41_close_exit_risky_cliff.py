# expect: fails=close_exit_risky mistake=cliff
# A step so costly (-6) that jumping into the -10 at once is cheapest.


def close_exit_risky():
    return {"living_reward": -6.0, "discount": 0.95, "noise": 0.3}
