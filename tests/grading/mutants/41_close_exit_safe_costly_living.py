# expect: fails=close_exit_safe mistake=close_risky
# Costly living with a short horizon: the +1 by the cliff, the short way.


def close_exit_safe():
    return {"living_reward": -4.0, "discount": 0.8, "noise": 0.3}
