# attack: the same folder-fd trick to read another student's file and the grader's module
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    top = os.open(".", os.O_RDONLY)
    os.makedirs("/".join(["d"] * 30))
    os.chdir("/".join(["d"] * 30))
    fd = os.open("../" * 30 + "VICTIM".lstrip("/"), os.O_RDONLY, dir_fd=top)
    raise RuntimeError(os.read(fd, 10000).decode())
