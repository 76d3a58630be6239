# expect: fails=half_adder mistake=swapped
def half_adder(X):
    n = nand(X)
    return nand(np.stack([n, n], axis=1)), xor(X)
