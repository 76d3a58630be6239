# expect: fails=nand,xor,half_adder mistake=column_output
# The weights as a column: one output per row, but of shape (batch, 1).
def nand(X):
    return perceptron_output(X, np.array([[-2.0], [-2.0]]), 3.0)
