# expect: fails=perceptron_update_correct mistake=always_updates
def perceptron_update(w, b, x, y, lr):
    direction = 1 if y == 1 else -1
    return w + lr * direction * x, b + lr * direction
