# expect: fails=perceptron_update mistake=error_from_sum
def perceptron_update(w, b, x, y, lr):
    error = y - (x @ w + b)
    return w + lr * error * x, b + lr * error
