"""Copy the lecture notebooks into the site's source, each with a first cell about its exercise.

``notebooks/NN_topic.ipynb`` becomes ``docs/course/NN_topic.ipynb`` (git-ignored, rewritten on
every build), with a first markdown cell that links to ``exercises/NN_topic.ipynb`` (a download)
and says how to grade it. The lecture notebooks themselves stay without outputs in git.
"""

import json
import os
import pathlib

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent
COURSE = DOCS / "course"


def lecture_notebooks() -> list[pathlib.Path]:
    """The lecture notebooks, in course order (``notebooks/NN_*.ipynb``)."""
    return sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))


# Exercises that belong to a lecture of another number (the id "41": lecture 4, analysis 1;
# see tinyrl/grading/exercises/ex41_policy_regimes.py). Every other exercise NN_topic is
# lecture NN's. tests/test_docs.py checks that every exercise is linked from some lecture.
FURTHER_EXERCISES = {"41": "04"}


def exercises_of(stem: str) -> list[str]:
    """The exercise notebooks of lecture ``stem`` (``"04_mdps"``), as stems, in id order."""
    found = []
    for path in sorted((ROOT / "exercises").glob("[0-9][0-9]_*.ipynb")):
        eid = path.stem[:2]
        if FURTHER_EXERCISES.get(eid, eid) == stem[:2]:
            found.append(path.stem)
    return found


def exercise_cell(stem: str) -> dict:
    """The markdown cell put first in a lecture's page: its exercises and how to grade them."""
    found = exercises_of(stem)
    if found:
        links = " and ".join(
            f"{{download}}`exercises/{e}.ipynb <../../exercises/{e}.ipynb>`" for e in found
        )
        grade = "\n".join(f"    tinyrl grade exercises/{e}.ipynb" for e in found)
        title = ", ".join(e[:2] for e in found)
        each, its = ("each", "Their") if len(found) > 1 else ("it", "Its")
        text = (
            f"```{{admonition}} Exercise {title}\n:class: tip\n"
            f"After this lecture, do the graded exercise{'s' * (len(found) > 1)} {links} "
            f"(open {each} in Jupyter and fill in the marked cells). {its} check cells tell you "
            f"early whether you are on track; the grade and the feedback that names your "
            f"mistake come from\n\n{grade}\n\n"
            f"run from a clone of the repository.\n```"
        )
    else:
        text = f"This lecture ({stem[:2]}) has no graded exercise yet."
    return {"cell_type": "markdown", "id": f"exercise-{stem[:2]}", "metadata": {}, "source": text}


def copy_notebooks() -> list[pathlib.Path]:
    """Write ``docs/course/NN_topic.ipynb`` for every lecture; returns the paths written."""
    COURSE.mkdir(exist_ok=True)
    written = []
    for path in lecture_notebooks():
        nb = json.loads(path.read_text(encoding="utf-8"))
        cells = nb["cells"]
        at = 1 if cells and cells[0]["cell_type"] == "markdown" else 0  # after the title
        cells.insert(at, exercise_cell(path.stem))
        target = COURSE / path.name
        text = json.dumps(nb, indent=1, ensure_ascii=False) + "\n"
        if not target.exists() or target.read_text(encoding="utf-8") != text:
            target.write_text(text, encoding="utf-8")  # unchanged files keep their mtime
        written.append(target)
    for stale in set(COURSE.glob("*.ipynb")) - set(written):
        stale.unlink()  # a notebook renamed or removed in notebooks/
    return written


def not_executed() -> list[str]:
    """myst-nb's exclude patterns: every notebook not named in ``TINYRL_DOCS_EXECUTE``."""
    wanted = os.environ.get("TINYRL_DOCS_EXECUTE", "").strip()
    if not wanted:
        return []
    names = {name.strip() for name in wanted.split(",")}
    return [f"course/{p.stem}.ipynb" for p in lecture_notebooks() if p.stem not in names]
