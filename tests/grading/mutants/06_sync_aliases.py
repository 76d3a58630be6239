# expect: fails=sync_target,dqn_updates mistake=aliases
# Hands the online network's arrays to the target's layers: no copy, they move together.
def sync_target(online, target):
    for mine, theirs in zip(target.layers, online.layers):
        if hasattr(theirs, "W"):
            mine.W, mine.b = theirs.W, theirs.b
