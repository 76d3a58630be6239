"""Sphinx configuration of tinyrl's course website (``sphinx-build -W docs docs/_build/html``).

The lecture notebooks live in ``notebooks/`` (committed without outputs); the build copies
each into ``docs/course/`` (git-ignored), puts a first cell there that links to its exercise
and says how to grade it, and executes it with myst-nb (in full mode, or with
``TINYRL_FAST=1`` in FAST mode, as CI does). Nothing is fetched from the network at build or
view time: the theme's assets are local, the animation player has no CDN link (tinyrl's
``show_animation``), and ``tests/test_docs.py`` checks it in a headless Chromium.

Environment variables: ``TINYRL_FAST=1`` shrinks training budgets; ``TINYRL_DOCS_EXECUTE``
is a comma-separated list of notebook stems to execute (``01_perceptrons``; default: all),
so that a test can build the whole site and execute only what it looks at.
"""

import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # document the tree being built, not an installed copy
sys.path.insert(0, str(pathlib.Path(__file__).parent))

import build_course  # noqa: E402 (needs the path above)

project = "tinyrl"
author = "the tinyrl developers"
copyright = "2026, the tinyrl developers"
release = "0.1.0"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 copied into _static: no CDN
    "sphinx.ext.viewcode",
    "numpydoc",
]
exclude_patterns = ["_build", "**.ipynb_checkpoints", "jupyter_execute"]
html_theme = "pydata_sphinx_theme"
html_title = "tinyrl"
html_static_path = ["_static"]
html_css_files = ["tinyrl.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_prev_next": True,
    "footer_start": ["copyright"],
    "footer_end": [],
    "secondary_sidebar_items": ["page-toc"],
}
html_context = {"default_mode": "light"}  # with no mode the theme logs a console error
html_sidebars = {"index": [], "readme": []}

# myst-nb: execute every copied notebook (the outputs go stale if committed), fail on error
nb_execution_mode = "force"
nb_execution_timeout = 1800
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_excludepatterns = build_course.not_executed()
nb_merge_streams = True
nb_ipywidgets_js = {}  # its default loads require.js and the widget manager from CDNs
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# autodoc + numpydoc: the API pages document what each subpackage's __all__ exports
autodoc_default_options = {"members": True, "undoc-members": False, "imported-members": True}
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_xref_param_type = False
numpydoc_validation_checks = set()

os.environ.setdefault("TQDM_DISABLE", "1")  # a saved widget bar reads "0% 0/30"
# the kernels draw figures inline even where MPLBACKEND=Agg is set for the shell (as in CI)
os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"

build_course.copy_notebooks()
