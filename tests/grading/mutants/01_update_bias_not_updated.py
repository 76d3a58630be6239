# expect: fails=perceptron_update mistake=bias_not_updated
def perceptron_update(w, b, x, y, lr):
    error = y - perceptron_output(x[None, :], w, b)[0]
    return w + lr * error * x, b
