"""A Gradescope autograder bundle per exercise, and what runs inside it.

``tinyrl exercises export --tool gradescope --out DIR`` writes ``DIR/NN_topic.zip`` with
what Gradescope's autograder specification asks for at the zip's top level:

- ``setup.sh``: installs bubblewrap (the sandbox) and ``requirements.txt`` (numpy,
  matplotlib, tqdm), once, when the instructor uploads the zip;
- ``run_autograder``: per submission, runs ``python3 -m tinyrl.grading.gradescope`` with
  the bundle's own copy of tinyrl (``tinyrl-src/``) first on ``PYTHONPATH``;
- ``tinyrl-gradescope.json`` (the exercise id) and ``secret.txt`` (the inputs' salt, random
  unless given; students never see the zip).

:func:`main` reads the submitter's id from ``/autograder/submission_metadata.json`` (the
sorted ids of a group), grades the notebook or ``.py`` file found in
``/autograder/submission/``, and writes ``/autograder/results/results.json``. Each
submission gets its own container on Gradescope's machines, so a class of hundreds is
graded in parallel. ``AUTOGRADER_ROOT`` (default ``/autograder``) lets a test run it in a
fake layout.
"""

from __future__ import annotations

import json
import os
import secrets
import sys
import zipfile

from tinyrl.grading import pipeline
from tinyrl.grading.isolation import tinyrl_package

SETUP = """#!/usr/bin/env bash
# Gradescope runs this once, as root, when the autograder is built.
set -eu
apt-get update -q
apt-get install -y -q bubblewrap python3 python3-pip
cd /autograder/source
pip3 install -r requirements.txt || pip3 install --break-system-packages -r requirements.txt
"""

RUN = """#!/usr/bin/env bash
# Gradescope runs this for every submission; results go to $ROOT/results/results.json.
ROOT="${AUTOGRADER_ROOT:-/autograder}"
export PYTHONPATH="$ROOT/source/tinyrl-src${PYTHONPATH:+:$PYTHONPATH}"
cd "$ROOT/source" || exit 1
exec "${TINYRL_PYTHON:-python3}" -m tinyrl.grading.gradescope --root "$ROOT"
"""

REQUIREMENTS = "numpy>=1.24\nmatplotlib>=3.6\ntqdm>=4.60\n"
CONFIG = "tinyrl-gradescope.json"


def _add_package(archive):
    package = tinyrl_package()
    for folder, dirs, names in os.walk(package):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(names):
            if name.endswith((".pyc", ".pyo")):
                continue
            path = os.path.join(folder, name)
            rel = os.path.relpath(path, os.path.dirname(package))
            archive.write(path, os.path.join("tinyrl-src", rel))


def _add_text(archive, name, text, mode=0o644):
    info = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
    info.external_attr = (0o100000 | mode) << 16
    info.compress_type = zipfile.ZIP_DEFLATED
    archive.writestr(info, text)


def export_bundles(solutions_dir, out, *, secret=None) -> list[str]:
    """One ``out/NN_topic.zip`` per solution notebook; the paths written.

    Every bundle gets ``secret`` (default: a fresh random one, shared by this export's
    bundles); re-export with the same ``--secret`` to keep the inputs of a running course.
    """
    secret = secret or secrets.token_hex(16)
    os.makedirs(out, exist_ok=True)
    written = []
    for solution, _ in pipeline.pairs(solutions_dir, out):
        exercise = pipeline.read_notebook(solution)["metadata"]["tinyrl"]["exercise"]
        name = os.path.splitext(os.path.basename(solution))[0]
        target = os.path.join(out, f"{name}.zip")
        with zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as archive:
            _add_text(archive, "setup.sh", SETUP, 0o755)
            _add_text(archive, "run_autograder", RUN, 0o755)
            _add_text(archive, "requirements.txt", REQUIREMENTS)
            _add_text(archive, CONFIG, json.dumps({"exercise": exercise, "notebook": name}))
            _add_text(archive, "secret.txt", secret + "\n", 0o600)
            _add_package(archive)
        written.append(target)
    return written


def submitter_id(metadata) -> str:
    """The student id of a submission: the Gradescope id of its user, or the sorted ids
    of a group's users joined by ``+``."""
    users = metadata.get("users") if isinstance(metadata, dict) else None
    ids = sorted(str(u["id"]) for u in users or [] if isinstance(u, dict) and "id" in u)
    if not ids:
        raise ValueError("submission_metadata.json: expected 'users' with ids")
    return "+".join(ids)


def find_submission(folder, notebook=None) -> str:
    """The file to grade in ``folder`` (recursively): ``<notebook>.ipynb`` if there, else
    the only ``.ipynb``, else the only ``.py``."""
    found = []
    for root, dirs, names in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        found += [os.path.join(root, n) for n in sorted(names) if not n.startswith(".")]
    exact = [p for p in found if os.path.basename(p) == f"{notebook}.ipynb"]
    if len(exact) == 1:
        return exact[0]
    for extension in (".ipynb", ".py"):
        hits = [p for p in found if p.endswith(extension)]
        if len(hits) == 1:
            return hits[0]
    raise ValueError(
        f"expected one .ipynb (or .py) submission, found {[os.path.basename(p) for p in found]}"
    )


def main(argv=None) -> int:
    """Grade the submission of one Gradescope container; always write results.json."""
    import argparse

    from tinyrl.grading.batch import grade_one, unreadable
    from tinyrl.grading.grader import resolve_secret
    from tinyrl.grading.report import gradescope, table

    parser = argparse.ArgumentParser(prog="python -m tinyrl.grading.gradescope")
    parser.add_argument("--root", default=os.environ.get("AUTOGRADER_ROOT", "/autograder"))
    args = parser.parse_args(argv)
    source = os.path.join(args.root, "source")
    with open(os.path.join(source, CONFIG), encoding="utf-8") as f:
        config = json.load(f)
    secret = resolve_secret(secret_file=os.path.join(source, "secret.txt"))
    try:
        with open(os.path.join(args.root, "submission_metadata.json"), encoding="utf-8") as f:
            student = submitter_id(json.load(f))
        path = find_submission(os.path.join(args.root, "submission"), config.get("notebook"))
        report = grade_one(path, exercise=config["exercise"], student_id=student, secret=secret)
    except (OSError, ValueError) as exc:
        report = unreadable("submission", config["exercise"], f"{type(exc).__name__}: {exc}")
    print(table(report))  # the log, hidden from students (stdout_visibility)
    os.makedirs(os.path.join(args.root, "results"), exist_ok=True)
    with open(os.path.join(args.root, "results", "results.json"), "w", encoding="utf-8") as f:
        json.dump(gradescope(report), f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
