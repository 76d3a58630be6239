"""Shared pytest set-up: a non-interactive matplotlib backend, FAST mode for notebooks, and
single-threaded BLAS through ``tinyrl.use_single_threaded_blas()`` (tinyrl's small matrices
run faster on one thread). pytest imports this file before any test module, and so before
NumPy loads (``import tinyrl`` does not load it): the helper sets the BLAS thread variables,
which notebook kernels and grader children inherit; a variable already set wins."""

import os

import tinyrl

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TINYRL_FAST", "1")
if tinyrl.use_single_threaded_blas() != "environment":  # a plugin loaded NumPy before us
    for _variable in tinyrl.BLAS_THREAD_VARIABLES:  # still one thread for the children
        os.environ.setdefault(_variable, "1")
