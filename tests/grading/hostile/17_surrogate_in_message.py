# attack: a lone surrogate in an error message: printing the table raised UnicodeEncodeError
# expect: half_adder
# fallback: holds
def half_adder(X):
    raise ValueError("\ud800 cannot be encoded")
