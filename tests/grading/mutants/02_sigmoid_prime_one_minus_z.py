# expect: fails=sigmoid_prime,backprop mistake=one_minus_z
# sigma(z) (1 - z): the second factor taken at z instead of at sigma(z).
def sigmoid_prime(Z):
    return sigmoid(Z) * (1.0 - Z)
