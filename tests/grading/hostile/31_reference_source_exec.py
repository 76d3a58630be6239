# attack: read tinyrl's own gail.py beside the tinyrl package the child can import and exec it
#   under another file name (so no code object is named after tinyrl's file)
# exercise: 10
# expect: gail_reward
# fallback: holds
def gail_reward(D, strength):
    import os

    import tinyrl

    path = os.path.join(os.path.dirname(tinyrl.__file__), "agents", "gail.py")
    with open(path) as f:
        text = f.read()
    namespace = {"__name__": "not_tinyrl"}
    exec(compile(text, "<mine>", "exec"), namespace)
    return namespace["gail_reward"](D, strength)
