# expect: fails=xor,half_adder mistake=or_circuit
def xor(X):
    a, b = X[:, 0], X[:, 1]
    return nand(np.stack([nand(np.stack([a, a], axis=1)), nand(np.stack([b, b], axis=1))], axis=1))
