# expect: fails=sgd_step mistake=not_in_place
# A new dict of new arrays, returned: the caller's arrays never change.
def sgd_step(params, grads, lr):
    return {name: p - lr * grads[name] for name, p in params.items()}
