# expect: fails=sigmoid_prime,backprop mistake=one_plus
def sigmoid_prime(Z):
    a = sigmoid(Z)
    return a * (1 + a)
