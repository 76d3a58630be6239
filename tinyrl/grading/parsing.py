"""``ast.parse`` behind a lock: the grader's one way to parse source.

CPython 3.11's ``ast.parse`` is not thread-safe: two threads parsing at once can raise
"SystemError: AST constructor recursion depth mismatch". The grader grades submissions in
threads (``tinyrl grade`` on a folder, the test suite), so every parse goes through here.
"""

from __future__ import annotations

import ast
import threading

__all__ = ["parse"]

_LOCK = threading.Lock()


def parse(source: str, *args, **kwargs) -> ast.Module:
    """``ast.parse(source, *args, **kwargs)``, one thread at a time."""
    with _LOCK:
        return ast.parse(source, *args, **kwargs)
