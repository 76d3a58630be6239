# expect: fails=dense_backward,backprop mistake=dW_transposed
def dense_backward(X, W, delta):
    return delta @ W.T, delta.T @ X, delta.sum(axis=0)
