# expect: fails=backprop mistake=mean_twice
# The 1/n of the mean applied in delta2 and again in every gradient.
def backprop(X, Y, W1, b1, W2, b2):
    n = len(X)
    z1 = dense_forward(X, W1, b1)
    a1 = sigmoid(z1)
    z2 = dense_forward(a1, W2, b2)
    delta2 = (sigmoid(z2) - Y) / n * sigmoid_prime(z2)
    grad_a1, dW2, db2 = dense_backward(a1, W2, delta2)
    _, dW1, db1 = dense_backward(X, W1, grad_a1 * sigmoid_prime(z1))
    return dW1 / n, db1 / n, dW2 / n, db2 / n
