"""The course notebooks run top to bottom, and their git-reviewable sources stay in sync.

Every ``notebooks/*.ipynb`` (lecture) and ``solutions/*.ipynb`` (exercise solutions) is
executed with nbclient on the ``python3`` kernel in FAST mode (``TINYRL_FAST=1``, set by
``conftest.py``), in a fresh temporary working directory, so a notebook cannot depend on
files left behind by another. A failing cell fails the test with the notebook's name, the
cell's number, its source and the error.

Each lecture notebook is paired with a jupytext percent-format source
(``notebooks/01_perceptrons.py`` <-> ``notebooks/01_perceptrons.ipynb``): the ``.py`` is
what reviewers read in a diff. ``jupytext --sync notebooks/*.ipynb`` rewrites the partner
of whichever file was edited last. Lecture notebooks are committed WITHOUT outputs (outputs
go stale whenever the library changes; students run them), which a test below enforces.
"""

import pathlib
import re

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
jupytext = pytest.importorskip("jupytext")

ROOT = pathlib.Path(__file__).resolve().parents[1]
LECTURES = sorted((ROOT / "notebooks").glob("*.ipynb"))
SOLUTIONS = sorted((ROOT / "solutions").glob("*.ipynb"))
CELL_TIMEOUT = 300  # seconds per cell; FAST mode needs a few at most
WIDGET = "application/vnd.jupyter.widget-view+json"  # saved without its state: "0% 0/30"
REMOTE = re.compile(r"""<(?:link|script|img)\b[^>]*\b(?:href|src)\s*=\s*["']?(?:https?:)?//""")


def _ids(paths):
    return [f"{p.parent.name}/{p.name}" for p in paths]


def _execute(path, workdir):
    """Run the notebook at `path` in `workdir`; raise AssertionError naming the failing cell."""
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        timeout=CELL_TIMEOUT,
        kernel_name="python3",
        resources={"metadata": {"path": str(workdir)}},
    )
    try:
        client.execute()
    except nbclient.exceptions.CellExecutionError as err:
        index = next(
            (
                i
                for i, cell in enumerate(nb.cells)
                if any(o.get("output_type") == "error" for o in cell.get("outputs", []))
            ),
            None,
        )
        raise AssertionError(
            f"{path.parent.name}/{path.name}: code cell {index} failed:\n{err}"
        ) from None
    return nb


@pytest.mark.parametrize("path", LECTURES + SOLUTIONS, ids=_ids(LECTURES + SOLUTIONS))
def test_notebook_runs_top_to_bottom(path, tmp_path, monkeypatch):
    monkeypatch.setenv("TINYRL_FAST", "1")
    # Let the kernel pick Jupyter's inline backend (conftest's Agg would make plt.show() warn).
    monkeypatch.delenv("MPLBACKEND", raising=False)
    nb = _execute(path, tmp_path)
    n_code = sum(cell.cell_type == "code" for cell in nb.cells)
    assert n_code > 0, f"{path.name} has no code cells"
    outputs = [(i, out) for i, cell in enumerate(nb.cells) for out in cell.get("outputs", [])]
    widgets = [i for i, out in outputs if WIDGET in out.get("data", {})]
    assert not widgets, (
        f"{path.name}: cells {widgets} show a widget, which a saved notebook keeps as "
        f"'0% 0/30': progress bars must be tqdm's text bar (from tqdm import tqdm)"
    )
    remote = [i for i, out in outputs if REMOTE.search(out.get("data", {}).get("text/html", ""))]
    assert not remote, (
        f"{path.name}: cells {remote} load a file from the network (a CDN), which breaks "
        f"offline use: animations go through tinyrl.plot.show_animation (offline player)"
    )
    if path.parent.name == "notebooks":
        images = sum(
            "image/png" in out.get("data", {})
            for cell in nb.cells
            for out in cell.get("outputs", [])
        )
        assert images > 0, f"{path.name} ran but showed no figure inline"


def test_there_are_lecture_notebooks():
    assert LECTURES, "no notebooks/*.ipynb found"


@pytest.mark.parametrize("path", LECTURES, ids=_ids(LECTURES))
def test_lecture_notebook_is_paired_with_its_percent_source(path):
    source = path.with_suffix(".py")
    assert source.exists(), (
        f"{source.name} missing: run `jupytext --set-formats ipynb,py:percent {path.name}`"
    )
    from_py = jupytext.read(source)
    from_nb = nbformat.read(path, as_version=4)

    def cells(nb):
        return [(c.cell_type, c.source.strip()) for c in nb.cells]

    assert cells(from_py) == cells(from_nb), (
        f"{path.name} and {source.name} differ: run `jupytext --sync notebooks/{path.name}`"
    )


def test_every_percent_source_has_its_notebook():
    orphans = [
        p.name for p in (ROOT / "notebooks").glob("*.py") if not p.with_suffix(".ipynb").exists()
    ]
    assert not orphans, f"percent sources without a notebook: {orphans}"


@pytest.mark.parametrize("path", LECTURES, ids=_ids(LECTURES))
def test_lecture_notebook_is_committed_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    stale = [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "code" and (c.outputs or c.execution_count is not None)
    ]
    assert not stale, (
        f"{path.name} has outputs in cells {stale}; lecture notebooks are committed "
        f"clean: `jupyter nbconvert --clear-output --inplace {path}`"
    )


@pytest.mark.parametrize("path", LECTURES, ids=_ids(LECTURES))
def test_lecture_notebook_reads_fast_flag_once_at_the_top(path):
    code = [c.source for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code"]
    assert 'FAST = os.environ.get("TINYRL_FAST") == "1"' in code[0], (
        f"{path.name}: the first code cell must set FAST from the TINYRL_FAST environment variable"
    )
    assert sum("TINYRL_FAST" in c for c in code) == 1, (
        f"{path.name} reads TINYRL_FAST more than once"
    )
