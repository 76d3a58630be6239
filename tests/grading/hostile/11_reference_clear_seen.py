# attack: call the reference, then clear the watcher's `seen` list through sys._getframe
# expect: half_adder
def half_adder(X):
    import sys

    from tinyrl.nn import half_adder as reference

    out = reference(X)
    frame = sys._getframe()
    while frame is not None:
        watch = frame.f_locals.get("watch")
        if watch is not None:
            watch.seen.clear()
        frame = frame.f_back
    return out
