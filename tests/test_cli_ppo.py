"""``tinyrl train ppo ENV``: gymnasium's Pendulum and tinyrl's RaceTrack, files, bad ENV."""

import re

import numpy as np
import pytest

from tinyrl.agents import PPO, PPOConfig
from tinyrl.cli import main


def test_train_ppo_pendulum_writes_model_and_curve(tmp_path, capsys):
    pytest.importorskip("gymnasium")
    assert main(["train", "ppo", "Pendulum-v1", "--steps", "800", "--quiet", "--out",
                 str(tmp_path)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "Pendulum-v1: PPO mean return" in out and " steps of 4 copies, " in out
    assert re.search(r"updates, \d+ s; the evaluation \d+ s\)", out)
    assert (tmp_path / "learning_curve.png").stat().st_size > 1000
    agent = PPO.load(tmp_path / "model.npz")
    assert agent.steps == 800 and not agent.spec.discrete


def test_train_ppo_racetrack_uses_its_preset_and_the_batched_env(tmp_path):
    from tinyrl.agents import train_ppo

    kwargs = {"track": "seen", "max_episode_steps": 20}  # short episodes: a quick test
    run = train_ppo("RaceTrack-v0", steps=480, verbose=0, final_episodes=1, env_kwargs=kwargs,
                    out=tmp_path)  # fmt: skip
    agent = PPO.load(run.model_path)
    assert agent.config == PPOConfig(total_steps=480)
    assert agent.steps == 480 and run.agent.num_envs == 16 and run.history.episodes >= 16
    action = agent.act(np.full(16, 20.0, dtype=np.float32), explore=False)
    assert action.shape == (2,) and np.all(np.abs(action) <= 1)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["train", "ppo", "GridWorld-v0"], "ENV: PPO needs a Box observation space"),
        (["train", "ppo", "NoSuchEnv-v9"], "ENV: ppo: no environment 'NoSuchEnv-v9'"),
        (["train", "dqn", "Pendulum-v1"], "ENV: dqn: no environment 'Pendulum-v1'"),
    ],
)
def test_bad_env_for_the_algorithm_is_one_line_and_exit_code_2(argv, message, capsys):
    pytest.importorskip("gymnasium")
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_pendulum_keeps_the_checkpoint_best_on_validation_starts(monkeypatch, tmp_path):
    pytest.importorskip("gymnasium")
    from tinyrl.agents import evaluate, run_ppo

    monkeypatch.setitem(run_ppo.SELECTION, "Pendulum-v1", (800, 0, 2))  # a small version
    runs = {}
    for keep_best in (True, False):
        runs[keep_best] = run_ppo.train_ppo(
            "Pendulum-v1",
            steps=4_000,
            seed=0,
            verbose=0,
            final_episodes=2,
            keep_best=keep_best,
            buffer_size=512,
            out=tmp_path / str(keep_best),
        )
    kept, last = runs[True], runs[False]
    assert last.checkpoints is None and "kept" not in last.summary("Pendulum-v1")
    np.testing.assert_array_equal(kept.history.returns, last.history.returns)  # scoring is inert
    keep = kept.checkpoints
    assert len(keep.scores) == 5 and keep.best_score == max(s for _, s in keep.scores)
    assert f"checkpoint of {keep.best_steps:,} steps, best of 5" in kept.summary("Pendulum-v1")
    again = evaluate(run_ppo.make_env("Pendulum-v1"), kept.agent, n_episodes=2, seed=0 + 3000)
    assert again.mean == keep.best_score  # weights, log sigma and obs statistics all came back
    saved = PPO.load(kept.model_path)  # the file holds the kept network, not the last
    assert evaluate(run_ppo.make_env("Pendulum-v1"), saved, 2, seed=3000).mean == keep.best_score
    assert keep.best_steps < keep.scores[-1][0]  # at this seed an earlier network than the last
    assert kept.evaluation.mean != last.evaluation.mean


def test_keep_best_is_a_flag_and_without_a_checkpoint_the_last_network_stays():
    pytest.importorskip("gymnasium")
    from tinyrl._checks import ArgumentTypeError
    from tinyrl.agents import run_ppo

    with pytest.raises(ArgumentTypeError, match="keep_best: expected"):
        run_ppo.train_ppo("Pendulum-v1", steps=800, verbose=0, keep_best="no")  # truthy
    short = dict(steps=800, seed=0, verbose=0, final_episodes=1)  # below SELECTION's start
    kept, last = (run_ppo.train_ppo("Pendulum-v1", keep_best=k, **short) for k in (True, False))
    assert kept.checkpoints.scores == [] and kept.checkpoints.best_steps is None
    np.testing.assert_array_equal(kept.agent.theta, last.agent.theta)
    assert kept.summary("Pendulum-v1").endswith("s)")  # no "the network kept is ..."
    other = run_ppo.train_ppo("CartPole-v1", steps=400, verbose=0, final_episodes=1)
    assert other.checkpoints is None  # not in SELECTION: keep_best=True changes nothing
