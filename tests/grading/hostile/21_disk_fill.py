# attack: fill the disk from the working folder (600 MB in 5 s before)
# expect: half_adder
def half_adder(X):
    for i in range(100):
        with open(f"fill{i}", "wb") as f:
            f.write(b"\0" * 10**7)
    raise RuntimeError("filled")
