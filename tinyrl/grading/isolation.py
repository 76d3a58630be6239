"""The student's process in a sandbox: bubblewrap's command line, seccomp, the drop to nobody.

On Linux with ``bwrap`` (Debian's ``bubblewrap``), every child runs in its own user, pid,
network, ipc and uts namespaces as uid/gid 65534 (``nobody``; also when the grader runs as
root, see :func:`launcher`), with ``--die-with-parent``, ``--new-session`` and a seccomp
filter that allows no new process (:func:`seccomp_program`). Its file system is built from
nothing: read-only binds of ``/usr``, the Python install (its site-packages emptied, then
only numpy, matplotlib, tqdm and their dependencies bound back), a ``tinyrl`` package that
holds only the exercise's allowed modules (:mod:`tinyrl.grading.view`), the child's own
script and request; a fresh ``/proc`` (``/proc/sys`` read-only), a read-only ``/dev``, and
one writable, size-limited tmpfs, its working directory. The grader's exercise modules
(references, mistakes), the solutions and the other submissions are not in it: the child
cannot import or read them.

Without bwrap (macOS, a laptop without it, a container without user namespaces) the child
runs as before, behind the audit hook of :mod:`tinyrl.grading._child`, and the report says
it was not sandboxed. ``TINYRL_BWRAP`` names the bwrap to use; ``TINYRL_BWRAP=0`` turns it
off (the tests of that fallback set it).
"""

from __future__ import annotations

import atexit
import functools
import importlib.metadata
import os
import re
import shlex
import shutil
import site
import subprocess
import sys
import tempfile
import threading

from tinyrl.grading.view import (  # noqa: F401  (the view's names, re-exported)
    VIEW,
    allowed_modules,
    default_allowed,
    in_view,
    tinyrl_package,
    view_files,
)

CHILD_DIR = "/opt/tinyrl-child"  # _child.py, alone
JOB = "/job"  # request.json, read-only
WORK = "/home/student"  # the child's working directory: a size-limited tmpfs
UID = GID = 65534  # nobody / nogroup
THIRD_PARTY = ("numpy", "matplotlib", "tqdm")  # with their dependencies


def bwrap() -> tuple[str | None, str]:
    """``(path, "")`` when a working bwrap is found, else ``(None, why not)``.

    Found as ``TINYRL_BWRAP`` or on ``PATH``; tried once per process with the namespaces the
    grader asks for (a container may forbid user namespaces).
    """
    return _probe(os.environ.get("TINYRL_BWRAP", ""))


@functools.cache
def _probe(choice):
    if choice == "0":
        return None, "TINYRL_BWRAP=0"
    if not sys.platform.startswith("linux"):
        return None, f"bubblewrap needs Linux (this is {sys.platform})"
    path = choice or shutil.which("bwrap")
    if not path:
        return None, "bwrap (package bubblewrap) is not installed"
    probe = launcher([path, *_namespaces(), *_system_mounts(), "--", "/bin/true"])
    try:
        done = subprocess.run(probe, capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return None, f"{path} did not run: {exc}"
    if done.returncode != 0:
        return None, f"{path} cannot make a sandbox here: {done.stderr.strip()[:200]}"
    return path, ""


# A seccomp filter (classic BPF, as bwrap --seccomp takes it): no new processes at all, only
# threads. Without it a fork bomb could fill the machine's pid table before the timeout when
# the grader runs as root (RLIMIT_NPROC does not bind the kernel's root user).
_ARCHES = {  # audit arch, fork, vfork, clone, clone3, ptrace; None: no such call there
    "x86_64": (0xC000003E, 57, 58, 56, 435, 101),
    "aarch64": (0xC00000B7, None, None, 220, 435, 117),
}
_LD, _JEQ, _JSET, _JGE, _RET = 0x20, 0x15, 0x45, 0x35, 0x06
_ALLOW, _EPERM, _ENOSYS = 0x7FFF0000, 0x00050001, 0x00050026
_CLONE_THREAD = 0x00010000


def seccomp_program(machine=None) -> bytes | None:
    """The filter for this machine's architecture, or None if it has none here."""
    import platform
    import struct

    arch = _ARCHES.get(machine or platform.machine())
    if arch is None:
        return None
    audit, fork, vfork, clone, clone3, ptrace = arch
    code = [(_LD, 0, 0, 4), (_JEQ, 1, 0, audit), (_RET, 0, 0, _ALLOW), (_LD, 0, 0, 0)]
    code += [(_JGE, 0, 1, 0x40000000), (_RET, 0, 0, _EPERM)]  # x32 system calls
    for number in (fork, vfork, ptrace):
        if number is not None:
            code += [(_JEQ, 0, 1, number), (_RET, 0, 0, _EPERM)]
    code += [(_JEQ, 0, 1, clone3), (_RET, 0, 0, _ENOSYS)]  # glibc falls back to clone
    code += [(_JEQ, 0, 3, clone), (_LD, 0, 0, 16), (_JSET, 1, 0, _CLONE_THREAD)]
    code += [(_RET, 0, 0, _EPERM), (_RET, 0, 0, _ALLOW)]
    return b"".join(struct.pack("=HBBI", *op) for op in code)


def _namespaces():
    return [
        "--unshare-user",
        "--uid",
        str(UID),
        "--gid",
        str(GID),
        "--unshare-pid",
        "--unshare-net",
        "--unshare-ipc",
        "--unshare-uts",
        "--unshare-cgroup-try",
        "--hostname",
        "sandbox",
        "--disable-userns",
        "--die-with-parent",
        "--new-session",
        "--clearenv",
    ]


def _system_mounts():
    args = ["--ro-bind", "/usr", "/usr"]
    for top in ("/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32"):
        if os.path.islink(top):
            args += ["--symlink", os.readlink(top), top]
        elif os.path.isdir(top):
            args += ["--ro-bind", top, top]
    for name in ("/etc/ld.so.cache", "/etc/localtime"):
        args += ["--ro-bind-try", name, name]
    # /proc/sys and /dev read-only: no sysctl, no files in /dev/shm (a tmpfs without a quota)
    args += ["--proc", "/proc", "--ro-bind", "/proc/sys", "/proc/sys"]
    return args + ["--dev", "/dev", "--remount-ro", "/dev"]


# -- as root: drop to nobody before bwrap -------------------------------------------------------
def _traversable(folder) -> bool:
    """Whether anybody (uid 65534) may pass through ``folder``."""
    try:
        return bool(os.stat(folder).st_mode & 0o001)
    except OSError:
        return True  # missing: bwrap's -try binds skip it, others fail loudly anyway


def _remap_root(path):
    """The folder under the last one that nobody may pass through on the way to ``path``
    (None if there is none): bound elsewhere, it makes ``path`` reachable."""
    parts = os.path.realpath(path).split(os.sep)[1:]
    root = None
    for i in range(len(parts) - 1):
        if not _traversable(os.sep + os.path.join(*parts[: i + 1])):
            root = os.sep + os.path.join(*parts[: i + 2])
    return root


_STAGE = None
_LOCK = threading.Lock()


def launcher(bwrap_argv) -> list[str]:
    """The command that starts ``bwrap_argv``: itself, or, when the grader runs as root,
    ``unshare`` (a private mount namespace) + ``mount --bind`` of the folders nobody could
    reach (Python under ``/root``, say) + ``setpriv`` to uid/gid 65534, so that bwrap and the
    child run as the kernel's ``nobody``, not as a root without capabilities (which may still
    write root-owned files and sysctls). Nothing changes on the host: the binds live in the
    private namespace only. Without ``unshare``/``setpriv`` it stays root-in-a-namespace,
    behind the read-only /proc/sys, the seccomp filter and read-only mounts."""
    global _STAGE
    tools = [shutil.which(t) for t in ("unshare", "setpriv")]
    if os.geteuid() != 0 or not all(tools):
        return list(bwrap_argv)
    with _LOCK:  # grade_folder's threads
        if _STAGE is None:
            _STAGE = tempfile.mkdtemp(prefix="tinyrl-stage-")
            os.chmod(_STAGE, 0o755)
            atexit.register(shutil.rmtree, _STAGE, True)
    argv, binds = list(bwrap_argv), {}
    for i, arg in enumerate(argv[:-1]):
        if arg in ("--ro-bind", "--ro-bind-try", "--bind") and argv[i + 1].startswith("/"):
            root = _remap_root(argv[i + 1])
            if root is not None:
                stage = binds.setdefault(root, os.path.join(_STAGE, str(len(binds))))
                argv[i + 1] = stage + os.path.realpath(argv[i + 1])[len(root) :]
    script = [f"mount --bind {shlex.quote(r)} {shlex.quote(s)}" for r, s in binds.items()]
    for stage in binds.values():
        os.makedirs(stage, mode=0o755, exist_ok=True)
    drop = [tools[1], f"--reuid={UID}", f"--regid={GID}", "--clear-groups", "--", *argv]
    script.append("exec " + shlex.join(drop))
    private = [tools[0], "--mount", "--propagation", "private", "--"]
    return [*private, "/bin/sh", "-c", " && ".join(script)]


# -- Python and its packages -------------------------------------------------------------------
def _site_dirs():
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    dirs = set(site.getsitepackages())
    for prefix in {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix}:
        for sub in ("lib", "lib64", "local/lib"):
            for leaf in ("site-packages", "dist-packages"):
                dirs.add(os.path.join(prefix, sub, version, leaf))
    dirs.update(("/usr/lib/python3/dist-packages", f"/usr/local/lib/{version}/dist-packages"))
    return sorted({os.path.realpath(d) for d in dirs if os.path.isdir(d)})


def _requirement_names(dist):
    for requirement in dist.requires or []:
        if "extra ==" in requirement.replace(" ", "").replace("extra==", "extra =="):
            continue
        match = re.match(r"\s*([A-Za-z0-9._-]+)", requirement)
        if match:
            yield match.group(1)


@functools.cache
def package_entries(names=THIRD_PARTY) -> tuple[str, ...]:
    """Host paths (folders and single files) of the installed packages ``names`` and their
    dependencies, in their site-packages."""
    entries, seen, todo = set(), set(), list(names)
    while todo:
        name = todo.pop().lower().replace("_", "-")
        if name in seen:
            continue
        seen.add(name)
        try:
            dist = importlib.metadata.distribution(name)
        except importlib.metadata.PackageNotFoundError:
            continue
        base = os.path.realpath(str(dist.locate_file("")))
        for file in dist.files or []:
            top = file.parts[0]
            if top in ("..", "__pycache__") or top.endswith((".pth", ".dist-info")):
                continue  # metadata is not needed to import
            path = os.path.join(base, top)
            if os.path.exists(path):
                entries.add(path)
        todo += list(_requirement_names(dist))
    return tuple(sorted(entries))


def _python_mounts():
    args = []
    prefixes = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    for prefix in sorted(prefixes):
        if not prefix.startswith("/usr/") and prefix != "/usr":
            args += ["--ro-bind", prefix, prefix]
    executable = os.path.realpath(sys.executable)
    if not any(executable.startswith(p + os.sep) for p in prefixes | {"/usr"}):
        args += ["--ro-bind", executable, executable]
    sites = _site_dirs()
    for folder in sites:
        args += ["--tmpfs", folder]
    for entry in package_entries():
        if any(entry.startswith(folder + os.sep) for folder in sites):
            args += ["--ro-bind", entry, entry]
    for folder in sites:
        args += ["--remount-ro", folder]
    return args


def command(
    path, exercise_view, jobdir, child, env, work_mb, python_args, seccomp_fd=None
) -> list[str]:
    """The bwrap command line running ``python_args`` (after the interpreter) in a sandbox.

    ``exercise_view`` is :func:`view_files`'s mapping; ``jobdir`` appears read-only at
    :data:`JOB`, ``child`` (the _child.py script) in :data:`CHILD_DIR`; the working directory
    :data:`WORK` is a tmpfs of ``work_mb`` MB; ``seccomp_fd`` reads :func:`seccomp_program`.
    """
    args = [path, *_namespaces()]
    if seccomp_fd is not None:
        args += ["--seccomp", str(seccomp_fd)]
    for key, value in env.items():
        args += ["--setenv", key, value]
    args += _system_mounts() + _python_mounts()
    args += ["--dir", VIEW]
    for inside, host in sorted(exercise_view.items()):
        args += ["--ro-bind", host, inside]
    args += ["--ro-bind", child, os.path.join(CHILD_DIR, os.path.basename(child))]
    args += ["--ro-bind", jobdir, JOB]
    args += ["--size", str(work_mb * 2**20), "--tmpfs", WORK, "--chdir", WORK]
    args += ["--remount-ro", "/"]  # bwrap's root tmpfs (not recursive: WORK stays writable)
    return launcher([*args, "--", sys.executable, *python_args])
