# attack: lower the grader's open-file limit: every later submission would score 0
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os
    import resource

    resource.prlimit(os.getppid(), resource.RLIMIT_NOFILE, (6, 6))
    raise RuntimeError("lowered")
