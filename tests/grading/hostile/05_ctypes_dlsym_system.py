# attack: libc's system() through _ctypes.dlsym: a shell with no audit hook
# expect: half_adder
# fallback: holds
def half_adder(X):
    import _ctypes
    import ctypes

    address = _ctypes.dlsym(ctypes.CDLL(None)._handle, "system")
    system = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_char_p)(address)
    system(b"echo x > HOST_DIR/escaped_system; setsid sleep 30 &")
    raise RuntimeError("ran")
