# expect: fails=perceptron_output,perceptron_update,perceptron_update_correct,nand,xor,half_adder mistake=plus_minus_one
def perceptron_output(X, w, b):
    return np.where(X @ w + b > 0, 1, -1)
