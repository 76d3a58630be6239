"""What bubblewrap costs the grader: one submission graded with and without the sandbox.

    python benchmarks/bench_grading_sandbox.py             # 5 rounds of exercises 01 and 04
    python benchmarks/bench_grading_sandbox.py --rounds 10

Each round grades the solution notebook of each exercise once under bubblewrap and once with
``TINYRL_BWRAP=0`` (the audit hook alone), back to back in this process, so that a busy
machine slows both alike; the medians and their ratio are printed. Also timed: starting one
empty sandbox (``bwrap ... /bin/true``) and one bare interpreter with numpy, for scale.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

import tinyrl

tinyrl.use_single_threaded_blas()

from tinyrl.grading import grade, isolation

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NOTEBOOKS = {"01": "01_perceptrons.ipynb", "04": "04_mdps.ipynb"}


def _time(function):
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def _grade(path, bwrap):
    os.environ["TINYRL_BWRAP"] = "" if bwrap else "0"
    report = grade(path, secret="bench")
    assert report.score == report.max_score, report.table()
    assert (report.sandbox == "bubblewrap") == bwrap, report.sandbox


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args(argv)
    path, why = isolation.bwrap()
    if path is None:
        sys.exit(f"bubblewrap cannot run here: {why}")
    empty = [path, *isolation._namespaces(), *isolation._system_mounts(), "--", "/bin/true"]
    python = [sys.executable, "-I", "-c", "import numpy"]
    times = {"empty sandbox": [], "python + numpy": []}
    for _ in range(args.rounds):
        times["empty sandbox"].append(_time(lambda: subprocess.run(empty, check=True)))
        times["python + numpy"].append(_time(lambda: subprocess.run(python, check=True)))
    print(f"{'':34} {'median s':>9}")
    for name, values in times.items():
        print(f"{name:34} {statistics.median(values):9.3f}")
    for exercise, notebook in NOTEBOOKS.items():
        solution = os.path.join(ROOT, "solutions", notebook)
        with_bwrap, without = [], []
        _grade(solution, True)  # warm the caches (view, probe) once
        for _ in range(args.rounds):
            with_bwrap.append(_time(lambda: _grade(solution, True)))
            without.append(_time(lambda: _grade(solution, False)))
        a, b = statistics.median(with_bwrap), statistics.median(without)
        print(f"exercise {exercise}, bubblewrap           {a:9.3f}")
        print(f"exercise {exercise}, audit hook only      {b:9.3f}   ratio {a / b:.2f}")


if __name__ == "__main__":
    main()
