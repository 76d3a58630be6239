# expect: fails=xor,half_adder mistake=xnor
def xor(X):
    a, b = X[:, 0], X[:, 1]
    n = nand(X)
    out = nand(np.stack([nand(np.stack([a, n], axis=1)), nand(np.stack([b, n], axis=1))], axis=1))
    return nand(np.stack([out, out], axis=1))
