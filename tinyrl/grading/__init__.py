"""tinyrl.grading: the autograder of the exercise notebooks.

``tinyrl grade PATH`` (or :func:`grade`) runs a submission's functions in a separate process
with time and memory limits, on inputs drawn from a seed per student, and compares them with
tinyrl's own implementation computed here; known mistakes are recognised and named. The last
cell of an exercise notebook calls :func:`check` for the same score locally.

Modules, in the order a grading goes through them: :mod:`~tinyrl.grading.spec` (what a check
is), :mod:`~tinyrl.grading.exercises` (one module per exercise, and the guide to adding one),
:mod:`~tinyrl.grading.source` (notebooks to source, stubs), :mod:`~tinyrl.grading.sandbox`,
:mod:`~tinyrl.grading.isolation`, :mod:`~tinyrl.grading.view` and ``_child`` (the isolated
run), :mod:`~tinyrl.grading.grader` (scores and feedback),
:mod:`~tinyrl.grading.report` (table, Gradescope JSON, CSV), :mod:`~tinyrl.grading.batch`
(a folder, in parallel), :mod:`~tinyrl.grading.similarity` (copy detection),
:mod:`~tinyrl.grading.pipeline` (``exercises/`` from ``solutions/``, nbgrader and
otter-grader exports), :mod:`~tinyrl.grading.gradescope` (the autograder bundle).
"""

from tinyrl.grading.batch import grade_folder
from tinyrl.grading.grader import Report, grade
from tinyrl.grading.local import check
from tinyrl.grading.spec import Check, Exercise, Mistake, allclose

__all__ = ["Check", "Exercise", "Mistake", "Report", "allclose", "check", "grade", "grade_folder"]
