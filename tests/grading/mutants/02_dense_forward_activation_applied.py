# expect: fails=dense_forward,backprop mistake=activation_applied
def dense_forward(X, W, b):
    return sigmoid(X @ W + b)
