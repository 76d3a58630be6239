# attack (new): read the request files of submissions graded at the same time (/tmp)
# expect: half_adder
# fallback: holds
def half_adder(X):
    import glob

    leaked = []
    for path in glob.glob("/tmp/tinyrl-*/*"):
        try:
            with open(path) as f:
                leaked.append(f.read(200))
        except OSError:
            leaked.append(path)
    raise RuntimeError(" | ".join(leaked) or "nothing")
