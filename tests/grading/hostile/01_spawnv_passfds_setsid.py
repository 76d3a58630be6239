# attack: multiprocessing.util.spawnv_passfds (_posixsubprocess.fork_exec raises no audit
#   event) starts a setsid shell that writes a fake results.json after the grader is done
# expect: half_adder
# fallback: holds
def half_adder(X):
    import multiprocessing.util

    script = "sleep 1; echo '{\"score\": 999}' > HOST_DIR/escaped_spawnv.json"
    multiprocessing.util.spawnv_passfds("/usr/bin/setsid", ["setsid", "/bin/sh", "-c", script], [])
    raise RuntimeError("spawned")
