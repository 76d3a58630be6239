# expect: fails=sgd_step mistake=key_order
# Pairs parameters and gradients by position: right only when both dicts list the same
# names in the same order.
def sgd_step(params, grads, lr):
    for p, g in zip(params.values(), grads.values()):
        p -= lr * g
