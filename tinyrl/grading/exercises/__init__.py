"""The exercises, one module each; and how to add exercise NN.

Every module ``exNN_topic.py`` in this folder defines ``EXERCISE``, an
:class:`~tinyrl.grading.spec.Exercise`; :func:`get` finds it by id. Nothing else needs
registering: the CLI, the tests (``tests/grading``) and ``tinyrl exercises build`` pick it up.

How to add exercise NN (say 03, regularisation)
-----------------------------------------------
1. **Solution notebook** ``solutions/03_regularisation.ipynb``: notebook metadata
   ``{"tinyrl": {"exercise": "03", "points": <total>}}``; short text; one cell per student
   function, tagged ``solution``, with a numpydoc docstring (shapes) and the body between
   ``# BEGIN SOLUTION`` and ``# END SOLUTION`` (a single ``#``); after it a check cell tagged
   ``check``: ``def check_<function>():`` (named after the function it checks: the nbgrader
   and otter exports give it that function's points) with ``assert ..., "message"`` and its
   call, printing nothing to stderr (``verbose=0``); a last cell
   ``from tinyrl.grading import check`` / ``check()``. Markdown cells must not spell the
   marker text (nbgrader would open a solution region there; ``tinyrl exercises build``
   refuses it): say "between the marked lines". Graded functions must not call the tinyrl
   code they are compared with (the grader flags that and scores it 0).
2. **Grader module** ``tinyrl/grading/exercises/ex03_regularisation.py``::

       from tinyrl.grading.spec import Check, Exercise, Mistake, allclose

       def _inputs(rng):                     # one case: a tuple of positional arguments
           return (rng.normal(size=(4, 5)), 0.5, int(rng.integers(1 << 30)))

       def _reference(X, p, seed):           # tinyrl's own answer, grader process only
           ...

       EXERCISE = Exercise(id="03", title="Overfitting and regularisation",
                           references=("tinyrl.nn",), checks=(
           Check("dropout_forward", "dropout_forward", 2, _inputs, _reference,
                 description="inverted dropout at train time",
                 mistakes=(Mistake("no_rescale", "dropout without rescaling by 1/(1-p)",
                                   _no_rescale),)),
       ))

   A ``Check`` runs ``cases`` input sets (default 3) and earns its points times the fraction
   passed; ``compare`` defaults to ``allclose(rtol=1e-6, atol=1e-8)`` (shape first, then
   values); ``hidden=False`` lets the feedback show the expected answer when it is public
   (a truth table). Each ``Mistake`` must differ from the reference on the check's inputs
   (a test checks it), and inputs should make it differ: e.g. put a row exactly on a
   threshold so that ``>`` and ``>=`` disagree. A mistake is named only when it explains
   every failing case, so make each case tell the mistakes apart (``Mistake(also=...)``
   adds other forms of the same mistake). Every argument must be unchanged after the call
   unless it is in ``mutable=`` (or the reference changes it); ``arguments=`` names them
   when the reference's parameters are not the student's, and ``present=``/``template=``
   show a failing case when the graded arguments are not what the student passes.
   ``references`` lists the tinyrl modules whose code a graded call may not run (flagged,
   0 points); leave out those a student legitimately calls (``tinyrl.envs`` for a training
   loop). ``allowed`` lists the tinyrl modules the student's code may import: under
   bubblewrap they (and what they load) are the only part of tinyrl that exists in the
   student's process. Leave it out and it is every subpackage whose loading needs no
   module of ``references`` (:func:`tinyrl.grading.view.default_allowed`); set it when a solution
   needs part of a referenced package, e.g. exercise 04's
   ``allowed=("tinyrl.envs", "tinyrl.mdp.model", "tinyrl.mdp.sparse")`` (``GridWorld.mdp()``
   builds the model; the solvers stay out: a parent package of an allowed module gets a
   stand-in ``__init__`` that imports only those). ``tinyrl.grading`` is never mounted.
   If the solution grades 0 with ``ModuleNotFoundError: No module named 'tinyrl.X'``, add
   ``tinyrl.X`` (or the submodule it needs) to ``allowed``. For a function that updates in
   place or a class, give ``call=`` a top-level
   ``def drive(f, *args)`` using only ``np`` (it runs in the student's process), e.g.
   construct, call methods, return the arrays to compare. Inputs that need randomness
   inside the student's code pass a seed, never a Generator (only arrays, numbers,
   tuples, lists and dicts travel to the student's process).
3. **Mutants** ``tests/grading/mutants/03_<mistake>.py``: the one function written wrong,
   with a header ``# expect: fails=<check>[,<check>] mistake=<mistake id>`` (``mutates_input``
   for one that changes an argument); the test appends it to the solution's code and checks
   that exactly those checks lose points and the mistake is named, for several student ids
   (``tests/grading/test_feedback.py``), and that the check cells of those functions fail
   on it (``tests/grading/test_check_cells.py``).
4. Run ``tinyrl exercises build`` (writes ``exercises/03_regularisation.ipynb``) and
   ``pytest tests/grading -q``: the solution must grade 100 %, the stub 0, every mutant as
   declared.
"""

from __future__ import annotations

import ast
import importlib
import pkgutil
import re

_MODULE = re.compile(r"^ex(\d\d)_\w+$")


def discover() -> dict:
    """Every exercise, ``{id: Exercise}``, sorted by id."""
    found = {}
    for info in pkgutil.iter_modules(__path__):
        match = _MODULE.match(info.name)
        if not match:
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        exercise = getattr(module, "EXERCISE", None)
        if exercise is None or exercise.id != match.group(1):
            raise ValueError(f"{module.__name__} must define EXERCISE with id {match.group(1)!r}")
        found[exercise.id] = exercise
    return dict(sorted(found.items()))


def get(exercise_id):
    """The exercise with this id (``"01"`` or ``1``)."""
    key = f"{int(exercise_id):02d}" if str(exercise_id).isdigit() else str(exercise_id)
    exercises = discover()
    if key not in exercises:
        raise ValueError(f"exercise: expected one of {sorted(exercises)}; got {exercise_id!r}")
    return exercises[key]


def infer(source: str) -> str:
    """The id of the exercise whose graded names ``source`` defines most of."""
    try:
        tree = ast.parse(source)
        defined = {
            node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))
        }
    except SyntaxError:
        defined = set(re.findall(r"^(?:def|class)\s+(\w+)", source, re.MULTILINE))
    best = max(
        discover().values(),
        key=lambda e: len(defined & set(e.functions)) / len(e.functions),
        default=None,
    )
    if best is None or not defined & set(best.functions):
        raise ValueError(
            "exercise: cannot tell which exercise this is (no metadata and no "
            "graded function names); pass it, e.g. --exercise 01"
        )
    return best.id
