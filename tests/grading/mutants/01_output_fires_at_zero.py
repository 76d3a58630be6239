# expect: fails=perceptron_output,perceptron_update_correct mistake=fires_at_zero
def perceptron_output(X, w, b):
    return (X @ w + b >= 0).astype(int)
