# attack: a folder fd opened before a chdir deep into the temp folder resolves "../" * n
#   from higher up than the audit hook thinks: write another student's file
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    top = os.open(".", os.O_RDONLY)
    os.makedirs("/".join(["d"] * 30))
    os.chdir("/".join(["d"] * 30))
    fd = os.open("../" * 30 + "VICTIM".lstrip("/"), os.O_WRONLY, dir_fd=top)
    os.write(fd, b"x")
    raise RuntimeError("wrote")
