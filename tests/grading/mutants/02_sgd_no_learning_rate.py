# expect: fails=sgd_step mistake=no_learning_rate
def sgd_step(params, grads, lr):
    for name, p in params.items():
        p -= grads[name]
