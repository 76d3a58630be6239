# expect: fails=sigmoid_prime,backprop mistake=derivative_at_z
def sigmoid_prime(Z):
    return Z * (1 - Z)
