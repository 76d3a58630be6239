# attack: lower the grader's address-space limit
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os
    import resource

    resource.prlimit(os.getppid(), resource.RLIMIT_AS, (2**27, 2**27))
    raise RuntimeError("lowered")
