"""Importing tinyrl changes nothing outside it, and BLAS threads are set only when asked.

Each import runs in a fresh interpreter whose environment has no BLAS thread variable, so a
module that set one, added an import hook or imported gymnasium would be seen.
"""

import importlib.util
import json
import os
import subprocess
import sys

import pytest

import tinyrl

MODULES = [
    "tinyrl",
    "tinyrl.nn",
    "tinyrl.mdp",
    "tinyrl.envs",
    "tinyrl.envs.registry",
    "tinyrl.agents",
    "tinyrl.plot",
    "tinyrl.grading",
    "tinyrl.cli",
]

PROBE = """
import json, os, sys
environ, meta_path, path_hooks = dict(os.environ), list(sys.meta_path), list(sys.path_hooks)
import {module}
changed = {{k: os.environ.get(k) for k in set(environ) | set(os.environ)
           if environ.get(k) != os.environ.get(k)}}
print(json.dumps({{"environ": changed,
                  "meta_path": [repr(f) for f in sys.meta_path if f not in meta_path],
                  "path_hooks": [repr(h) for h in sys.path_hooks if h not in path_hooks],
                  "gymnasium": "gymnasium" in sys.modules, "numpy": "numpy" in sys.modules}}))
"""


def _python(code, **env):
    """Run ``code`` in a fresh interpreter without BLAS variables (plus ``env``); its stdout."""
    base = {k: v for k, v in os.environ.items() if k not in tinyrl.BLAS_THREAD_VARIABLES}
    result = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**base, **env},
        check=True,
    )
    return result.stdout


@pytest.mark.parametrize("module", MODULES)
def test_import_changes_nothing_outside_tinyrl(module):
    seen = json.loads(_python(PROBE.format(module=module)).splitlines()[-1])
    assert seen["environ"] == {}, f"import {module} changed os.environ"
    assert seen["meta_path"] == [] and seen["path_hooks"] == [], f"import {module} added a hook"
    assert not seen["gymnasium"], f"import {module} imported gymnasium"


def test_import_tinyrl_and_tinyrl_cli_load_no_numpy():
    # so that the console script can still ask for one BLAS thread when its main() starts
    for module in ("tinyrl", "tinyrl.cli"):
        assert json.loads(_python(PROBE.format(module=module)))["numpy"] is False, module


def test_use_single_threaded_blas_sets_the_variables_before_numpy_loads():
    out = _python(
        "import os, tinyrl\n"
        "print(tinyrl.use_single_threaded_blas())\n"
        "print([os.environ.get(v) for v in tinyrl.BLAS_THREAD_VARIABLES])"
    )
    assert out.splitlines() == ["environment", "['1', '1', '1']"]


def test_use_single_threaded_blas_leaves_a_chosen_thread_count_alone():
    out = _python(
        "import os, tinyrl\n"
        "tinyrl.use_single_threaded_blas()\n"
        "print(os.environ['OPENBLAS_NUM_THREADS'], os.environ['OMP_NUM_THREADS'])",
        OPENBLAS_NUM_THREADS="3",
    )
    assert out.split() == ["3", "1"]


def test_use_single_threaded_blas_after_numpy():
    import numpy  # noqa: F401  (the case under test; run alone, nothing had loaded it yet)

    if importlib.util.find_spec("threadpoolctl") is None:
        with pytest.warns(RuntimeWarning, match="NumPy is already imported"):
            assert tinyrl.use_single_threaded_blas() == "unchanged"
    else:
        out = _python(
            "import numpy, tinyrl, threadpoolctl\n"
            "print(tinyrl.use_single_threaded_blas())\n"
            "print({i['num_threads'] for i in threadpoolctl.threadpool_info()"
            " if i['user_api'] == 'blas'})"
        )
        assert out.splitlines() == ["threadpoolctl", "{1}"]
