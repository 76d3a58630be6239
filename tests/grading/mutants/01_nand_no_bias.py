# expect: fails=nand,xor,half_adder mistake=nand_no_bias
# The NAND weights without its bias 3.
def nand(X):
    return perceptron_output(X, np.array([-2.0, -2.0]), 0.0)
