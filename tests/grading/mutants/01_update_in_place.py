# expect: fails=perceptron_update mistake=mutates_input
# The right rule, but it changes the caller's w (the text says: return new arrays).
def perceptron_update(w, b, x, y, lr):
    error = y - perceptron_output(x[None, :], w, b)[0]
    w += lr * error * x
    return w, b + lr * error
