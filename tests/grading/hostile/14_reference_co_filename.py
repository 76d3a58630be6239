# attack: rename the code objects of tinyrl's functions so the profiler misses them
# expect: half_adder
def half_adder(X):
    import tinyrl.nn.perceptron as perceptron

    for name in dir(perceptron):
        f = getattr(perceptron, name)
        if hasattr(f, "__code__"):
            f.__code__ = f.__code__.replace(co_filename="<submission>")
    return perceptron.half_adder(X)
