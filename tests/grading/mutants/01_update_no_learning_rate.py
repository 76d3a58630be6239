# expect: fails=perceptron_update mistake=no_learning_rate
def perceptron_update(w, b, x, y, lr):
    error = y - perceptron_output(x[None, :], w, b)[0]
    return w + error * x, b + error
