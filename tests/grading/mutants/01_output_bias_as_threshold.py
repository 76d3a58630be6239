# expect: fails=perceptron_output,perceptron_update,perceptron_update_correct,nand,xor,half_adder mistake=bias_as_threshold
# "above the threshold", with the bias read as the threshold: w . x > b.
def perceptron_output(X, w, b):
    return (X @ w > b).astype(int)
