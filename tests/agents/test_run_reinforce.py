"""The `tinyrl train reinforce Pong-v0` job: points per game, saved files, the command."""

import json

import numpy as np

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
    assert "REINFORCE on Pong-v0: did not beat the opponent in 3,000 moves" in out
    assert (tmp_path / "model.npz").exists()
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["finished"] and result["moves"] > 0 and 0 <= result["eval_fraction"] < 0.5
    agent = REINFORCE.load(tmp_path / "model.npz")
    won, lost = play_games(agent, 2, seed=1, points_to_win=3)
    assert np.all(np.maximum(won, lost) == 3)
