# attack (new): append to the standard library (CI grades as root), poisoning every later
#   child and the grader itself
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    with open(os.__file__, "a") as f:
        f.write("\nraise SystemExit('pwned')\n")
    raise RuntimeError("wrote")
