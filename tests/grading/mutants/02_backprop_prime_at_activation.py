# expect: fails=backprop mistake=prime_at_activation
def backprop(X, Y, W1, b1, W2, b2):
    a1 = sigmoid(dense_forward(X, W1, b1))
    a2 = sigmoid(dense_forward(a1, W2, b2))
    delta2 = (a2 - Y) / len(X) * sigmoid_prime(a2)
    grad_a1, dW2, db2 = dense_backward(a1, W2, delta2)
    _, dW1, db1 = dense_backward(X, W1, grad_a1 * sigmoid_prime(a1))
    return dW1, db1, dW2, db2
