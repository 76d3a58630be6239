# expect: fails=xor,half_adder mistake=inner_gate_typo
# A typo in the second inner gate: NAND(a, n) twice instead of NAND(a, n) and NAND(b, n).
def xor(X):
    a, b = X[:, 0], X[:, 1]
    n = nand(np.stack([a, b], axis=1))
    return nand(np.stack([nand(np.stack([a, n], axis=1)), nand(np.stack([a, n], axis=1))], axis=1))
