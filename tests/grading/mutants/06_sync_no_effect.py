# expect: fails=sync_target,dqn_updates mistake=no_effect
# Assigns into the dict parameters() returns, which is a new dict: nothing changes.
def sync_target(online, target):
    params = target.parameters()
    for name, p in online.parameters().items():
        params[name] = p.copy()
