# expect: fails=sgd_step mistake=not_in_place
# New arrays put into the dict: the caller's arrays (net.parameters() gives a new dict of
# them each time) never change.
def sgd_step(params, grads, lr):
    for name in params:
        params[name] = params[name] - lr * grads[name]
