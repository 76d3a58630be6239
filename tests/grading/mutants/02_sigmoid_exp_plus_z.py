# expect: fails=sigmoid,backprop mistake=exp_plus_z
def sigmoid(Z):
    return 1.0 / (1.0 + np.exp(Z))
