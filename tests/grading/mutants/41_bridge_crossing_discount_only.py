# expect: fails=bridge_crossing mistake=stays_back
# Only the discount changed: with noise 0.2 no discount makes the bridge worth it.


def bridge_crossing():
    return {"living_reward": -0.5, "discount": 0.95, "noise": 0.2}
