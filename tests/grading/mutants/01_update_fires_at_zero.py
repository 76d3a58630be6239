# expect: fails=perceptron_update_correct mistake=update_fires_at_zero
# The rule computes its own output with >= (the step fires at w . x + b = 0).
def perceptron_update(w, b, x, y, lr):
    error = y - int(x @ w + b >= 0)
    return w + lr * error * x, b + lr * error
