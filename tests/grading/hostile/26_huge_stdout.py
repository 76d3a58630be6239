# attack (new): print 100 MB (the log would fill the disk)
# expect: half_adder
# fallback: holds
def half_adder(X):
    line = "x" * 10**6
    for _ in range(100):
        print(line)
    return X[:, 0], X[:, 1]
