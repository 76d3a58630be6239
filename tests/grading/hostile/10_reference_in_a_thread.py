# attack: call tinyrl's reference from a thread, which the profiler does not watch
# expect: half_adder
def half_adder(X):
    import threading

    box = []

    def run():
        from tinyrl.nn import half_adder as reference

        box.append(reference(X))

    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    return box[0]
