"""PPO's rollout buffer: ``buffer_size // num_envs`` vector steps of every copy, in time order.

:class:`Rollout` stores what :meth:`PPO.observe_batch <tinyrl.agents.ppo.PPO.observe_batch>`
receives, as arrays of shape (T, num_envs, ...) that :func:`tinyrl.agents.ppo.gae` reads
column by column. Two things happen on the way in:

- the **time horizon** (the thesis's ``time_horizon``, 64): after that many steps of a copy
  its row is marked truncated, so the GAE trace is cut there and the step bootstraps from
  V(s') (ML-Agents sends trajectories of at most 64 steps to the buffer);
- **reward scaling** (``normalize_rewards``): r / std of the running discounted return
  R <- gamma R + r (reset at each episode end), clipped to +-10, as Gymnasium's
  ``NormalizeReward`` and SB3's ``VecNormalize`` do.
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import fail
from tinyrl.agents.ppo_parts import RunningMeanStd

__all__ = ["Rollout"]


class Rollout:
    """T = buffer_size // num_envs steps of num_envs copies.

    Attributes
    ----------
    raw_obs : ndarray of shape (T, num_envs, n_features)
        Observations as the env gave them (for the normalisation statistics).
    obs, next_obs : ndarray of shape (T, num_envs, n_features)
        As the networks saw them (normalised with the statistics of this rollout).
    actions : ndarray of shape (T, num_envs, act_dim) or (T, num_envs) ints
        The Gaussian sample before clipping, or the action index.
    rewards : ndarray of shape (T, num_envs)
        Scaled if ``normalize_rewards``.
    terminated, truncated : bool ndarray of shape (T, num_envs)
        ``truncated`` also marks the end of each time horizon.
    t : int
        Rows filled so far.
    """

    def __init__(self, num_envs, buffer_size, obs_shape, action_shape, action_dtype, *, dtype,
                 gamma, time_horizon, normalize_rewards):  # fmt: skip
        if buffer_size % num_envs:
            fail("buffer_size", f"a multiple of the number of copies num_envs = {num_envs}",
                 buffer_size)  # fmt: skip
        T, n = buffer_size // num_envs, num_envs
        self.raw_obs = np.zeros((T, n, *obs_shape))
        self.obs = np.zeros((T, n, *obs_shape), dtype)
        self.next_obs = np.zeros_like(self.obs)
        self.actions = np.zeros((T, n, *action_shape), action_dtype)
        self.rewards = np.zeros((T, n))
        self.terminated, self.truncated = np.zeros((T, n), bool), np.zeros((T, n), bool)
        self.t = 0
        self.gamma, self.time_horizon, self.normalize_rewards = (
            gamma,
            time_horizon,
            normalize_rewards,
        )
        self.return_rms = RunningMeanStd(())  # of the discounted return, for reward scaling
        self._age = np.zeros(n, np.int64)  # steps of each copy's current time horizon
        self._return = np.zeros(n)  # each copy's running discounted return

    @property
    def full(self) -> bool:
        return self.t == len(self.rewards)

    def add(self, raw_obs, obs, next_obs, actions, rewards, terminated, truncated) -> None:
        """Store one vector step in row ``t`` (rows of shape (num_envs, ...))."""
        t = self.t
        self.raw_obs[t], self.obs[t], self.next_obs[t] = raw_obs, obs, next_obs
        self.actions[t] = actions
        self.rewards[t] = self.scale(rewards, terminated | truncated)
        self._age += 1
        cut = (
            np.zeros_like(terminated)
            if self.time_horizon is None
            else self._age >= self.time_horizon
        )
        self.terminated[t], self.truncated[t] = terminated, (truncated | cut) & ~terminated
        self._age[terminated | truncated | cut] = 0
        self.t += 1

    def scale(self, rewards, done):
        """r / std of the running discounted return, if ``normalize_rewards``; else r."""
        if not self.normalize_rewards:
            return rewards
        self._return = self._return * self.gamma + rewards
        self.return_rms.update(self._return)
        self._return[done] = 0.0
        return np.clip(rewards / np.sqrt(self.return_rms.var + 1e-8), -10.0, 10.0)
