# expect: fails=perceptron_output,perceptron_update,nand,xor,half_adder mistake=no_step
def perceptron_output(X, w, b):
    return X @ w + b
