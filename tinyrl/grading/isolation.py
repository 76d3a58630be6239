"""What the student's process sees: bubblewrap's command line and the allowed tinyrl modules.

On Linux with ``bwrap`` (Debian's ``bubblewrap``), every child runs in its own user, pid,
network, ipc and uts namespaces as uid/gid 65534 (``nobody``; also when the grader runs as
root), with ``--die-with-parent`` and ``--new-session``. Its file system is built from
nothing: read-only binds of ``/usr``, the Python install (its site-packages emptied, then
only numpy, matplotlib, tqdm and their dependencies bound back), a ``tinyrl`` package that
holds only the exercise's allowed modules (:func:`allowed_modules`), the child's own script
and request; a fresh ``/proc`` and ``/dev``; and one writable, size-limited tmpfs, its
working directory. The grader's exercise modules (references, mistakes), the solutions and
the other submissions are not in it: the child cannot import or read them.

Without bwrap (macOS, a laptop without it, a container without user namespaces) the child
runs as before, behind the audit hook of :mod:`tinyrl.grading._child`, and the report says
it was not sandboxed. ``TINYRL_BWRAP`` names the bwrap to use; ``TINYRL_BWRAP=0`` turns it
off (the tests of that fallback set it).
"""

from __future__ import annotations

import ast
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

VIEW = "/opt/tinyrl-view"  # sys.path entry holding the allowed part of tinyrl
CHILD_DIR = "/opt/tinyrl-child"  # _child.py, alone
JOB = "/job"  # request.json, read-only
WORK = "/home/student"  # the child's working directory: a size-limited tmpfs
UID = GID = 65534  # nobody / nogroup
THIRD_PARTY = ("numpy", "matplotlib", "tqdm")  # with their dependencies
_NEVER = ("tinyrl.grading", "tinyrl.cli", "tinyrl.gym")  # never mounted


def tinyrl_package() -> str:
    """The folder of the grader's own ``tinyrl`` package."""
    import tinyrl

    return os.path.dirname(os.path.abspath(tinyrl.__file__))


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


# -- which tinyrl modules a student may use --------------------------------------------------
def _module_file(name, package_dir):
    """The file of module ``tinyrl.a.b`` under ``package_dir`` (tinyrl/), or None."""
    parts = name.split(".")[1:]
    base = os.path.join(package_dir, *parts)
    for path in (base + ".py", os.path.join(base, "__init__.py")):
        if os.path.isfile(path):
            return path
    return None


def _top_level_imports(path, name):
    """The ``tinyrl`` modules that running the file of module ``name`` imports at once
    (import statements outside functions and classes; relative imports resolved)."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read())
    package = name if path.endswith("__init__.py") else name.rpartition(".")[0]
    found, todo = set(), list(tree.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.If, ast.Try, ast.With)):
            todo += [n for part in ("body", "orelse", "finalbody") for n in getattr(node, part, [])]
            todo += [n for h in getattr(node, "handlers", []) for n in h.body]
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            found.add(base)
            found.update(f"{base}.{a.name}" for a in node.names)
    return {m for m in found if m == "tinyrl" or m.startswith("tinyrl.")}


def import_closure(modules, package_dir=None) -> dict:
    """``{module: file}`` of ``modules`` (whole packages: every module in them) and all the
    tinyrl modules they import when loaded; ``{package: None}`` for a package that is only
    the parent of one of them (its own ``__init__`` would load more: the view gets a
    stand-in that imports only its allowed submodules, see :func:`view_files`)."""
    package_dir = package_dir or tinyrl_package()
    todo, files, parents = ["tinyrl"], {}, set()
    for name in modules:
        path = _module_file(name, package_dir)
        if path is None:
            raise ValueError(f"allowed: no tinyrl module named {name!r}")
        todo.append(name)
        if path.endswith("__init__.py") and name != "tinyrl":
            root = os.path.dirname(path)
            for folder, dirs, names in os.walk(root):
                dirs[:] = [d for d in dirs if d != "__pycache__"]
                for n in names:
                    if n.endswith(".py"):
                        rel = os.path.relpath(os.path.join(folder, n), package_dir)
                        mod = "tinyrl." + rel[:-3].replace(os.sep, ".")
                        todo.append(mod.removesuffix(".__init__"))
    while todo:
        name = todo.pop()
        if name in files:
            continue
        path = _module_file(name, package_dir)
        if path is None:
            continue  # `from tinyrl.nn import MLP`: MLP is a name, not a module
        files[name] = path
        parts = name.split(".")
        parents.update(".".join(parts[:i]) for i in range(1, len(parts)))
        todo += sorted(_top_level_imports(path, name))
    return {**{p: None for p in parents if p not in files}, **files}


def _under(name, prefixes):
    return any(name == p or name.startswith(p + ".") for p in prefixes)


def allowed_modules(exercise) -> tuple[str, ...]:
    """The tinyrl modules mounted for ``exercise``: its ``allowed`` field, or by default
    (``allowed=None``) those of :func:`default_allowed` for its references."""
    if exercise.allowed is not None:
        return tuple(exercise.allowed)
    return default_allowed(exercise.references)


@functools.cache
def default_allowed(references=()) -> tuple[str, ...]:
    """Every subpackage or module of tinyrl whose loading needs neither one of
    ``references`` nor the grader (``tinyrl.grading``, ``tinyrl.cli``, ``tinyrl.gym``)."""
    package_dir = tinyrl_package()
    candidates = sorted(
        f"tinyrl.{n.removesuffix('.py')}"
        for n in os.listdir(package_dir)
        if not n.startswith(("__", "."))
        and (n.endswith(".py") or os.path.isfile(os.path.join(package_dir, n, "__init__.py")))
    )
    keep = []
    for name in candidates:
        if _under(name, _NEVER) or _under(name, references):
            continue
        closure = import_closure([name], package_dir)
        if not any(_under(m, (*_NEVER, *references)) for m in closure):
            keep.append(name)
    return tuple(keep)


@functools.cache
def _stand_in(package, submodules) -> str:
    """A host file to mount as ``package/__init__.py``: imports its allowed submodules."""
    global _STAND_INS
    with _LOCK:
        if _STAND_INS is None:
            _STAND_INS = tempfile.mkdtemp(prefix="tinyrl-view-")
            os.chmod(_STAND_INS, 0o755)
            atexit.register(shutil.rmtree, _STAND_INS, True)
    path = os.path.join(_STAND_INS, package.replace(".", "_") + f"_{len(submodules)}.py")
    lines = [f'"""The part of {package} this exercise allows (the grader\'s stand-in)."""']
    lines += [f"from {m} import *  # noqa: F403" for m in submodules]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.chmod(path, 0o644)
    return path


_STAND_INS = None


@functools.cache
def view_files(modules) -> dict:
    """``{path inside the sandbox: host path}`` of the tinyrl files the child may load:
    ``modules`` (a tuple of names) and what they import, never the grader."""
    package_dir = tinyrl_package()
    closure = import_closure(modules, package_dir)
    never = sorted(m for m in closure if _under(m, _NEVER))
    if never:
        raise ValueError(f"allowed: {list(modules)} load the grader ({never[0]})")
    out, wanted = {}, {p for p in closure.values() if p}
    for name, path in sorted(closure.items()):
        if path is None:  # only a parent: a stand-in __init__
            children = tuple(
                m for m in sorted(closure) if m.rpartition(".")[0] == name and closure[m]
            )
            rel = os.path.join(*name.split(".")[1:], "__init__.py")
            out[os.path.join(VIEW, "tinyrl", rel)] = _stand_in(name, children)
            continue
        rel = os.path.relpath(path, package_dir)
        out[os.path.join(VIEW, "tinyrl", rel)] = path
        folder = os.path.dirname(path)  # data files next to the modules (tinyrl/data)
        for n in os.listdir(folder):
            full = os.path.join(folder, n)
            if os.path.isfile(full) and not n.endswith((".py", ".pyc")):
                out[os.path.join(VIEW, "tinyrl", os.path.relpath(full, package_dir))] = full
    # a subpackage whose every module is wanted goes in as one folder (fewer mounts, and
    # its __pycache__ with it)
    for folder in sorted({os.path.dirname(p) for p in wanted}, key=len):
        if folder == package_dir or any(o.startswith(folder + os.sep) for o in _whole(out)):
            continue
        modules = [
            os.path.join(f, n)
            for f, dirs, names in os.walk(folder)
            for n in names
            if n.endswith(".py") and "__pycache__" not in f
        ]
        if modules and all(m in wanted for m in modules):
            inside = os.path.join(VIEW, "tinyrl", os.path.relpath(folder, package_dir))
            out = {k: v for k, v in out.items() if not k.startswith(inside + os.sep)}
            out[inside] = folder
    return out


def _whole(view):
    """The host folders already mounted whole in ``view``."""
    return [host for host in view.values() if os.path.isdir(host)]


def in_view(path) -> str:
    """Where the host file or folder ``path`` of tinyrl appears inside the sandbox."""
    rel = os.path.relpath(os.path.realpath(path), os.path.realpath(tinyrl_package()))
    return os.path.join(VIEW, "tinyrl", rel) if not rel.startswith("..") else path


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
