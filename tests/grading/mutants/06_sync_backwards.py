# expect: fails=sync_target,dqn_updates mistake=backwards
# Copies the target network into the online one.
def sync_target(online, target):
    weights = target.parameters()
    for name, p in online.parameters().items():
        p[...] = weights[name]
