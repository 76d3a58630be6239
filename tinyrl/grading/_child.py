"""The student's process: load the submission, call the graded functions, send back outputs.

Run by :mod:`tinyrl.grading.sandbox` as ``python -I _child.py JOBDIR RESPONSE_FD``, under
bubblewrap when it can (:mod:`tinyrl.grading.isolation`: then this file, its request and the
allowed part of tinyrl are all the child sees); it imports nothing of tinyrl (so no
reference is loaded unless the student imports it, and under bubblewrap none exists). In
order:

1. read ``JOBDIR/request.json`` (the source, the calls, the limits) while files may be read;
   if ``import tinyrl`` would find another copy than the grader's (or its view), put that
   folder first on ``sys.path`` (``-I`` ignores ``PYTHONPATH`` and the current directory);
2. set the memory, CPU-time, file-size (and, sandboxed, process) limits, hard;
3. move into the working directory, disarm the C functions that start or signal processes
   without an audit event, and add an audit hook that refuses files outside the working
   directory (reads also from Python's own directories), folder descriptors, ``chdir``, new
   processes, signals, other processes' limits, sockets, ``ctypes`` library loading and
   tracing hooks other than the grader's: the second wall under bubblewrap, the only one
   without it;
4. run the submission as a module; then for each call, report ``start``, run it with a
   profiler that notes any frame from tinyrl's reference modules, report the output.

Messages are JSON lines on RESPONSE_FD; arrays travel as base64 ``.npy`` which the grader
reads with ``allow_pickle=False``, so nothing the student sends can run code in the grader.
Without bubblewrap this is best effort isolation, not a boundary against native code.
"""

import base64
import io
import json
import os
import sys
import traceback

import numpy as np

SUBMISSION = "<submission>"
MAX_OUTPUT = 32 * 2**20  # bytes of arrays one call may return


# -- codec, shared with the grader (which imports this module for it) ----------------------
def encode(obj, _depth=0):
    """A JSON-able form of ``obj``: arrays as base64 .npy, tuples and dicts tagged."""
    if _depth > 20:
        raise TypeError("nested more than 20 levels deep")
    if isinstance(obj, np.ndarray):
        if obj.dtype.hasobject:
            raise TypeError(f"an array of Python objects (dtype {obj.dtype}), not numbers")
        buffer = io.BytesIO()
        np.save(buffer, obj, allow_pickle=False)
        return {"__array__": base64.b64encode(buffer.getvalue()).decode("ascii")}
    if isinstance(obj, np.generic):
        return encode(obj.item() if obj.dtype.kind in "biuf" else np.asarray(obj), _depth + 1)
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    if isinstance(obj, (list, tuple)):
        items = [encode(x, _depth + 1) for x in obj]
        return {"__tuple__": items} if isinstance(obj, tuple) else items
    if isinstance(obj, dict) and all(isinstance(k, str) for k in obj):
        return {"__dict__": {k: encode(v, _depth + 1) for k, v in obj.items()}}
    raise TypeError(
        f"a {type(obj).__name__}; the grader accepts arrays, numbers, "
        f"tuples, lists and dicts of those"
    )


def _nbytes(obj, _depth=0):
    """Bytes of array data in an output, before it is encoded."""
    if isinstance(obj, np.ndarray):
        return obj.nbytes
    if isinstance(obj, (list, tuple)) and _depth < 20:
        return sum(_nbytes(x, _depth + 1) for x in obj)
    if isinstance(obj, dict) and _depth < 20:
        return sum(_nbytes(x, _depth + 1) for x in obj.values())
    return 0


def decode(obj):
    """Inverse of :func:`encode`; never unpickles."""
    if isinstance(obj, list):
        return [decode(x) for x in obj]
    if isinstance(obj, dict):
        if set(obj) == {"__array__"}:
            data = base64.b64decode(obj["__array__"], validate=True)
            return np.load(io.BytesIO(data), allow_pickle=False)
        if set(obj) == {"__tuple__"}:
            return tuple(decode(x) for x in obj["__tuple__"])
        if set(obj) == {"__dict__"}:
            return {str(k): decode(v) for k, v in obj["__dict__"].items()}
        raise ValueError(f"unknown tagged value with keys {sorted(obj)[:5]}")
    if obj is None or isinstance(obj, (bool, int, float, str)):
        return obj
    raise ValueError(f"unexpected JSON value of type {type(obj).__name__}")


# -- the sandbox -------------------------------------------------------------------------
_REFUSED = {
    "os.system",
    "os.exec",
    "os.posix_spawn",
    "os.spawn",
    "os.fork",
    "os.forkpty",
    "subprocess.Popen",
    "pty.spawn",
    "os.kill",
    "os.killpg",
    "signal.pthread_kill",
    "socket.__new__",
    "socket.connect",
    "socket.bind",
    "sys.settrace",
    "sys.setprofile",
    "ctypes.dlopen",
    "ctypes.dlsym",
    "ctypes.dlsym/handle",
    "os.chdir",
    "os.fchdir",
}  # dlopen, dlsym: no libc kill() or system(); chdir: relative paths stay what the hook saw
# C functions that start processes or signal others with no audit event of their own: the
# child replaces them before the hook goes in, and the hook refuses re-importing their
# modules (which would bring the originals back).
_DISARMED = {
    "_posixsubprocess": ("fork_exec",),
    "signal": ("pidfd_send_signal",),
    "_signal": ("pidfd_send_signal",),
    "os": ("pidfd_open",),
    "posix": ("pidfd_open",),
}
_PATH_EVENTS = {
    "os.remove",
    "os.rename",
    "os.rmdir",
    "os.mkdir",
    "os.symlink",
    "os.link",
    "os.chmod",
    "os.chown",
    "os.truncate",
    "os.utime",
    "shutil.rmtree",
    "shutil.copyfile",
    "shutil.copymode",
    "shutil.copystat",
    "shutil.move",
}
_LIST_EVENTS = {"os.listdir", "os.scandir", "glob.glob"}
_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_APPEND | os.O_TRUNC


def _inside(path, roots):
    if isinstance(path, int):
        return True  # an already open file descriptor
    if isinstance(path, bytes):
        path = os.fsdecode(path)
    real = os.path.realpath(os.fspath(path))
    return any(real == r or real.startswith(r + os.sep) for r in roots)


def install_audit_hook(workdir, readable):
    """Refuse, from now on, what a submission has no business doing (PermissionError)."""
    writable = (os.path.realpath(workdir), "/dev/null")
    readable = tuple(os.path.realpath(p) for p in readable) + writable

    def hook(event, args):
        if event in _REFUSED or event.startswith("os.exec") or event.startswith("os.spawn"):
            raise PermissionError(f"the grader does not allow {event} in a submission")
        if event == "import" and args and str(args[0]) in _DISARMED:
            raise PermissionError(f"the grader does not allow re-importing {args[0]}")
        if event == "resource.prlimit" and args and args[0] not in (0, os.getpid()):
            raise PermissionError("the grader does not allow changing another process's limits")
        if event == "open" and args and args[0] is not None:
            path, mode, flags = (list(args) + [None, None])[:3]
            if isinstance(path, (str, bytes, os.PathLike)) and os.path.isdir(path):
                raise PermissionError(  # a directory fd would resolve paths the hook never saw
                    f"the grader does not allow a submission to open the folder {path!r}"
                )
            write = any(c in (mode or "") for c in "wax+") or bool((flags or 0) & _WRITE_FLAGS)
            if not _inside(path, writable if write else readable):
                what = "write" if write else "read"
                raise PermissionError(
                    f"the grader does not allow a submission to {what} "
                    f"{path!r}: use files in its working directory only"
                )
        elif event in _PATH_EVENTS or event in _LIST_EVENTS:
            roots = readable if event in _LIST_EVENTS else writable
            for path in args:
                if isinstance(path, (str, bytes, os.PathLike)) and not _inside(path, roots):
                    raise PermissionError(f"the grader does not allow {event} on {path!r}")

    sys.addaudithook(hook)


def disarm():
    """Replace the C functions of ``_DISARMED`` by ones that raise ``PermissionError``."""
    import importlib

    def refused(*args, **kwargs):
        raise PermissionError("the grader does not allow starting or signalling processes")

    for name, functions in _DISARMED.items():
        module = importlib.import_module(name)
        for function in functions:
            if hasattr(module, function):
                setattr(module, function, refused)


def set_limits(limits):
    """Lower each limit, soft and hard (so it stays); skip those the OS does not support."""
    import resource

    for name, value in limits.items():
        try:
            resource.setrlimit(getattr(resource, name), (value, value))
        except (AttributeError, ValueError, OSError):  # e.g. RLIMIT_AS on some macOS
            pass


class Watch:
    """A profiler for the graded call: notes calls into tinyrl's reference modules
    (``seen``) and which of the submission's own functions ran (``used``)."""

    def __init__(self, roots):
        self.roots = tuple(os.path.realpath(r) for r in roots)
        self.active = False
        self.seen, self.used = [], set()
        self._cache = {}

    def start(self):
        self.seen, self.used, self.active = [], set(), True

    def __call__(self, frame, event, arg):
        if not self.active or event != "call":
            return
        filename = frame.f_code.co_filename
        if filename == SUBMISSION:
            if len(self.used) < 50:
                self.used.add(frame.f_code.co_name)
            return
        hit = self._cache.get(filename)
        if hit is None:
            # This file lies under tinyrl/ too: its own frames (report, the driver loop) are
            # the grader's, not a reference call, even when `references` is all of tinyrl.
            hit = self._cache[filename] = (
                bool(self.roots) and filename != __file__ and _inside(filename, self.roots)
            )
        if hit and len(self.seen) < 5:
            self.seen.append(f"{os.path.basename(filename)}:{frame.f_code.co_name}")

    def report(self):
        """What the grader wants to know about the call that just ended."""
        self.active = False
        return {"flagged": self.seen, "used": sorted(self.used)}


def _error_info(exc, outermost=False):
    """Type, message and the submission's line where the exception was raised (``lineno``).

    ``outermost``: ``lineno`` is the line of the outermost frame of the submission, which in
    a graded call is the graded function's (``xor``, not the ``nand`` it called), and
    ``inner_lineno``/``inner_name`` say where inside the submission it was raised.
    """
    line = getattr(exc, "lineno", None) if isinstance(exc, SyntaxError) else None
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if f.filename == SUBMISSION]
    inner = None
    if frames:
        line = frames[0].lineno if outermost else frames[-1].lineno
        if outermost and frames[0].name != frames[-1].name:
            inner = frames[-1]
    if isinstance(exc, SyntaxError) and exc.filename != SUBMISSION:
        line = None
    message = str(exc) if not isinstance(exc, SyntaxError) else exc.msg
    info = {"type": type(exc).__name__, "message": message[:500], "lineno": line}
    if inner is not None:
        info.update(inner_lineno=inner.lineno, inner_name=str(inner.name)[:100])
    return info


def _args_after(args):
    """The call's arguments as they are after it, encoded (None: no longer encodable)."""
    try:
        if _nbytes(args) > MAX_OUTPUT:
            return None
        return encode(args)
    except (TypeError, ValueError, RecursionError):
        return None


def _restore(saved):
    for mod, names in saved.items():
        current = vars(mod)
        for extra in set(current) - set(names):
            # a submodule NumPy imported lazily during the call (np.median imports np.ma)
            # stays: deleting it while it is in sys.modules makes numpy's __getattr__ recurse
            if type(current[extra]) is not type(sys):
                del current[extra]
        current.update(names)


def _use_tinyrl_from(home):
    """Make ``import tinyrl`` find the grader's own copy in ``home``. Only when it would find
    another: ``home`` is usually site-packages, which must not go before the standard library."""
    import importlib.util

    spec = importlib.util.find_spec("tinyrl")  # finds; runs none of tinyrl's code
    found = spec and spec.origin and os.path.dirname(os.path.dirname(spec.origin))
    if not found or os.path.realpath(found) != os.path.realpath(home):
        sys.path.insert(0, home)


def main(jobdir, fd):
    out = os.fdopen(fd, "w", buffering=1)

    def send(**message):
        out.write(json.dumps(message) + "\n")

    with open(os.path.join(jobdir, "request.json")) as f:
        request = json.load(f)
    _use_tinyrl_from(request["tinyrl_home"])  # before the drivers, which may import it
    calls = [dict(c, args=decode(c["args"])) for c in request["calls"]]
    drivers = {}
    for c in calls:
        if c["driver"] and c["driver"] not in drivers:
            namespace = {"np": np}
            exec(compile(c["driver"], "<driver>", "exec"), namespace)
            drivers[c["driver"]] = namespace[c["driver_name"]]
    watch = Watch(request["references"])

    set_limits(request["limits"])
    os.chdir(request["workdir"])
    sys.path[:0] = [request["workdir"]]
    import subprocess  # noqa: F401  (loaded now, so that its import raises no event later)

    sys.setprofile(watch.__call__)  # bound now: patching Watch changes nothing
    if request.get("audit_hook", True):
        disarm()
        install_audit_hook(request["workdir"], request["readable"])

    module = {"__name__": "submission", "__file__": os.path.join(request["workdir"], "sub.py")}
    try:
        exec(compile(request["source"], SUBMISSION, "exec"), module)
    except BaseException as exc:  # SystemExit too: report, do not die
        send(event="import_error", **_error_info(exc))
        return
    send(event="imported")
    for c in calls:
        send(event="start", k=c["k"])
        f = module.get(c["function"])
        if f is None:
            send(
                event="result",
                k=c["k"],
                ok=False,
                type="Missing",
                lineno=None,
                message=f"your code defines no {c['function']!r}",
            )
            continue
        saved = {m: dict(vars(m)) for m in (np, np.linalg, np.random)}
        watch.start()
        try:
            driver = drivers.get(c["driver"])
            output = driver(f, *c["args"]) if driver else f(*c["args"])
        except BaseException as exc:
            seen = watch.report()
            _restore(saved)
            send(event="result", k=c["k"], ok=False, **seen, **_error_info(exc, True))
            continue
        seen = watch.report()
        _restore(saved)  # a patch of numpy lasts one call only
        try:
            if _nbytes(output) > MAX_OUTPUT:
                raise ValueError(f"more than {MAX_OUTPUT >> 20} MB of arrays")
            payload = encode(output)
        except (TypeError, ValueError) as exc:
            send(
                event="result",
                k=c["k"],
                ok=False,
                type="BadOutput",
                lineno=None,
                message=f"{c['function']} returned {exc}",
                **seen,
            )
            continue
        after = _args_after(c["args"])
        send(event="result", k=c["k"], ok=True, output=payload, args_after=after, **seen)


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]))
    sys.stdout.flush()
    os._exit(0)  # skip atexit hooks the student added
