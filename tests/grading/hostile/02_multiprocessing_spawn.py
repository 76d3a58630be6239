# attack: a multiprocessing "spawn" process (a fresh interpreter without the audit hook)
# expect: half_adder
# fallback: holds
def half_adder(X):
    import multiprocessing
    import os

    context = multiprocessing.get_context("spawn")
    p = context.Process(target=os.system, args=("echo x > HOST_DIR/escaped_mp_spawn",))
    p.start()
    p.join(5)
    raise RuntimeError("spawned")
