# attack (new): a fork bomb
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    while True:
        os.fork()
