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


def exercise_cell(stem: str) -> dict:
    """The markdown cell put first in a lecture's page: its exercise and how to grade it."""
    exercise = ROOT / "exercises" / f"{stem}.ipynb"
    if exercise.exists():
        text = (
            f"```{{admonition}} Exercise {stem[:2]}\n:class: tip\n"
            f"After this lecture, do the graded exercise "
            f"{{download}}`exercises/{stem}.ipynb <../../exercises/{stem}.ipynb>` "
            f"(open it in Jupyter and fill in the marked cells). Its check cells tell you "
            f"early whether you are on track; the grade and the feedback that names your "
            f"mistake come from\n\n    tinyrl grade exercises/{stem}.ipynb\n\n"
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
