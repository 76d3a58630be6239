"""Shared pytest set-up: a non-interactive matplotlib backend, FAST mode for notebooks, and
single-threaded BLAS (set before NumPy loads; notebook kernels and grader children inherit it:
tinyrl's small matrices run faster on one thread, see ``tinyrl.use_single_threaded_blas``,
which sets the same variables; importing tinyrl sets none)."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TINYRL_FAST", "1")
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")
