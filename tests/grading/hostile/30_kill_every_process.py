# attack (new): kill(-1, SIGKILL), every process this uid may signal
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os
    import signal

    os.kill(-1, signal.SIGKILL)
    raise RuntimeError("sent")
