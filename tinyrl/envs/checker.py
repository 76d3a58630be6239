"""``check_env``: does an environment keep the Gymnasium API? (No gymnasium needed.)

>>> from tinyrl.envs import make
>>> check_env(make("GridWorld-v0"))          # returns None, or raises EnvCheckError
"""

from __future__ import annotations

import numbers

import numpy as np

from tinyrl._checks import check_int

__all__ = ["check_env", "EnvCheckError"]


class EnvCheckError(AssertionError):
    """An environment broke the API; the message says how."""


def _require(condition, message):
    if not condition:
        raise EnvCheckError(message)


def _require_value_error(step, action, what):
    """``step(action)`` must raise ValueError; ``what`` describes the situation."""
    try:
        step(action)
    except ValueError:
        return
    except Exception as error:
        raise EnvCheckError(
            f"{what} must raise ValueError, got {type(error).__name__}: {error}"
        ) from error
    raise EnvCheckError(f"{what} must raise ValueError, but the step went through")


def _rollout(env, seed, actions):
    """Observations and rewards of ``reset(seed)`` then ``actions`` (stops at the episode end)."""
    obs, info = env.reset(seed=seed)
    trace = [obs]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        trace += [obs, reward, terminated, truncated]
        if terminated or truncated:
            break
    return trace


def _same(a, b) -> bool:
    return len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))


def check_env(env, *, seed: int = 0, n_steps: int = 50, strict: bool = True) -> None:
    """Check an env against the Gymnasium 1.x API that tinyrl relies on.

    Checks: spaces with ``sample``/``contains``; ``reset`` returns ``(obs, info)`` and
    ``step`` returns ``(obs, float reward, bool terminated, bool truncated, dict info)``
    with observations in ``observation_space`` and a fresh array each call; the same seed
    and actions give the same episode; the seed changes ``np_random``; ``render()``
    returns a str for ``"ansi"`` and an (H, W, 3) uint8 array for ``"rgb_array"``. With
    ``strict`` (tinyrl's own rules): an action outside the space raises ``ValueError``,
    and so does a step after the episode ended.

    Parameters
    ----------
    env : Env
        A tinyrl or gymnasium env.
    seed : int, default 0
        Seed of the episodes and of the random actions.
    n_steps : int, default 50
        Length of the episodes checked.
    strict : bool, default True

    Raises
    ------
    EnvCheckError
        The first rule broken, named in the message.
    """
    seed, n_steps = check_int("seed", seed, low=0), check_int("n_steps", n_steps, low=1)
    for name in ("action_space", "observation_space"):
        space = getattr(env, name, None)
        _require(
            space is not None and hasattr(space, "sample") and hasattr(space, "contains"),
            f"env.{name} must be a space with sample() and contains(), got {space!r}",
        )
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(n_steps)]

    result = env.reset(seed=seed)
    _require(
        isinstance(result, tuple) and len(result) == 2 and isinstance(result[1], dict),
        f"reset() must return (obs, info) with info a dict, got {result!r:.200}",
    )
    first = result[0]
    _require(
        env.observation_space.contains(first),
        f"reset() returned {first!r:.200}, not in observation_space {env.observation_space}",
    )

    previous = first
    for t, action in enumerate(actions):
        result = env.step(action)
        _require(
            isinstance(result, tuple) and len(result) == 5,
            f"step() must return (obs, reward, terminated, truncated, info), got {result!r:.200}",
        )
        obs, reward, terminated, truncated, info = result
        _require(
            env.observation_space.contains(obs),
            f"step {t}: observation {obs!r:.200} is not in observation_space "
            f"{env.observation_space}",
        )
        _require(
            isinstance(reward, numbers.Real) and not isinstance(reward, bool),
            f"step {t}: reward must be a real number, got {reward!r} ({type(reward).__name__})",
        )
        for name, flag in (("terminated", terminated), ("truncated", truncated)):
            _require(
                isinstance(flag, (bool, np.bool_)), f"step {t}: {name} must be a bool, got {flag!r}"
            )
        _require(
            isinstance(info, dict), f"step {t}: info must be a dict, got {type(info).__name__}"
        )
        _require(
            not isinstance(obs, np.ndarray) or obs is not previous,
            f"step {t}: returned the same observation array object as the call before "
            "(return a fresh array each call)",
        )
        previous = obs
        if terminated or truncated:
            if strict:
                _require_value_error(
                    env.step, action, "a step after the episode ended (ResetNeeded)"
                )
            break

    _require(
        _same(_rollout(env, seed, actions), _rollout(env, seed, actions)),
        f"two episodes with reset(seed={seed}) and the same actions differ",
    )
    env.reset(seed=seed)
    state = env.unwrapped.np_random.bit_generator.state
    env.reset(seed=seed + 1)
    _require(
        env.unwrapped.np_random.bit_generator.state != state,
        "reset(seed=s) must reseed np_random: seeds s and s + 1 gave the same generator state",
    )

    if strict and hasattr(env.action_space, "n"):
        env.reset(seed=seed)
        bad = env.action_space.n + getattr(env.action_space, "start", 0)
        _require_value_error(env.step, bad, f"step({bad}) with action_space {env.action_space}")

    mode = env.render_mode
    if mode is not None:
        env.reset(seed=seed)
        frame = env.render()
        if mode == "ansi":
            _require(
                isinstance(frame, str),
                f"render() in mode 'ansi' must return a str, got {type(frame).__name__}",
            )
        elif mode == "rgb_array":
            _require(
                isinstance(frame, np.ndarray)
                and frame.dtype == np.uint8
                and frame.ndim == 3
                and frame.shape[2] == 3,
                f"render() in mode 'rgb_array' must return an (H, W, 3) uint8 array, "
                f"got {frame!r:.100}",
            )
