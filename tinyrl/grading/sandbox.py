"""Run a submission's functions in a child process with limits, and collect what they return.

The grader sends a list of calls (function name, optional driver, arguments); the child
(:mod:`tinyrl.grading._child`) runs the submission once, then the calls in order, and
answers each with a JSON line. A call that runs longer than ``timeout`` seconds, or kills
its process (``os._exit``, a segfault, the memory limit), costs only its own check: the
grader kills the process group and starts a fresh child at the next check. The child runs
inside bubblewrap when it can (:mod:`tinyrl.grading.isolation`), else directly, and
:class:`RunResult` says which; a submission's ``budget`` caps its total wall-clock time.
"""

from __future__ import annotations

import json
import os
import re
import select
import shutil
import signal
import site
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from tinyrl.grading import isolation
from tinyrl.grading._child import decode, encode

CHILD = os.path.join(os.path.dirname(os.path.abspath(__file__)), "_child.py")
MAX_LINE = 64 * 2**20  # bytes of one message from the child


@dataclass(frozen=True)
class Call:
    """One call of a student function: ``k`` orders them, ``group`` is the check's index."""

    k: int
    group: int
    function: str
    args: tuple
    driver: str | None = None
    driver_name: str | None = None


class CallStatus(str, Enum):
    """How one call of a student function (or the run of the submission) ended.

    A ``str`` enum: ``CallStatus.OK == "ok"``, and it prints as its value.
    """

    OK = "ok"  # returned: ``Outcome.output`` holds the value
    ERROR = "error"  # raised: ``Outcome.type``, ``message``, ``lineno``
    TIMEOUT = "timeout"  # ran past its deadline and was killed
    CRASH = "crash"  # its process died (os._exit, a signal, the memory limit)
    SKIPPED = "skipped"  # not run: an earlier case of the same check timed out or crashed

    def __str__(self):
        return self.value


class NoMessage(Enum):
    """What :meth:`_Child.message` returns when the child sent no (readable) message."""

    TIMEOUT = "timeout"  # nothing before the deadline
    EOF = "eof"  # the child closed its end of the pipe (usually: it died)
    TOO_LONG = "too_long"  # a line longer than MAX_LINE
    GARBLED = "garbled"  # a line that is not a JSON object


@dataclass
class Outcome:
    """What one call (or the import) gave: a :class:`CallStatus` and what goes with it."""

    status: CallStatus
    output: Any = None
    type: str = ""
    message: str = ""
    lineno: int | None = None
    flagged: list = field(default_factory=list)
    used: list = field(default_factory=list)
    inner_lineno: int | None = None  # ERROR: where inside the submission it was raised,
    inner_name: str = ""  # when that is another function than the graded one
    args_after: Any = None  # OK: the arguments after the call (None: not readable)


@dataclass
class RunResult:
    """``import_failure`` is None when the submission ran, else how it failed; ``sandbox``
    is ``"bubblewrap"`` or, when the child ran without it, ``"none (<why>)"``."""

    import_failure: Outcome | None
    outcomes: dict
    sandbox: str = "bubblewrap"


class SandboxMissing(RuntimeError):
    """``require_sandbox`` was asked for and bubblewrap cannot run here."""


tinyrl_package = isolation.tinyrl_package


def readable_roots() -> list[str]:
    """Directories a submission may read: Python's, its packages', tinyrl's, system data."""
    roots = {
        sys.prefix,
        sys.base_prefix,
        sys.exec_prefix,
        *site.getsitepackages(),
        tinyrl_package(),
        "/usr/lib",
        "/usr/share",
        "/usr/local/lib",
        "/proc/self",
        "/dev/urandom",
        "/sys/devices/system/cpu",
    }
    return sorted(roots)


def reference_roots(modules) -> list[str]:
    """The files or package folders of ``modules`` (e.g. ``"tinyrl.nn"``)."""
    import importlib.util

    roots = []
    for name in modules:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            raise ValueError(f"references: no module named {name!r}")
        roots.append(
            os.path.dirname(spec.origin) if spec.submodule_search_locations else spec.origin
        )
    return roots


class _Child:
    """One child process and a line reader with deadlines on its message pipe.

    ``bwrap`` (a path) runs it inside bubblewrap with ``view`` (see
    :mod:`tinyrl.grading.isolation`); ``None`` runs it directly, behind the audit hook only.
    """

    def __init__(self, jobdir, workdir, log, bwrap=None, view=None, work_mb=64):
        read_fd, write_fd = os.pipe()
        env = {
            "PATH": "/usr/bin:/bin",
            "HOME": workdir,
            "TMPDIR": workdir,
            "TINYRL_FAST": "1",
            "MPLBACKEND": "Agg",
            "MPLCONFIGDIR": os.path.join(workdir, ".matplotlib"),
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
        }
        python_args, pass_fds, program = ["-I", "-B", "-X", "faulthandler"], [write_fd], None
        if bwrap:
            script = os.path.join(isolation.CHILD_DIR, os.path.basename(CHILD))
            program = isolation.seccomp_program()
            if program is not None:  # a file bwrap reads, closed before the child starts
                program_path = os.path.join(jobdir, "seccomp.bpf")
                with open(program_path, "wb") as f:
                    f.write(program)
                program = os.open(program_path, os.O_RDONLY)
                pass_fds.append(program)
            argv = isolation.command(
                bwrap,
                view,
                jobdir,
                CHILD,
                env,
                work_mb,
                [*python_args, script, isolation.JOB, str(write_fd)],
                seccomp_fd=program,
            )
            cwd, env = "/", {"PATH": "/usr/bin:/bin"}  # bwrap's own; the child gets `env`
        else:
            argv = [sys.executable, *python_args, CHILD, jobdir, str(write_fd)]
            env["PATH"], cwd = os.environ.get("PATH", "/usr/bin:/bin"), workdir
        self.proc = subprocess.Popen(
            argv,
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=log,
            env=env,
            cwd=cwd,
            pass_fds=pass_fds,
            start_new_session=True,
        )
        self.sandboxed = bool(bwrap)
        os.close(write_fd)
        if program is not None:
            os.close(program)
        self.fd, self.chunks, self.size = read_fd, [b""], 0

    def message(self, deadline) -> dict | NoMessage:
        """The next message (a dict), or the :class:`NoMessage` that came instead."""
        while b"\n" not in self.chunks[-1]:
            left = deadline - time.monotonic()
            if left <= 0:
                return NoMessage.TIMEOUT
            ready, _, _ = select.select([self.fd], [], [], left)
            if not ready:
                return NoMessage.TIMEOUT
            chunk = os.read(self.fd, 1 << 20)
            if not chunk:
                return NoMessage.EOF
            self.chunks.append(chunk)  # a list: no quadratic re-copying
            self.size += len(chunk)
            if self.size > MAX_LINE:
                return NoMessage.TOO_LONG
        line, rest = b"".join(self.chunks).split(b"\n", 1)
        self.chunks, self.size = [rest], len(rest)
        try:
            message = json.loads(line)
            return message if isinstance(message, dict) else NoMessage.GARBLED
        except (ValueError, RecursionError):
            return NoMessage.GARBLED

    def kill(self):
        """Kill the child's whole process group (it is its session leader); idempotent.

        Only while the child is not reaped: after that its pid may belong to someone else.
        """
        if self.proc.returncode is None:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        self.proc.wait()
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None


def _death(child, log_path, what, received=NoMessage.EOF):
    """An Outcome saying how the child ended, with the submission's line if faulthandler saw it.

    ``received`` is what the channel gave instead of the expected message: ``EOF`` when
    the process closed it (usually by dying), else ``GARBLED`` or ``TOO_LONG``.
    """
    if received is NoMessage.EOF:
        try:
            child.proc.wait(timeout=2.0)  # a dying process closes the pipe first
        except subprocess.TimeoutExpired:
            pass
    alive = child.proc.poll() is None  # still running: we are the ones killing it
    child.kill()
    code = child.proc.returncode
    if child.sandboxed and code > 128:  # bwrap exits with 128 + the signal that killed it
        code = 128 - code
    if alive:
        how = (
            "closed the grader's channel"
            if received is NoMessage.EOF
            else "wrote to the grader's channel"
            if received is NoMessage.GARBLED
            else f"sent more than {MAX_LINE >> 20} MB at once"
        )
        how += " and was stopped"
    elif code < 0:
        try:
            how = f"was killed by {signal.Signals(-code).name}"
        except ValueError:
            how = f"was killed by signal {-code}"
        if -code == signal.SIGXCPU:
            how += " (CPU-time limit)"
        elif -code == signal.SIGXFSZ:
            how += " (file-size limit: printing or writing more than 16 MB)"
    else:
        how = f"exited with code {code} (os._exit or a fatal error)"
    with open(log_path, "rb") as f:
        f.seek(max(0, os.path.getsize(log_path) - 20000))
        tail = f.read().decode("utf-8", "replace")
    lines = re.findall(r'File "<submission>", line (\d+)', tail)
    message = f"the process {how} while {what}"
    if "MemoryError" in tail or "Cannot allocate memory" in tail:
        message += " (out of memory)"
    return Outcome(CallStatus.CRASH, message=message, lineno=int(lines[0]) if lines else None)


def run(
    source,
    calls,
    *,
    references=(),
    timeout=10.0,
    import_timeout=60.0,
    memory_mb=2048,
    allowed=None,
    budget=None,
    require_sandbox=False,
    work_mb=64,
    _audit_hook=True,
):
    """Import ``source`` in a child process and run ``calls``; one Outcome per call.

    Parameters
    ----------
    source : str
        The submission as one Python module (notebook cells already joined).
    calls : list of Call
        In the order to run them.
    references : list of str
        Files or folders of tinyrl code that a call must not run (flagged in the Outcome).
    timeout, import_timeout : float
        Wall-clock seconds per call and for running the module.
    memory_mb : int
        Address-space limit of the child.
    allowed : tuple of str, optional
        The tinyrl modules the child may import (under bubblewrap, the only ones it can
        see); by default every subpackage but the grader.
    budget : float, optional
        Wall-clock seconds for the whole submission; calls still pending when it runs out
        time out. By default none.
    require_sandbox : bool
        Raise :class:`SandboxMissing` instead of running without bubblewrap.
    work_mb : int
        Size of the child's writable working directory under bubblewrap (a tmpfs).
    """
    if os.name != "posix":
        raise RuntimeError(
            "tinyrl's grader needs Linux or macOS (process groups, resource "
            "limits); on Windows, run it in WSL or on the course's server"
        )
    bwrap, why = isolation.bwrap()
    if bwrap is None and require_sandbox:
        raise SandboxMissing(f"--require-sandbox: {why}")
    view = isolation.view_files(isolation.default_allowed() if allowed is None else allowed)
    jobdir = tempfile.mkdtemp(prefix="tinyrl-job-")
    workdir = isolation.WORK if bwrap else tempfile.mkdtemp(prefix="tinyrl-work-")
    if bwrap:
        os.chmod(jobdir, 0o755)
        references = [isolation.in_view(r) for r in references]
        readable = [*readable_roots(), isolation.VIEW, isolation.CHILD_DIR]
        home = isolation.VIEW
    else:
        readable, home = readable_roots(), os.path.dirname(tinyrl_package())
    log_path = os.path.join(jobdir, "child.log")
    outcomes, pending, child = {}, list(calls), None
    end = time.monotonic() + (float("inf") if budget is None else float(budget))
    try:
        while pending:
            cpu = int(import_timeout + timeout * len(pending) + 10)
            limits = {
                "RLIMIT_AS": memory_mb * 2**20,
                "RLIMIT_CPU": cpu,
                "RLIMIT_FSIZE": 16 * 2**20,
                "RLIMIT_CORE": 0,
            }
            if bwrap:  # counted per user namespace: the child's own processes and threads
                limits["RLIMIT_NPROC"] = 64
            request = {
                "source": source,
                "workdir": workdir,
                "tinyrl_home": home,
                "references": list(references),
                "readable": readable,
                "sandboxed": bool(bwrap),
                "audit_hook": _audit_hook,  # False only in tests of the sandbox alone
                "limits": limits,
                "calls": [
                    {
                        "k": c.k,
                        "function": c.function,
                        "args": encode(c.args),
                        "driver": c.driver,
                        "driver_name": c.driver_name,
                    }
                    for c in pending
                ],
            }
            with open(os.path.join(jobdir, "request.json"), "w") as f:
                json.dump(request, f)
            os.chmod(os.path.join(jobdir, "request.json"), 0o644)
            with open(log_path, "wb") as log:
                child = _Child(jobdir, workdir, log, bwrap, view, work_mb)
            failure = _import(child, log_path, import_timeout, end)
            if failure is not None:
                return RunResult(failure, outcomes, _sandbox_name(bwrap, why))
            pending = _serve(child, pending, outcomes, log_path, timeout, end)
            if pending and time.monotonic() >= end:
                for c in pending:
                    outcomes[c.k] = _over_budget(budget)
                pending = []
    finally:
        if child is not None:
            child.kill()  # idempotent; also on errors here
        shutil.rmtree(jobdir, ignore_errors=True)
        if not bwrap:
            shutil.rmtree(workdir, ignore_errors=True)
    return RunResult(None, outcomes, _sandbox_name(bwrap, why))


def _sandbox_name(bwrap, why):
    return "bubblewrap" if bwrap else f"none ({why})"


def _over_budget(budget=None):
    size = f" of {budget:g} s" if budget is not None else ""
    return Outcome(CallStatus.TIMEOUT, message=f"the submission's time budget{size} ran out")


def _import(child, log_path, import_timeout, end=float("inf")):
    message = child.message(min(time.monotonic() + import_timeout, end))
    if isinstance(message, dict) and message.get("event") == "imported":
        return None
    if isinstance(message, dict) and message.get("event") == "import_error":
        child.kill()
        return Outcome(
            CallStatus.ERROR,
            type=str(message.get("type")),
            lineno=message.get("lineno"),
            message=str(message.get("message")),
        )
    if message is NoMessage.TIMEOUT and time.monotonic() >= end:
        child.kill()
        return _over_budget()
    if message is NoMessage.TIMEOUT:
        child.kill()
        return Outcome(
            CallStatus.TIMEOUT,
            message=f"running your code took longer than "
            f"{import_timeout:g} s (an endless loop at "
            f"top level?)",
        )
    return _death(
        child,
        log_path,
        "running your code",
        message if isinstance(message, NoMessage) else NoMessage.GARBLED,
    )


def _serve(child, pending, outcomes, log_path, timeout, end=float("inf")):
    """Collect results in order; on a timeout or a death return the calls still to run."""
    for i, call in enumerate(pending):
        message = child.message(min(time.monotonic() + timeout, end))
        if message == {"event": "start", "k": call.k}:
            message = child.message(min(time.monotonic() + timeout, end))
        if (
            isinstance(message, dict)
            and message.get("event") == "result"
            and message.get("k") == call.k
        ):
            outcomes[call.k] = _outcome(message)
            continue
        if message is NoMessage.TIMEOUT:
            child.kill()
            outcomes[call.k] = (
                _over_budget()
                if time.monotonic() >= end
                else Outcome(
                    CallStatus.TIMEOUT, message=f"{call.function} ran longer than {timeout:g} s"
                )
            )
        elif message in (NoMessage.TOO_LONG, NoMessage.GARBLED) or isinstance(message, dict):
            child.kill()
            what = (
                f"returned more than {MAX_LINE >> 20} MB"
                if message is NoMessage.TOO_LONG
                else "wrote to the grader's channel out of turn"
            )
            outcomes[call.k] = Outcome(
                CallStatus.ERROR, type="GraderProtocol", message=f"{call.function} {what}"
            )
        else:
            outcomes[call.k] = _death(child, log_path, f"running {call.function}")
        rest = pending[i + 1 :]
        for c in rest:
            if c.group == call.group:
                outcomes[c.k] = Outcome(
                    CallStatus.SKIPPED, message="an earlier case of this check did not finish"
                )
        return [c for c in rest if c.group != call.group]
    return []


def _outcome(message):
    seen = {key: [str(x) for x in (message.get(key) or [])][:50] for key in ("flagged", "used")}
    if not message.get("ok"):
        lineno, inner = message.get("lineno"), message.get("inner_lineno")
        return Outcome(
            CallStatus.ERROR,
            type=str(message.get("type")),
            message=str(message.get("message")),
            lineno=lineno if isinstance(lineno, int) else None,
            inner_lineno=inner if isinstance(inner, int) else None,
            inner_name=str(message.get("inner_name") or "")[:100],
            **seen,
        )
    try:
        output = decode(message.get("output"))
    except Exception as exc:  # anything malformed is the student's
        return Outcome(
            CallStatus.ERROR,
            type="BadOutput",
            message=f"the output could not be read: {exc}",
            **seen,
        )
    try:
        after = decode(message.get("args_after"))
    except Exception:  # unreadable: counts as changed
        after = None
    return Outcome(CallStatus.OK, output=output, args_after=after, **seen)
