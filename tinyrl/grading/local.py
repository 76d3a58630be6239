"""``check()``: the grader from the last cell of an exercise notebook.

It grades the saved notebook when it can find it (Jupyter sets ``JPY_SESSION_NAME``, VS Code
``__vsc_ipynb_file__``), which is the file you hand in, with the same seed as
``tinyrl grade``; otherwise the cells this kernel has run, in order.
"""

from __future__ import annotations

import os
import sys

from tinyrl.grading import source
from tinyrl.grading.exercises import get as get_exercise, infer
from tinyrl.grading.grader import grade, grade_submission


def _ipython():
    shell = sys.modules.get("IPython")
    return shell.get_ipython() if shell is not None else None


def _saved_notebook():
    path = os.environ.get("JPY_SESSION_NAME", "")  # absolute, or relative to the server
    for candidate in (path, os.path.basename(path)):  # root: the kernel runs in its folder
        if candidate.endswith(".ipynb") and os.path.isfile(candidate):
            return candidate
    shell = _ipython()
    path = shell.user_ns.get("__vsc_ipynb_file__", "") if shell is not None else ""
    return path if str(path).endswith(".ipynb") and os.path.isfile(path) else None


def check(path=None, *, exercise=None, student_id=None, timeout=None):
    """Grade this notebook (or ``path``) as ``tinyrl grade`` would, and print the table.

    Parameters
    ----------
    path : str, optional
        A notebook or ``.py`` file; by default the notebook this runs in.
    exercise, student_id, timeout
        As for :func:`tinyrl.grading.grade`.

    Returns
    -------
    Report
    """
    path = path or _saved_notebook()
    if path is not None:
        print(f"Grading the saved file {path} (save the notebook first).")
        folder = os.path.dirname(os.path.abspath(path))  # a failing case's .npz, beside it
        report = grade(
            path,
            exercise=exercise,
            student_id=student_id,
            timeout=timeout,
            cases_dir=folder if os.access(folder, os.W_OK) else None,
        )
    else:
        shell = _ipython()
        if shell is None:
            raise ValueError(
                "path: expected a notebook or .py file to grade when not "
                "running inside a notebook; got None"
            )
        history = shell.user_ns.get("In", [])  # In[n] is the cell Jupyter shows as [n]
        cells = [
            {"cell_type": "code", "source": s, "execution_count": n}
            for n, s in enumerate(history[1:], start=1)
        ]
        sub = source.from_cells(cells, "this notebook")
        exercise_id = exercise or infer(sub.source)
        print(f"Grading the cells this kernel ran, as exercise {exercise_id}.")
        report = grade_submission(
            sub,
            get_exercise(exercise_id),
            student_id=student_id or "local",
            timeout=timeout,
            cases_dir=os.getcwd() if os.access(os.getcwd(), os.W_OK) else None,
        )
    print(report.table(show_warnings=False))  # the secret and the sandbox are the grader's
    return report
