# expect: fails=sigmoid,sigmoid_prime,backprop mistake=tanh
def sigmoid(Z):
    return np.tanh(Z)
