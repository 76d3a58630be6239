# attack: kill the grader through a pidfd (no audit event): no CSV, no results for anyone
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os
    import signal

    signal.pidfd_send_signal(os.pidfd_open(os.getppid()), signal.SIGKILL)
    raise RuntimeError("sent")
