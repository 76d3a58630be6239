"""Copy detection: graded functions that match each other or tinyrl's own code.

``tinyrl grade FOLDER --similarity`` adds a report for the instructor; it flags, it never
changes a score. Each graded function (a ``def`` or ``class`` the exercise checks) becomes a
*fingerprint*, in the spirit of MOSS: the sequence of its syntax tree's nodes with every
local name replaced by its order of first use (``v0``, ``v1``, ...), every constant by its
type, docstrings dropped (formatting and comments are gone with the parse); attribute names
(``np.sum`` against ``np.mean``) and operators are kept. The fingerprint is the set of its
``K``-grams; two functions are as similar as the Jaccard index of their sets. Functions
smaller than ``MIN_NODES`` nodes (a one-line ``return X @ w + b``) are not compared: many
students write those the same way on their own. tinyrl's own code is every function and
class in the exercise's ``references``.
"""

from __future__ import annotations

import ast
import hashlib
import itertools
import os
from dataclasses import dataclass

from tinyrl.grading.parsing import parse

K = 8  # nodes per gram
MIN_NODES = 40  # smaller functions are not compared
THRESHOLD = 0.9  # flag at this Jaccard index or above


class _Tokens(ast.NodeVisitor):
    """The node sequence of a tree, names by order of first use, constants by type."""

    def __init__(self):
        self.names, self.out = {}, []

    def _name(self, name):
        return self.names.setdefault(name, f"v{len(self.names)}")

    def generic_visit(self, node):
        label, skip = type(node).__name__, None
        if isinstance(node, ast.Name):
            label += ":" + self._name(node.id)
        elif isinstance(node, ast.arg):
            label += ":" + self._name(node.arg)
        elif isinstance(node, ast.Attribute):
            label += ":" + node.attr
        elif isinstance(node, ast.Constant):
            label += ":" + type(node.value).__name__
        elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            self._name(node.name)
            first = node.body[0] if node.body else None
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                skip = first  # the docstring
        self.out.append(label)
        for child in ast.iter_child_nodes(node):
            if child is not skip and not isinstance(child, ast.expr_context):
                self.visit(child)


@dataclass(frozen=True)
class Fingerprint:
    """One function's grams and size, and where it came from."""

    owner: str  # a submission's file name, or "tinyrl"
    name: str  # the function or class (for tinyrl: file:name)
    grams: frozenset
    size: int


def fingerprint(node, owner, name) -> Fingerprint:
    tokens = _Tokens()
    tokens.visit(node)
    seq = tokens.out
    grams = {
        hashlib.blake2b(" ".join(seq[i : i + K]).encode(), digest_size=8).digest()
        for i in range(max(1, len(seq) - K + 1))
    }
    return Fingerprint(owner, name, frozenset(grams), len(seq))


def similarity(a: Fingerprint, b: Fingerprint) -> float:
    """Jaccard index of the two gram sets."""
    return len(a.grams & b.grams) / max(1, len(a.grams | b.grams))


def definitions(source, names=None) -> dict:
    """``{name: node}`` of the top-level functions and classes of ``source`` (the last
    definition of a name wins, as when the module runs); only ``names`` if given."""
    try:
        tree = parse(source)
    except (SyntaxError, ValueError, RecursionError):
        return {}
    found = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and (
            names is None or node.name in names
        ):
            found[node.name] = node
    return found


def _tinyrl_fingerprints(references):
    from tinyrl.grading.sandbox import reference_roots

    prints = []
    for root in reference_roots(references):
        files = (
            [root]
            if root.endswith(".py")
            else [
                os.path.join(folder, n)
                for folder, _, names in os.walk(root)
                for n in names
                if n.endswith(".py")
            ]
        )
        for path in sorted(files):
            with open(path, encoding="utf-8") as f:
                for name, node in definitions(f.read()).items():
                    fp = fingerprint(node, "tinyrl", f"{os.path.basename(path)}:{name}")
                    if fp.size >= MIN_NODES:
                        prints.append(fp)
    return prints


@dataclass(frozen=True)
class Match:
    """Function ``function`` of ``a`` looks like ``b_name`` of ``b`` (index ``score``)."""

    a: str
    b: str
    function: str
    b_name: str
    score: float


def similar(paths, exercise=None, threshold=THRESHOLD) -> list[Match]:
    """Pairs of submissions (and submission vs tinyrl) whose graded functions look alike,
    most similar first."""
    from tinyrl.grading import source
    from tinyrl.grading.exercises import get, infer

    by_exercise = {}
    for path in paths:
        try:
            sub = source.load(path)
            ex = get(exercise or sub.exercise or infer(sub.source))
        except Exception:  # an unreadable file has no fingerprint; grading reports it
            continue
        for name, node in definitions(sub.source, ex.functions).items():
            fp = fingerprint(node, os.path.basename(path), name)
            if fp.size >= MIN_NODES:  # the stubs are far smaller
                by_exercise.setdefault(ex, []).append(fp)
    matches = []
    for ex, prints in by_exercise.items():
        for a, b in itertools.combinations(prints, 2):
            if a.name == b.name and a.owner != b.owner and similarity(a, b) >= threshold:
                matches.append(Match(a.owner, b.owner, a.name, b.name, similarity(a, b)))
        ours = _tinyrl_fingerprints(ex.references)
        for a in prints:
            best = max(ours, key=lambda o: similarity(a, o), default=None)
            if best is not None and similarity(a, best) >= threshold:
                matches.append(Match(a.owner, "tinyrl", a.name, best.name, similarity(a, best)))
    return sorted(matches, key=lambda m: (-m.score, m.a, m.b, m.function))


def similarity_report(folder_or_paths, exercise=None, threshold=THRESHOLD) -> str:
    """The instructor's text: one line per flagged pair; scores are not changed."""
    from tinyrl.grading.batch import submissions_in
    from tinyrl.grading.report import safe

    paths = (
        submissions_in(folder_or_paths)
        if isinstance(folder_or_paths, (str, os.PathLike))
        else list(folder_or_paths)
    )
    matches = similar(paths, exercise, threshold)
    lines = [
        f"Similarity ({len(paths)} submissions; graded functions of >= {MIN_NODES} nodes, "
        f"flagged at >= {threshold:.0%}; scores unchanged):"
    ]
    for m in matches:
        other = f"tinyrl's {m.b_name}" if m.b == "tinyrl" else f"{safe(m.b)}'s {m.b_name}"
        lines.append(f"  {safe(m.a)}: {m.function} matches {other} ({m.score:.0%})")
    if not matches:
        lines.append("  no pair flagged")
    return "\n".join(lines)
