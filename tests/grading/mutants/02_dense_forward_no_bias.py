# expect: fails=dense_forward,backprop mistake=no_bias
def dense_forward(X, W, b):
    return X @ W
