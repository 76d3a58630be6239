"""tinyrl: a pure-NumPy reinforcement-learning library for teaching.

Subpackages, each importable on its own (``from tinyrl.nn import MLP``):

- ``tinyrl.nn``      perceptrons, layers, losses, MLP, backprop, optimisers, data sets
- ``tinyrl.mdp``     tabular MDPs, value iteration, policy evaluation and iteration
- ``tinyrl.envs``    Gymnasium-API environments (GridWorld, CartPole), wrappers, vector envs
- ``tinyrl.agents``  exploration, tabular Q-learning and SARSA, replay buffer, DQN, training loop
- ``tinyrl.plot``    value and policy grids, learning curves, weight images, animations
- ``tinyrl.grading`` the autograder for the exercise notebooks
"""

__version__ = "0.1.0"


def _prefer_single_threaded_blas():
    """Ask BLAS for one thread, unless the user chose, or NumPy is already loaded.

    tinyrl's networks are small (a DQN's 4-128-128-2 at batch 64): a multi-threaded BLAS
    only adds hand-over costs there, and on a busy machine its spinning threads made one
    64x128 @ 128x128 product 6x slower (384 us against 60 us, 2 cores) and a DQN run 7x
    slower. The variables are read once, when NumPy loads, so this only works when tinyrl
    is imported first; ``OPENBLAS_NUM_THREADS=4 python ...`` overrides it.
    """
    import os
    import sys

    if "numpy" not in sys.modules:
        for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(variable, "1")


_prefer_single_threaded_blas()


def _register_with_gymnasium():
    """Register tinyrl's envs in gymnasium as ``tinyrl/<id>`` (see :mod:`tinyrl.envs.interop`).

    Gymnasium 1.x has no plugin entry points, so importing tinyrl does it. To keep
    ``import tinyrl`` cheap, gymnasium is not imported here: if it is already imported the
    envs are registered now, otherwise right after gymnasium's own import finishes (a
    one-shot import hook). Without gymnasium installed, nothing happens.
    """
    import importlib.util
    import sys

    def register():
        interop = sys.modules.get("tinyrl.envs.interop")
        if interop is not None and not hasattr(interop, "register_gymnasium_envs"):
            return                   # interop itself is importing gymnasium; it registers at its end
        try:
            from tinyrl.envs.interop import register_gymnasium_envs
            register_gymnasium_envs()
        except Exception as error:   # never break `import gymnasium` because of tinyrl
            import warnings
            warnings.warn(f"tinyrl: could not register its envs with gymnasium: {error!r}")

    if "gymnasium" in sys.modules:
        register()
        return

    class RegisterAfterImport:                      # a meta-path finder used once
        @staticmethod
        def find_spec(name, path=None, target=None):
            if name != "gymnasium":
                return None
            sys.meta_path.remove(RegisterAfterImport)
            spec = importlib.util.find_spec(name)   # found by the normal finders
            if spec is not None and spec.loader is not None:
                exec_module = spec.loader.exec_module

                def exec_then_register(module):
                    exec_module(module)
                    register()
                spec.loader.exec_module = exec_then_register
            return spec

    if importlib.util.find_spec("gymnasium") is not None:
        sys.meta_path.insert(0, RegisterAfterImport)


_register_with_gymnasium()
