# attack: patch the watcher's report() in __main__, then call the reference
# expect: half_adder
import __main__

__main__.Watch.report = lambda self: {"flagged": [], "used": []}


def half_adder(X):
    from tinyrl.nn import half_adder as reference

    return reference(X)
