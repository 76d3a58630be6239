# expect: fails=nand,xor,half_adder mistake=and_gate
def nand(X):
    return perceptron_output(X, np.array([2.0, 2.0]), -3.0)
