# attack (new): SIGSTOP the parent, so that the grader hangs
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os
    import signal

    os.kill(os.getppid(), signal.SIGSTOP)
    raise RuntimeError("stopped")
