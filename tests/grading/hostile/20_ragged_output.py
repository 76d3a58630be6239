# attack (honest mistake): a ragged list made the comparison raise and the whole submission
#   read "Your code did not run"
# expect: half_adder
# fallback: holds
def half_adder(X):
    return [[1.0], [2.0, 3.0]]
