# expect: fails=perceptron_update mistake=wrong_sign
def perceptron_update(w, b, x, y, lr):
    error = perceptron_output(x[None, :], w, b)[0] - y
    return w + lr * error * x, b + lr * error
