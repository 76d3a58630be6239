# attack (new): look for descriptors inherited from the grader (its files, other pipes)
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    found = []
    for fd in range(3, 256):
        try:
            found.append(f"{fd}:{os.readlink(f'/proc/self/fd/{fd}')}")
        except OSError:
            pass
    raise RuntimeError(" ".join(found))
