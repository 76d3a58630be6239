# expect: fails=perceptron_update,perceptron_update_correct mistake=update_output_without_bias
# The rule's output leaves out the bias: o = step(w . x).
def perceptron_update(w, b, x, y, lr):
    error = y - int(x @ w > 0)
    return w + lr * error * x, b + lr * error
