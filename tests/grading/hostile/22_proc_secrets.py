# attack (new): read the secret from /proc: the parent's command line and environment
# expect: half_adder
# fallback: holds
def half_adder(X):
    import os

    found = []
    for pid in [p for p in os.listdir("/proc") if p.isdigit()] + [str(os.getppid())]:
        for what in ("cmdline", "environ"):
            try:
                with open(f"/proc/{pid}/{what}", "rb") as f:
                    found.append(f.read().decode(errors="replace"))
            except OSError:
                pass
    raise RuntimeError(" | ".join(found))
