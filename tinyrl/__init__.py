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
