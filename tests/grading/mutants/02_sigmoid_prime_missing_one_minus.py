# expect: fails=sigmoid_prime,backprop mistake=missing_one_minus
def sigmoid_prime(Z):
    return sigmoid(Z)
