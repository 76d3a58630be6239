"""Demonstrations: the (observation, action) pairs of a driver, recorded and saved as ``.npz``.

Imitation learning starts from an expert's examples (the thesis, chapter 2.2): pairs
(s_t, a_t) of what the expert saw and what it did. The thesis recorded its author racing
7 laps of the first generated track with ML-Agents' demonstration recorder (chapter 3.3.2);
:func:`record_demonstrations` does the same with any driver, by default the scripted
:class:`~tinyrl.envs.race_driver.CentreLineDriver` on ``random1``, so that demonstrations
exist without a human.

The file is a plain ``.npz`` (``observations`` (n, n_features) float32, ``actions``
(n, act_dim) float64, ``track``, ``laps``, ``format``), read back with
``allow_pickle=False``: loading a demonstration runs no code.

>>> demos = record_demonstrations(laps=1)
>>> demos.observations.shape[1], demos.actions.shape[1], demos.laps, demos.track
(16, 2, 1, 'random1')
>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "expert.npz")
>>> demos.save(path)
>>> back = load_demonstrations(path, env=RaceTrack())
>>> bool(np.array_equal(back.actions, demos.actions))
True
"""

from __future__ import annotations

import os
import zipfile
from dataclasses import dataclass

import numpy as np

from tinyrl._checks import check_finite_array, check_int, check_number, fail
from tinyrl.agents.race_metrics import driver_policy
from tinyrl.envs.race_cars import KINDS
from tinyrl.envs.racetrack import RaceTrack, resolve_tracks

__all__ = ["Demonstrations", "record_demonstrations", "load_demonstrations", "check_fits"]

FORMAT = "tinyrl-demonstrations-1"


@dataclass
class Demonstrations:
    """Recorded pairs (s_t, a_t), in the order they were driven.

    Attributes
    ----------
    observations : ndarray of shape (n, n_features), float32
    actions : ndarray of shape (n, act_dim), float64
        The actions the env received (clipped to its bounds).
    track : str
        Where they were recorded ("" if unknown).
    laps : int
        Laps completed while recording.
    """

    observations: np.ndarray
    actions: np.ndarray
    track: str = ""
    laps: int = 0

    def __len__(self):
        return len(self.observations)

    def save(self, path) -> None:
        """Write the pairs to ``path`` (an ``.npz``; numbers and strings only, no pickle)."""
        np.savez(
            path,
            observations=self.observations,
            actions=self.actions,
            track=np.array(self.track),
            laps=np.array(self.laps),
            format=np.array(FORMAT),
        )


def check_fits(name, demos, observation_space, action_space) -> Demonstrations:
    """``demos`` if its pairs fit the spaces; else a ``ValueError`` naming ``name``.

    Observations must be (n, *observation_space.shape), actions (n, *action_space.shape)
    and inside the action space's bounds: a demonstration of another env (CartPole's 4
    numbers for RaceTrack's 16) is refused here, not as a shape error deep in a network.
    """
    if not isinstance(demos, Demonstrations):
        fail(
            name,
            "a Demonstrations (record_demonstrations, load_demonstrations)",
            demos,
            error=TypeError,
        )
    obs_shape, act_shape = tuple(observation_space.shape), tuple(action_space.shape)
    for what, array, shape in (
        ("observations", demos.observations, obs_shape),
        ("actions", demos.actions, act_shape),
    ):
        if array.shape[1:] != shape:
            raise ValueError(
                f"{name}: expected {what} of shape (n, {', '.join(map(str, shape))}) to fit "
                f"the env's {'observation' if what[0] == 'o' else 'action'} space {shape}, "
                f"got {what} of shape {array.shape}"
            )
    if len(demos.observations) == 0 or len(demos.actions) != len(demos.observations):
        fail(
            name,
            "at least one pair, as many actions as observations",
            f"{len(demos.observations)} observations and {len(demos.actions)} actions",
        )
    low, high = np.asarray(action_space.low), np.asarray(action_space.high)
    outside = (demos.actions < low) | (demos.actions > high)
    if outside.any():
        index = tuple(int(i) for i in np.argwhere(outside)[0])
        fail(
            name,
            f"actions inside the action space [{low}, {high}] (first outside at index {index})",
            demos.actions[index],
        )
    return demos


def record_demonstrations(
    driver=None,
    *,
    track="random1",
    laps=7,
    seed=0,
    rays_see=KINDS,
    collide_with=KINDS,
    max_steps=None,
    noise=0.0,
) -> Demonstrations:
    """Drive ``laps`` laps of ``track`` with ``driver`` and record every (s_t, a_t).

    Parameters
    ----------
    driver : agent, callable obs -> action, or object with ``act_env(env)``, optional
        Default: a :class:`~tinyrl.envs.race_driver.CentreLineDriver` (the scripted expert).
        An agent is asked for its greedy action.
    track : str or Track, default "random1" (the thesis's first generated track)
    laps : int, default 7 (the thesis's)
    seed : int
        Seed of the env's reset.
    rays_see, collide_with : tuple of str
        As for :class:`RaceTrack`.
    max_steps : int, optional
        Stop recording after this many steps even if the laps are not done (default
        ``3000 * laps``); ``Demonstrations.laps`` says how many were.
    noise : float >= 0, default 0 (the thesis's plain recording)
        Standard deviation of Gaussian noise added to the action the *env* receives,
        while the pair records the driver's own action (noise injection, Laskey et al.,
        2017, "DART"): the car wanders off the expert's line and the recording shows how
        the expert steers back, the states a clone reaches once it makes an error.

    Returns
    -------
    Demonstrations
        A crash is recorded too (the car restarts at its last checkpoint, as in the race).
    """
    from tinyrl.envs.race_driver import CentreLineDriver

    laps = check_int("laps", laps, low=1)
    max_steps = check_int("max_steps", 3000 * laps if max_steps is None else max_steps, low=1)
    tracks = resolve_tracks(track)
    if len(tracks) != 1:
        fail("track", "one track", track)
    env = RaceTrack(track=tracks[0], rays_see=rays_see, collide_with=collide_with)
    act = driver_policy(CentreLineDriver() if driver is None else driver, env)
    low, high = env.action_space.low.astype(np.float64), env.action_space.high.astype(np.float64)
    noise = check_number("noise", noise, low=0)
    seed = check_int("seed", seed, low=0)
    rng = np.random.default_rng(seed)
    observations, actions = [], []
    obs, _ = env.reset(seed=seed)
    done_laps = 0
    while done_laps < laps and len(actions) < max_steps:
        action = np.clip(np.asarray(act(obs), dtype=np.float64), low, high)  # (act_dim,)
        observations.append(obs)
        actions.append(action)
        if noise:
            action = np.clip(action + noise * rng.standard_normal(action.shape), low, high)
        obs, _, terminated, truncated, info = env.step(action)
        done_laps += bool(info["lap"])
        if terminated or truncated:
            obs, _ = env.reset()  # after a crash: back to the last checkpoint
    return Demonstrations(
        np.array(observations, dtype=np.float32).reshape(len(observations), -1),
        np.array(actions, dtype=np.float64).reshape(len(actions), -1),
        tracks[0].name,
        done_laps,
    )


def load_demonstrations(path, *, env=None) -> Demonstrations:
    """Read a file written by :meth:`Demonstrations.save` (``allow_pickle=False``).

    Parameters
    ----------
    path : str or os.PathLike
    env : environment, optional
        If given, the pairs must fit its observation and action spaces (:func:`check_fits`,
        the error naming ``path``).

    Raises
    ------
    ValueError
        Naming ``path``: not an ``.npz`` of demonstrations, arrays of the wrong shapes or
        with NaN, object arrays (pickles are not loaded), or pairs that do not fit ``env``.
    """
    if not isinstance(path, (str, os.PathLike)):
        fail("path", "a file name", path, error=TypeError)
    arrays = {}
    try:
        data = np.load(path, allow_pickle=False)
        if isinstance(data, np.lib.npyio.NpzFile):  # a .npy holds one array: not ours
            with data:
                arrays = {key: data[key] for key in data.files}
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
        raise ValueError(
            f"path: expected an .npz of demonstrations (numbers only, no pickle), got "
            f"{os.fspath(path)!r}, which numpy cannot read that way: {error}"
        ) from error
    if str(arrays.get("format", "")) != FORMAT:
        fail("path", f"an .npz written by Demonstrations.save (format {FORMAT!r})", os.fspath(path))
    missing = sorted({"observations", "actions", "track", "laps"} - set(arrays))
    if missing:
        fail(
            "path",
            f"the arrays observations, actions, track and laps (missing {missing})",
            os.fspath(path),
        )
    observations = check_finite_array(
        "path: observations", arrays["observations"], shape=(None, None), dtype=np.float32
    )
    actions = check_finite_array("path: actions", arrays["actions"], shape=(None, None))
    if len(actions) != len(observations):
        fail("path", f"as many actions as observations ({len(observations)})", actions.shape)
    demos = Demonstrations(observations, actions, str(arrays["track"]), int(arrays["laps"]))
    if env is not None:
        check_fits("path", demos, env.observation_space, env.action_space)
    return demos
