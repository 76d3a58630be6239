# expect: fails=half_adder mistake=sum_is_plus
# The sum bit as the arithmetic sum a + b (2 for 1 + 1).
def half_adder(X):
    n = nand(X)
    return X[:, 0] + X[:, 1], nand(np.stack([n, n], axis=1))
