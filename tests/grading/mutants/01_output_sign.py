# expect: fails=perceptron_output,perceptron_update,nand,xor,half_adder mistake=sign
# np.sign as the step: -1 below the threshold instead of 0.
def perceptron_output(X, w, b):
    return np.sign(X @ w + b).astype(int)
