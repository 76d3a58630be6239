"""Agents that learn from interaction, and the training loop they share.

- ``schedules``    constant, linear, exponential and the tutorial's log decay
- ``exploration``  epsilon-greedy and Boltzmann (softmax) action selection
- ``tabular``      Q-learning, SARSA and Expected SARSA on a Q-table (``q_learning_update``,
                   ``sarsa_update``, ``expected_sarsa_update`` first, then the agents)
- ``tabular_runs`` N of those learners at once in one NumPy batch (seed and alpha sweeps)
- ``training``     ``train`` / ``evaluate`` and the agent protocol (see its docstring)
- ``history``      what they return: ``History``, ``Evaluation``, ``EpisodeEnd`` (callbacks)
- ``checkpoints``  ``KeepBest``: a callback that keeps the best-scoring network of a run
- ``replay``       the replay memory of DQN: a ring buffer with seeded uniform sampling
- ``dqn``          deep Q-learning on a tinyrl.nn MLP, with a target network (``td_target``,
                   ``double_td_target``, ``q_loss_gradient`` first, then the agent)
- ``dqn_config``   ``DQNConfig``, its hyper-parameters (``DQNConfig.lecture()``: the lecture's)
- ``dqn_files``    ``DQN.save`` / ``DQN.load``'s ``.npz`` format
- ``dqn_inputs``   DQN's checks of its observation and action spaces
- ``run``          ``train_dqn``: the job of ``tinyrl train dqn CartPole-v1``
- ``vector_training`` ``train_vector`` / ``make_vector_env``: batch agents on vector envs
- ``reinforce``    policy gradients from pixels (``discounted_returns``, ``normalise_returns``,
                   ``policy_gradient_loss`` first, then the agent); ``reinforce_config``
- ``ppo``          PPO with GAE (``gae``, ``clipped_surrogate`` and its gradient, the Gaussian
                   and categorical log-probabilities first, then the agent); ``ppo_config``
                   (``PPOConfig.thesis()``), ``ppo_parts``, ``ppo_files``; ``run_ppo``:
                   ``train_ppo``, the job of ``tinyrl train ppo Pendulum-v1``
- ``demonstrations`` recorded (observation, action) pairs of a driver, as ``.npz``
- ``behavioural_cloning`` ``BehaviouralCloning`` (``bc_loss`` first): regression on them
- ``gail``         the discriminator's loss and the GAIL reward, ``Discriminator``,
                   ``GAILConfig``; ``gail_agent``: ``GAIL``, PPO with the GAIL reward
- ``curriculum``   ``Curriculum``: lessons switched on a smoothed measure (``smooth``,
                   ``next_lesson`` first), a ``train_vector`` callback
"""

from tinyrl.agents.behavioural_cloning import BehaviouralCloning
from tinyrl.agents.checkpoints import KeepBest
from tinyrl.agents.curriculum import Curriculum
from tinyrl.agents.demonstrations import Demonstrations, load_demonstrations, record_demonstrations
from tinyrl.agents.dqn import DQN, DQNConfig
from tinyrl.agents.exploration import Boltzmann, EpsilonGreedy
from tinyrl.agents.gail import GAILConfig
from tinyrl.agents.gail_agent import GAIL
from tinyrl.agents.ppo import PPO, PPOConfig
from tinyrl.agents.reinforce import REINFORCE, REINFORCEConfig
from tinyrl.agents.replay import Batch, ReplayBuffer
from tinyrl.agents.run import DQNRun, train_dqn
from tinyrl.agents.run_ppo import PPORun, train_ppo
from tinyrl.agents.schedules import Constant, Exponential, Linear, LogDecay, Polynomial, Schedule
from tinyrl.agents.tabular import ExpectedSarsa, QLearning, Sarsa, TabularAgent
from tinyrl.agents.training import EpisodeEnd, Evaluation, History, as_policy, evaluate, train
from tinyrl.agents.vector_training import make_vector_env, train_vector

__all__ = [
    "Boltzmann",
    "EpsilonGreedy",
    "Constant",
    "Exponential",
    "Linear",
    "LogDecay",
    "Polynomial",
    "Schedule",
    "ExpectedSarsa",
    "QLearning",
    "Sarsa",
    "TabularAgent",
    "EpisodeEnd",
    "KeepBest",
    "Evaluation",
    "History",
    "as_policy",
    "evaluate",
    "train",
    "Batch",
    "ReplayBuffer",
    "DQN",
    "DQNConfig",
    "DQNRun",
    "train_dqn",
    "make_vector_env",
    "train_vector",
    "REINFORCE",
    "REINFORCEConfig",
    "PPO",
    "PPOConfig",
    "PPORun",
    "train_ppo",
    "Demonstrations",
    "load_demonstrations",
    "record_demonstrations",
    "BehaviouralCloning",
    "GAIL",
    "GAILConfig",
    "Curriculum",
]
