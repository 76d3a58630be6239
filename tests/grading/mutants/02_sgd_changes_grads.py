# expect: fails=sgd_step mistake=mutates_input
# Right parameters, but the gradients are scaled in place on the way.
def sgd_step(params, grads, lr):
    for name, p in params.items():
        g = grads[name]
        g *= lr
        p -= g
