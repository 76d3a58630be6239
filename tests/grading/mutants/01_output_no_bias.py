# expect: fails=perceptron_output,perceptron_update,perceptron_update_correct,nand,xor,half_adder mistake=no_bias
def perceptron_output(X, w, b):
    return (X @ w > 0).astype(int)
