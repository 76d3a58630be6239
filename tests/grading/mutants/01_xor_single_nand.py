# expect: fails=xor,half_adder mistake=single_nand
def xor(X):
    return nand(X)
