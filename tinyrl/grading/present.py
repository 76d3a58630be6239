"""How feedback shows a failing case: code a student can paste into a cell, and outputs.

A case becomes one assignment per argument, by the name the notebook uses, then the call::

    X = np.array([[1.0, 0.0], [0.0, 1.0]])  # shape (2, 2)
    b = -1.0
    perceptron_output(X, w, b)

Numbers are written exactly (the shortest repr that reads back to the same float), so the
pasted call fails the way the graded one did. An argument whose exact form is longer than
``INLINE`` characters is saved to a small ``.npz`` file beside the submission when the grader
is given a folder for it (``tinyrl grade FILE`` and ``check()`` do), and read back from it
with one line; without a folder (a batch, Gradescope) it is written out in full.

A :class:`~tinyrl.grading.spec.Check` chooses what the student sees: ``arguments`` (the
names), ``present`` (``present(*args) -> {name: value}``, when the grader's own inputs are
not what the student's function takes) and ``template`` (the code after the assignments,
e.g. ``"layer = InvertedDropout(p, seed)\\nlayer.forward(X)"``).
"""

from __future__ import annotations

import os
import sys

import numpy as np

INLINE = 200  # characters of one argument's exact form shown inline at most
OUTPUT = 300  # characters of one output shown at most


def _array_literal(a: np.ndarray) -> str | None:
    """``np.array([...])`` that reads back to ``a`` exactly, or None (non-finite, odd dtype)."""
    if a.dtype.kind not in "biuf" or (a.dtype.kind == "f" and not np.all(np.isfinite(a))):
        return None
    body = repr(a.tolist())  # Python's float repr: the shortest that reads back exactly
    default = {"b": np.bool_, "i": np.int64, "u": None, "f": np.float64}[a.dtype.kind]
    dtype = "" if a.dtype == default else f", dtype=np.{a.dtype.name}"
    if a.dtype.kind == "f" and "." not in body and "e" not in body and not dtype:
        dtype = ", dtype=float"  # [1, 2] would read back as integers
    return f"np.array({body}{dtype})"


def literal(value) -> str | None:
    """Python source that evaluates to ``value`` exactly (with ``np``), or None."""
    if isinstance(value, np.ndarray):
        return _array_literal(value)
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return repr(value) if np.isfinite(value) else None
    if value is None or isinstance(value, (bool, int, str)):
        return repr(value)
    if isinstance(value, (tuple, list)):
        items = [literal(v) for v in value]
        if any(i is None for i in items):
            return None
        inner = ", ".join(items) + ("," if isinstance(value, tuple) and len(items) == 1 else "")
        return f"({inner})" if isinstance(value, tuple) else f"[{inner}]"
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        items = {k: literal(v) for k, v in value.items()}
        if any(i is None for i in items.values()):
            return None
        return "{" + ", ".join(f"{k!r}: {v}" for k, v in items.items()) + "}"
    return None


def _arrays(value, key, out) -> str:
    """``value`` as source reading its arrays from ``case[...]``; the arrays go into ``out``."""
    if isinstance(value, np.ndarray):
        out[key] = value
        return f'case["{key}"]'
    if isinstance(value, dict):
        parts = [f"{k!r}: {_arrays(v, f'{key}.{k}', out)}" for k, v in value.items()]
        return "{" + ", ".join(parts) + "}"
    if isinstance(value, (tuple, list)):
        parts = [_arrays(v, f"{key}.{i}", out) for i, v in enumerate(value)]
        if isinstance(value, tuple):
            return "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"
        return "[" + ", ".join(parts) + "]"
    text = literal(value)
    return text if text is not None else repr(value)


def shape_note(value) -> str:
    """``"  # shape (8, 3)"`` for an array, the shapes of a dict's arrays, else ``""``."""
    if isinstance(value, np.ndarray):
        return f"  # shape {value.shape}" + ("" if value.dtype == np.float64 else f" {value.dtype}")
    if isinstance(value, dict) and any(isinstance(v, np.ndarray) for v in value.values()):
        shapes = ", ".join(f"{k}: {v.shape}" for k, v in value.items() if isinstance(v, np.ndarray))
        return f"  # shapes {shapes}"
    return ""


def case_code(names_values: dict, call: str, npz_path: str | None = None) -> str:
    """The lines a student pastes to rerun a case: assignments, then ``call``.

    ``names_values`` maps each argument name to its value; those longer than ``INLINE``
    characters go to ``npz_path`` (written here) when it is given.
    """
    lines, saved = [], {}
    for name, value in names_values.items():
        text = literal(value)
        if npz_path is not None and (text is None or len(text) > INLINE):
            arrays = {}
            text = _arrays(value, name, arrays)
            if arrays:
                saved.update(arrays)
            else:
                text = literal(value) or repr(value)
        elif text is None:
            text = repr(value)
        lines.append(f"{name} = {text}{shape_note(value)}")
    if saved:
        np.savez(npz_path, **saved)
        load = f'case = np.load("{os.path.basename(npz_path)}")  # saved beside your notebook'
        lines.insert(0, load)
    return "\n".join(lines + call.split("\n"))


def describe(value, limit=OUTPUT) -> str:
    """A short form of an output, with the shape of each array (not exact)."""
    if isinstance(value, tuple):
        return "(" + ", ".join(describe(v, limit) for v in value) + ")"
    if isinstance(value, list) and len(value) <= 10:
        return "[" + ", ".join(describe(v, limit) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k!r}: {describe(v, limit)}" for k, v in value.items()) + "}"
    with np.printoptions(precision=4, threshold=30, edgeitems=3, linewidth=sys.maxsize):
        if isinstance(value, np.ndarray):
            text = f"array of shape {value.shape}: {np.array2string(value, separator=', ')}"
        else:
            text = repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[:limit] + " ..."
