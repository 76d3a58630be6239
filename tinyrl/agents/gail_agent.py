"""GAIL: PPO whose reward is the env's plus the discriminator's (the thesis's CAIL car).

A batch agent (``act_batch`` / ``observe_batch``, driven by ``train_vector``) that wraps a
:class:`~tinyrl.agents.ppo.PPO` and a :class:`~tinyrl.agents.gail.Discriminator`:

    each vector step:   r_t = extrinsic_strength * r_env + r_GAIL(s_t, a_t)    (to PPO)
    each PPO update:    the discriminator takes ``epochs`` passes over the rollout's pairs,
                        each minibatch of policy pairs beside as many expert pairs

r_GAIL uses the discriminator as it was after the previous update (it is fixed during a
rollout, as when ML-Agents scores a trajectory before updating). The thesis gives both
reward signals gamma 0.99; here one value network learns their sum, which is the same
return when the gammas are equal (a :class:`GAILConfig` with another gamma is refused).

>>> from tinyrl.agents.demonstrations import record_demonstrations
>>> from tinyrl.envs import VectorRaceTrack
>>> envs = VectorRaceTrack(2)
>>> demos = record_demonstrations(laps=1)
>>> agent = GAIL(envs.single_observation_space, envs.single_action_space, demos, seed=0)
>>> agent.ppo.config.beta, agent.ppo.config.normalize_obs, agent.gail.strength
(0.005, False, 0.2)
"""

from __future__ import annotations

import numpy as np

from tinyrl._checks import ArgumentTypeError, check_finite_array, check_int, check_reward, fail
from tinyrl.agents.demonstrations import check_fits
from tinyrl.agents.gail import Discriminator, GAILConfig, gail_reward
from tinyrl.agents.ppo import PPO
from tinyrl.agents.ppo_config import PPOConfig
from tinyrl.agents.ppo_parts import check_spaces

__all__ = ["GAIL"]


class GAIL:
    """Generative adversarial imitation beside the extrinsic reward, on PPO.

    Parameters
    ----------
    observation_space : Box of shape (n_features,)
    action_space : Box of shape (act_dim,)
    demonstrations : Demonstrations
        The expert's pairs (:func:`~tinyrl.agents.demonstrations.record_demonstrations`);
        they must fit the spaces.
    config : PPOConfig, optional
        Default :meth:`PPOConfig.thesis_gail` (the thesis's CAIL: beta 5e-3, no input
        normalisation, otherwise its PPO preset).
    gail : GAILConfig, optional
        Default :meth:`GAILConfig.thesis` (strength 0.2, extrinsic 1.0, gamma 0.99).
    seed : int, optional
        Seeds PPO, the discriminator's weights and the expert minibatches.

    Attributes
    ----------
    ppo : PPO
    discriminator : Discriminator
        Its inputs are the pairs mapped from the spaces' bounds to [-1, 1] (ray readings
        0..20 and actions -1..1 weigh alike). Not the demonstrations' mean and std: the
        expert's throttle varies by 0.06, so a policy's throttle of 0 would sit 17 standard
        deviations out, and a ReLU discriminator learnt nothing from such pairs in a
        trial (its policy estimate stayed above its expert estimate).

    ``save(path)`` / ``GAIL.load(path)`` keep a run in one ``.npz`` (no pickle) from which it
    resumes bit for bit (:mod:`tinyrl.agents.gail_files`).
    """

    def __init__(
        self, observation_space, action_space, demonstrations, *, config=None, gail=None, seed=None
    ):
        config = PPOConfig.thesis_gail() if config is None else config
        gail = GAILConfig.thesis() if gail is None else gail
        if not isinstance(config, PPOConfig):
            fail("config", "a PPOConfig or None", config, error=ArgumentTypeError)
        if not isinstance(gail, GAILConfig):
            fail("gail", "a GAILConfig or None", gail, error=ArgumentTypeError)
        if gail.gamma != config.gamma:
            fail(
                "gail",
                f"gamma equal to the PPO config's gamma {config.gamma} (one value "
                f"network learns the sum of both rewards)",
                gail.gamma,
            )
        obs_shape, spec = check_spaces(observation_space, action_space)
        if spec.discrete:
            raise TypeError(
                f"action_space: expected a Box (GAIL's pairs hold continuous "
                f"actions), got {action_space!r}"
            )
        self.demos = check_fits("demonstrations", demonstrations, observation_space, action_space)
        self.gail, self.seed = gail, check_int("seed", seed, low=0, allow_none=True)
        ppo_seed, d_seed, sample_seed = np.random.SeedSequence(self.seed).spawn(3)
        self.ppo = PPO(
            observation_space,
            action_space,
            config=config,
            seed=int(np.random.default_rng(ppo_seed).integers(2**31)),
        )
        self.expert_obs = self.demos.observations.astype(np.float64)  # (n_E, n_features)
        self.expert_actions = self.demos.actions  # (n_E, act_dim)
        low = np.concatenate([observation_space.low, action_space.low]).astype(np.float64)
        high = np.concatenate([observation_space.high, action_space.high]).astype(np.float64)
        bounded = np.isfinite(low) & np.isfinite(high) & (high > low)
        self.discriminator = Discriminator(
            obs_shape[0],
            spec.size,
            hidden=(gail.encoding_size,) * gail.num_layers,
            lr=gail.lr,
            scale=(
                np.where(bounded, (low + high) / 2, 0.0),
                np.where(bounded, (high - low) / 2, 1.0),
            ),
            seed=int(np.random.default_rng(d_seed).integers(2**31)),
        )
        self.rng = np.random.default_rng(sample_seed)
        self.obs_shape, self.act_dim = obs_shape, spec.size
        self._pairs = []  # the rollout's (obs, actions) since the last update
        self._reward_sum, self._reward_count = 0.0, 0

    @property
    def steps(self) -> int:
        return self.ppo.steps

    @property
    def updates(self) -> int:
        return self.ppo.updates

    def act_batch(self, obs, explore: bool = True):
        """PPO's actions (num_envs, act_dim)."""
        return self.ppo.act_batch(obs, explore)

    def act(self, obs, explore: bool = True):
        """PPO's action for one observation (n_features,)."""
        return self.ppo.act(obs, explore)

    def reward(self, obs, actions):
        """r_GAIL = strength * -log(1 - D(s, a)): obs (n, n_features), actions (n, act_dim)."""
        return gail_reward(self.discriminator.probability(obs, actions), self.gail.strength)

    def observe(self, obs, action, reward, next_obs, terminated, truncated) -> dict:
        """One transition as a batch of one (:meth:`observe_batch`)."""
        return self.observe_batch(
            np.asarray(obs)[None],
            np.asarray(action)[None],
            np.array([check_reward(reward)]),
            np.asarray(next_obs)[None],
            np.array([terminated]),
            np.array([truncated]),
        )

    def observe_batch(self, obs, actions, rewards, next_obs, terminated, truncated) -> dict:
        """Add r_GAIL to the env's rewards and pass the step to PPO; after its update, train
        the discriminator. Returns ``{}`` or PPO's scalars with ``gail_reward`` (mean per
        step over the rollout), ``gail_expert_estimate``, ``gail_policy_estimate`` and
        ``discriminator_loss`` (means over the discriminator's steps)."""
        pair_obs = check_finite_array("obs", obs, shape=(None, *self.obs_shape))
        n = len(pair_obs)
        pair_actions = check_finite_array("actions", actions, shape=(n, self.act_dim))
        extrinsic = check_finite_array("rewards", rewards, shape=(n,))
        r_gail = self.reward(pair_obs, pair_actions)  # (n,)
        total = self.gail.extrinsic_strength * extrinsic + r_gail
        self._pairs.append((pair_obs, pair_actions))  # the update below learns from it too
        try:
            logs = self.ppo.observe_batch(obs, actions, total, next_obs, terminated, truncated)
        except (TypeError, ValueError):  # PPO refused the step: it is not part of the rollout
            self._pairs.pop()
            raise
        self._reward_sum += float(r_gail.sum())
        self._reward_count += n
        if not logs:
            return {}
        logs["gail_reward"] = self._reward_sum / self._reward_count
        self._reward_sum, self._reward_count = 0.0, 0
        return {**logs, **self.update_discriminator()}

    def update_discriminator(self) -> dict:
        """``epochs`` passes over the stored policy pairs in minibatches of ``batch_size``
        (at most all of them), each with as many expert pairs drawn at random."""
        policy_obs = np.vstack([p[0] for p in self._pairs])  # (n_pi, n_features)
        policy_actions = np.vstack([p[1] for p in self._pairs])  # (n_pi, act_dim)
        self._pairs = []
        n = len(policy_obs)
        b = min(self.gail.batch_size, n)
        sums = {"discriminator_loss": 0.0, "expert_estimate": 0.0, "policy_estimate": 0.0}
        count = 0
        for _ in range(self.gail.epochs):
            order = self.rng.permutation(n)
            for start in range(0, n - b + 1, b):  # whole minibatches only
                idx = order[start : start + b]
                e = self.rng.integers(len(self.expert_obs), size=b)
                logs = self.discriminator.train_step(
                    self.expert_obs[e], self.expert_actions[e], policy_obs[idx], policy_actions[idx]
                )
                for key in sums:
                    sums[key] += logs[key]
                count += 1
        return {
            "discriminator_loss": sums["discriminator_loss"] / count,
            "gail_expert_estimate": sums["expert_estimate"] / count,
            "gail_policy_estimate": sums["policy_estimate"] / count,
        }

    # -- files ----------------------------------------------------------------------------
    def save(self, path) -> None:
        """Write the policy, critic, discriminator, expert pairs, optimiser and generator
        states and configs to ``path`` (``.npz``, no pickle; :mod:`tinyrl.agents.gail_files`)."""
        from tinyrl.agents import gail_files

        gail_files.save(self, path)

    @classmethod
    def load(cls, path) -> GAIL:
        """A GAIL saved by :meth:`save`, ready to act or to go on training; any other file
        (a PPO's, a clone's, not an ``.npz``) is a ``ValueError`` naming ``path``."""
        from tinyrl.agents import gail_files

        return gail_files.load(cls, path)
