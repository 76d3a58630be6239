# expect: fails=half_adder mistake=carry_is_nand
def half_adder(X):
    return xor(X), nand(X)
