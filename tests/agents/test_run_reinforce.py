"""The `tinyrl train reinforce Pong-v0` job: points per game, saved files, the command."""

import json

import numpy as np
import pytest

from tinyrl.agents import REINFORCE
from tinyrl.agents.run_reinforce import play_games, points_per_game
from tinyrl.cli import main


def test_points_per_game_from_returns():
    won, lost = points_per_game([-21.0, -5.0, 3.0])
    assert won.tolist() == [0, 16, 21] and lost.tolist() == [21, 21, 18]


def test_the_command(tmp_path, capsys):
    assert main(["train", "reinforce", "Pong-v0", "--steps", "3000", "--quiet",
                 "--out", str(tmp_path)]) == 0  # fmt: skip
    out = capsys.readouterr().out
    assert "REINFORCE on Pong-v0: trained 3,000 moves (" in out
    assert "the opponent is not beaten" in out
    assert (tmp_path / "model.npz").exists()
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["finished"] and result["moves"] > 0 and 0 <= result["eval_fraction"] < 0.5
    agent = REINFORCE.load(tmp_path / "model.npz")
    won, lost = play_games(agent, 2, seed=1, points_to_win=3)
    assert np.all(np.maximum(won, lost) == 3)


@pytest.mark.parametrize("confirm_fraction", [0.55, 0.75])
def test_the_stop_rule_needs_fresh_games_to_confirm_the_training_window(confirm_fraction):
    from tinyrl.agents.run_reinforce import train_reinforce

    easy = {"points_to_win": 1, "opponent_speed": 0.0}  # one-point games, a still opponent
    kwargs = dict(steps=6_000, num_envs=8, frame_shape=(20, 20), window=4, verbose=0)
    run = train_reinforce(
        seed=0, confirm_games=4, confirm_fraction=confirm_fraction, pong_kwargs=easy,
        hidden=(8,), **kwargs,
    )  # fmt: skip
    assert run.confirmations, "the window was never won: the test's env is not easy enough"
    games_between = np.diff([m for m, _ in run.confirmations])
    assert np.all(games_between > 0)
    if run.beaten_at is not None:  # it stopped on a confirmation that won enough
        last = run.confirmations[-1]
        assert run.beaten_at[0] == last[0] and last[1] >= confirm_fraction
    # failed ones did not stop it, even those that won more than half
    assert all(f < confirm_fraction for _, f in run.confirmations[:-1])
    alone = train_reinforce(seed=0, confirm_games=0, pong_kwargs=easy, hidden=(8,), **kwargs)
    assert alone.confirmations == [] and alone.beaten_at is not None  # the window alone


@pytest.mark.parametrize("bad", [0.4, 1.5, float("nan"), "high"])
def test_a_confirm_fraction_outside_half_to_one_names_itself(bad):
    from tinyrl.agents.run_reinforce import train_reinforce

    with pytest.raises((ValueError, TypeError), match="confirm_fraction"):
        train_reinforce(steps=10, confirm_fraction=bad, verbose=0)


def test_the_summary_takes_its_verdict_from_the_evaluation_not_the_stop_rule():
    from tinyrl.agents.history import History
    from tinyrl.agents.run_reinforce import REINFORCERun

    def run(eval_won, eval_lost, stopped=True, beaten_at=(5000, 9.0)):
        won, lost = np.array(eval_won), np.array(eval_lost)
        empty = np.zeros(0)
        return REINFORCERun(
            None, History(), empty, empty, beaten_at, won, lost, 9.0, stopped=stopped
        )

    stopped_but_even = run([21, 17], [19, 21]).summary()  # 38-40: the stop rule was lucky
    assert "stop rule fired after 5,000 moves (9 s)" in stopped_but_even
    assert (
        "trained 0 moves (9 s; the stop rule first passed after 5,000 moves)"
        in run([21], [3], stopped=False).summary()
    )
    assert "(9 s; the stop rule never passed)" in run([21], [3], False, None).summary()
    assert stopped_but_even.endswith("(48.7%): the opponent is not beaten")
    assert run([21, 21], [19, 18]).summary().endswith("(53.2%): the opponent is beaten")


def test_the_learning_rate_decays_over_the_budget_unless_lr_end_is_none():
    from tinyrl._checks import ArgumentTypeError
    from tinyrl.agents.run_reinforce import train_reinforce

    small = dict(steps=1_000, num_envs=4, frame_shape=(16, 16), eval_games=1, verbose=0,
                 pong_kwargs=dict(points_to_win=1), hidden=(8,), batch_moves=200)  # fmt: skip
    decaying = train_reinforce(**small).agent
    assert (decaying.config.lr_end, decaying.config.lr_decay_moves) == (3e-4, 1_000)
    assert 3e-3 > decaying.optimizer.lr > 3e-4
    constant = train_reinforce(lr_end=None, **small).agent
    assert constant.config.lr_decay_moves is None and constant.optimizer.lr == 3e-3
    with pytest.raises(ArgumentTypeError, match="stop_when_beaten: expected"):
        train_reinforce(stop_when_beaten="no", **small)  # a truthy string is not a flag


def test_stopped_says_whether_the_stop_rule_ended_training():
    from tinyrl.agents.run_reinforce import train_reinforce

    easy = dict(steps=3_000, seed=3, num_envs=4, frame_shape=(16, 16), eval_games=1, window=1,
                confirm_games=0, verbose=0, pong_kwargs=dict(points_to_win=1), hidden=(8,),
                batch_moves=200)  # fmt: skip  # seed 3 wins a 1-point game early
    stopped = train_reinforce(stop_when_beaten=True, **easy)
    went_on = train_reinforce(**easy)
    assert stopped.stopped and not went_on.stopped
    assert stopped.beaten_at[0] == went_on.beaten_at[0] == stopped.history.total_steps < 3_000
    assert went_on.history.total_steps == 3_000
    assert f"the stop rule fired after {stopped.beaten_at[0]:,} moves" in stopped.summary()
    assert (
        f"trained 3,000 moves ({went_on.train_time:.0f} s; the stop rule first passed after "
        f"{went_on.beaten_at[0]:,} moves)" in went_on.summary()
    )
