# expect: fails=sigmoid,sigmoid_prime,backprop mistake=mutates_input
# Right values, computed in the caller's array Z (which backprop reuses for sigma'(z1)).
def sigmoid(Z):
    np.negative(Z, out=Z)
    np.exp(Z, out=Z)
    Z += 1.0
    return 1.0 / Z
