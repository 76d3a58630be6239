"""The grader parses source from many threads at once (CI once failed with CPython 3.11's
"SystemError: AST constructor recursion depth mismatch" while test_ex10 graded three
submissions in threads): every parse goes through tinyrl.grading.parsing's lock."""

import ast
import pathlib
from concurrent.futures import ThreadPoolExecutor

from tinyrl.grading import parsing, view

SOURCES = [p.read_text() for p in sorted(pathlib.Path(view.tinyrl_package()).rglob("*.py"))]


def test_threads_parsing_at_once_get_the_trees_one_thread_gets():
    alone = [ast.dump(ast.parse(s)) for s in SOURCES[:40]]
    with ThreadPoolExecutor(max_workers=8) as pool:
        together = list(pool.map(lambda s: ast.dump(parsing.parse(s)), SOURCES[:40] * 4))
    assert together == alone * 4


def test_the_allowed_modules_computed_in_threads_equal_the_serial_result():
    view.default_allowed.cache_clear()
    serial = view.default_allowed(("tinyrl.nn",))
    view.default_allowed.cache_clear()
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(view.default_allowed, [("tinyrl.nn",)] * 8))
    assert all(r == serial for r in results) and "tinyrl.envs" in serial
