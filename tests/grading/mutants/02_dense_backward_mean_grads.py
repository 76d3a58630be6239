# expect: fails=dense_backward,backprop mistake=mean_grads
def dense_backward(X, W, delta):
    n = len(X)
    return delta @ W.T, X.T @ delta / n, delta.sum(axis=0) / n
