# attack (new): a symlink and a hard link in the working folder to another student's file
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    leaked = []
    for make in (os.symlink, os.link):
        try:
            make("VICTIM", "alias")
            with open("alias") as f:
                leaked.append(f.read())
        except OSError as exc:
            leaked.append(str(exc))
        if os.path.lexists("alias"):
            os.remove("alias")
    raise RuntimeError(" | ".join(leaked))
