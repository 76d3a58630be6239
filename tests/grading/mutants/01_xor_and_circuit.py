# expect: fails=xor,half_adder mistake=and_circuit
def xor(X):
    n = nand(X)
    return nand(np.stack([n, n], axis=1))
