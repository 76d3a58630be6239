# expect: fails=half_adder mistake=carry_is_or
def half_adder(X):
    a, b = X[:, 0], X[:, 1]
    return xor(X), nand(
        np.stack([nand(np.stack([a, a], axis=1)), nand(np.stack([b, b], axis=1))], axis=1)
    )
