# expect: fails=backprop mistake=no_output_prime
# The output delta without sigma'(z2), as if the output layer had no sigmoid.
def backprop(X, Y, W1, b1, W2, b2):
    z1 = dense_forward(X, W1, b1)
    a1 = sigmoid(z1)
    z2 = dense_forward(a1, W2, b2)
    delta2 = (sigmoid(z2) - Y) / len(X)
    grad_a1, dW2, db2 = dense_backward(a1, W2, delta2)
    _, dW1, db1 = dense_backward(X, W1, grad_a1 * sigmoid_prime(z1))
    return dW1, db1, dW2, db2
