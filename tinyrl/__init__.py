"""tinyrl: a pure-NumPy reinforcement-learning library for teaching.

Subpackages, each importable on its own (``from tinyrl.nn import MLP``):

- ``tinyrl.nn``      perceptrons, layers, losses, MLP, backprop, optimisers, data sets
- ``tinyrl.mdp``     tabular MDPs, value iteration, policy evaluation and iteration
- ``tinyrl.envs``    Gymnasium-API environments (GridWorld, CartPole), wrappers, vector envs
- ``tinyrl.agents``  exploration, tabular Q-learning and SARSA, replay buffer, DQN, training loop
- ``tinyrl.plot``    value and policy grids, learning curves, weight images, animations
- ``tinyrl.grading`` the autograder for the exercise notebooks
- ``tinyrl.gym``     the Gymnasium plugin: importing it registers ``tinyrl/<Name>-vN``

Importing tinyrl, or any of these but ``tinyrl.gym``, changes nothing outside tinyrl: no
environment variable, no import hook, no registration in another library. Two things are
asked for explicitly instead: :func:`use_single_threaded_blas`, and ``import tinyrl.gym``.
"""

import os
import sys

__version__ = "0.1.0"
__all__ = ["use_single_threaded_blas"]

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def use_single_threaded_blas() -> str:
    """Ask NumPy's BLAS for one thread: call it first thing, before NumPy is imported.

    tinyrl's networks are small (a DQN's 4-128-128-2 at batch 64): a multi-threaded BLAS
    only adds hand-over costs there, and on a busy machine its spinning threads made one
    64x128 @ 128x128 product 6x slower (384 us against 60 us, 2 cores) and a DQN run 7x
    slower. ``tinyrl train``, the benchmarks and the tests call this; a script or notebook
    that trains a DQN calls it in its first lines::

        import tinyrl
        tinyrl.use_single_threaded_blas()      # before numpy, matplotlib, pandas, ...
        import numpy as np

    Returns
    -------
    str
        How it was done:

        - ``"environment"``: NumPy was not loaded yet, so ``OPENBLAS_NUM_THREADS``,
          ``OMP_NUM_THREADS`` and ``MKL_NUM_THREADS`` are set to ``"1"`` (BLAS reads them
          once, when NumPy loads; child processes inherit them). A variable that is already
          set is left alone, so ``OPENBLAS_NUM_THREADS=4 tinyrl train ...`` still wins.
        - ``"threadpoolctl"``: NumPy was loaded, and threadpoolctl (installed) limited its
          BLAS to one thread for the rest of the process.
        - ``"unchanged"``: NumPy was loaded and threadpoolctl is not installed; nothing
          could be done, and a ``RuntimeWarning`` says so.
    """
    if "numpy" not in sys.modules:
        for variable in BLAS_THREAD_VARIABLES:
            os.environ.setdefault(variable, "1")
        return "environment"
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        import warnings

        warnings.warn(
            "use_single_threaded_blas: NumPy is already imported, so its BLAS keeps "
            "its threads; call it before importing numpy (or matplotlib), or "
            "pip install threadpoolctl",
            RuntimeWarning,
            stacklevel=2,
        )
        return "unchanged"
    threadpool_limits(limits=1, user_api="blas")
    return "threadpoolctl"
