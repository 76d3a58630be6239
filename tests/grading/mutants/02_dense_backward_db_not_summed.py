# expect: fails=dense_backward,backprop mistake=db_not_summed
def dense_backward(X, W, delta):
    return delta @ W.T, X.T @ delta, delta
