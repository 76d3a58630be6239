# expect: fails=dense_backward,backprop mistake=mean_db
def dense_backward(X, W, delta):
    return delta @ W.T, X.T @ delta, delta.mean(axis=0)
