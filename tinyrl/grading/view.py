"""Which part of tinyrl the student's process sees: the allowed modules and their files.

Each exercise lists the tinyrl modules its students may import (``Exercise.allowed``; by
default :func:`default_allowed`). :func:`view_files` turns them, and every tinyrl module
they import when loaded (found statically, from their top-level import statements), into
the files bubblewrap mounts read-only under :data:`VIEW`
(:mod:`tinyrl.grading.isolation`). A package that is only the parent of an allowed module
gets a stand-in ``__init__`` that imports just those, so that its own ``__init__`` cannot
pull in the rest (exercise 04 sees ``tinyrl.mdp.model``, not the solvers). The grader
(``tinyrl.grading``), the command line and the Gymnasium plugin are never mounted.
"""

from __future__ import annotations

import ast
import atexit
import functools
import os
import shutil
import tempfile
import threading

from tinyrl.grading.parsing import parse

VIEW = "/opt/tinyrl-view"  # sys.path entry holding the allowed part of tinyrl
_NEVER = ("tinyrl.grading", "tinyrl.cli", "tinyrl.gym")  # never mounted
_LOCK = threading.Lock()


def tinyrl_package() -> str:
    """The folder of the grader's own ``tinyrl`` package."""
    import tinyrl

    return os.path.dirname(os.path.abspath(tinyrl.__file__))


# -- modules and their imports --------------------------------------------------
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
        tree = parse(f.read())  # thread-safe (grading.parsing)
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
