"""One conformance check over every registered env: tinyrl's check_env and gymnasium's."""

import pytest

from tinyrl.envs import check_env, make, registry


def _cases():
    for env_id in sorted(registry):
        for mode in [None] + list(make(env_id).metadata["render_modes"]):
            yield pytest.param(env_id, mode, id=f"{env_id}-{mode}")


@pytest.mark.filterwarnings("ignore:.*Box observation space:UserWarning")  # CartPole's inf bounds
@pytest.mark.filterwarnings("ignore:.*is out of date:DeprecationWarning")  # CartPole-v0
@pytest.mark.parametrize("env_id, render_mode", list(_cases()))
def test_registered_env_conforms(env_id, render_mode):
    env = make(env_id, render_mode=render_mode)
    check_env(env)  # wrapped, as users get it from make
    check_env(env.unwrapped)
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env as gymnasium_check_env

    import tinyrl.gym  # registers tinyrl/<id>

    gymnasium.register_envs(tinyrl.gym)

    adapted = gymnasium.make("tinyrl/" + env_id, render_mode=render_mode)
    gymnasium_check_env(adapted.unwrapped, skip_render_check=render_mode is None)
    assert adapted.spec.max_episode_steps == registry[env_id].max_episode_steps
