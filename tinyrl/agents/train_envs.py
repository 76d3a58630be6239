"""Which environments each agent of ``tinyrl train`` learns on, and ENV errors in one line.

``tinyrl train ALGORITHM ENV`` checks ENV here before any training starts: an id that no
registry knows gets the closest known id (case-insensitive, :func:`tinyrl.envs.closest_id`)
and the list the agent trains on; an env whose spaces the agent cannot learn on gets the
agent's own message (``DQN needs a Box observation space ...``) and that list too. The
lists come from the registries themselves (each tinyrl env is made once and its spaces
checked), so a newly registered env shows up in ``tinyrl train --help`` by itself.

>>> trainable_ids("dqn")
['CartPole-v0', 'CartPole-v1', 'Highway-v0']
>>> check_env_id("CartPole-v1", "dqn")
'CartPole-v1'

``check_env_id("cartpole-v1", "dqn")`` raises ``ValueError: dqn: no environment
'cartpole-v1'; did you mean CartPole-v1? (dqn trains on CartPole-v0, CartPole-v1,
Highway-v0)``.
"""

from __future__ import annotations

__all__ = ["ALGORITHMS", "trainable_ids", "check_env_id", "help_text"]

ALGORITHMS = ("dqn", "reinforce", "ppo", "bc", "gail", "curriculum")
REINFORCE_ENV = "Pong-v0"  # the job is the talk's: REINFORCE from Pong's pixels
IMITATION = ("bc", "gail", "curriculum")  # tinyrl/agents/run_imitation.py: RaceTrack-v0 only
GYMNASIUM_EXAMPLE = "Pendulum-v1"  # ppo also trains on Gymnasium's own envs


def _space_check(algorithm):
    if algorithm == "ppo":
        from tinyrl.agents.ppo_parts import check_spaces
    else:
        from tinyrl.agents.dqn_inputs import check_spaces
    return check_spaces


def _make(env_id, algorithm):
    if algorithm == "ppo":
        from tinyrl.agents.run_ppo import make_env

        return make_env(env_id)
    from tinyrl.envs import make

    return make(env_id)


def _fits(env, algorithm) -> str | None:
    """None if ``algorithm`` can learn on ``env``'s spaces, else the agent's reason."""
    try:
        _space_check(algorithm)(env.observation_space, env.action_space)
    except (TypeError, ValueError) as error:
        return str(error)
    return None


def trainable_ids(algorithm: str) -> list[str]:
    """The tinyrl env ids ``tinyrl train ALGORITHM`` learns on (ppo: Gymnasium's too), as
    registered now: each env is made once (a few milliseconds each)."""
    from tinyrl.envs import make, registry

    if algorithm == "reinforce":
        return [REINFORCE_ENV]
    if algorithm in IMITATION:
        from tinyrl.agents.run_imitation import ENV_ID

        return [ENV_ID]
    ids = []
    for env_id in sorted(registry):
        env = make(env_id)
        if _fits(env, algorithm) is None:
            ids.append(env_id)
        env.close()
    return ids


def _listing(algorithm) -> str:
    ids = ", ".join(trainable_ids(algorithm))
    if algorithm == "ppo":
        ids += f" and Gymnasium's (e.g. {GYMNASIUM_EXAMPLE})"
    return f"{algorithm} trains on {ids}"


def _known_ids(algorithm) -> list[str] | None:
    """Every id the agent's ``make`` could find; None when it cannot tell (ppo without
    gymnasium: its ``make`` then says what to install)."""
    from tinyrl.envs import registry

    ids = list(registry)
    if algorithm == "ppo":
        try:
            import gymnasium
        except ImportError:
            return None
        ids += list(gymnasium.registry)
    return ids


def check_env_id(env_id: str, algorithm: str) -> str:
    """``env_id`` if ``tinyrl train algorithm`` can train on it, else a one-line ValueError.

    Parameters
    ----------
    env_id : str
        What the user typed, e.g. ``"CartPole-v1"`` (``"tinyrl/"`` prefix allowed).
    algorithm : {"dqn", "reinforce", "ppo", "bc", "gail", "curriculum"}

    Raises
    ------
    ValueError
        Unknown id (with the closest known one), an env the agent cannot learn on, or one
        that cannot be made (a Gymnasium env whose dependency is missing); the message ends
        with the ids the agent trains on.
    """
    from tinyrl.envs.registry import closest_id

    if algorithm == "reinforce":
        if env_id != REINFORCE_ENV:
            raise ValueError(
                f"reinforce: expected {REINFORCE_ENV} (the job trains REINFORCE from Pong's "
                f"pixels), got {env_id}"
            )
        return env_id
    if algorithm in IMITATION:
        from tinyrl.agents import run_imitation

        try:
            return run_imitation.check_env_id(env_id)
        except ValueError as error:
            raise ValueError(f"{algorithm}: {error}") from None
    known = _known_ids(algorithm)
    if known is not None and env_id.removeprefix("tinyrl/") not in known and env_id not in known:
        guess = closest_id(env_id.removeprefix("tinyrl/"), known)
        hint = f"; did you mean {guess}?" if guess else ""
        raise ValueError(f"{algorithm}: no environment {env_id!r}{hint} ({_listing(algorithm)})")
    try:
        env = _make(env_id, algorithm)
    except (TypeError, ValueError, ImportError) as error:
        raise ValueError(f"{algorithm}: {env_id} cannot be made: {error}") from error
    reason = _fits(env, algorithm)
    env.close()
    if reason is not None:
        raise ValueError(f"{reason} ({_listing(algorithm)})")
    return env_id


def help_text() -> str:
    """The lines of ``tinyrl train --help`` that list every agent's environments."""
    return "environments (ENV):\n" + "\n".join(f"  {_listing(a)}" for a in ALGORITHMS)
