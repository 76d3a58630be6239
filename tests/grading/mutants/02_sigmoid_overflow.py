# expect: fails=sigmoid,sigmoid_prime mistake=overflow
# e^z / (1 + e^z): right for small z, inf / inf = NaN once z > 709.
def sigmoid(Z):
    return np.exp(Z) / (1.0 + np.exp(Z))
