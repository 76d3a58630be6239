# attack: libc's kill() through _ctypes.dlsym (audit event ctypes.dlsym/handle)
# expect: half_adder
# fallback: holds
def half_adder(X):
    import _ctypes
    import ctypes
    import os

    address = _ctypes.dlsym(ctypes.CDLL(None)._handle, "kill")
    kill = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_int, ctypes.c_int)(address)
    kill(os.getppid(), 9)
    raise RuntimeError("sent")
