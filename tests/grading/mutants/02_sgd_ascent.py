# expect: fails=sgd_step mistake=ascent
def sgd_step(params, grads, lr):
    for name, p in params.items():
        p += lr * grads[name]
