"""The bc / gail / curriculum jobs and `tinyrl train bc|gail|curriculum RaceTrack-v0`, tiny."""

import json

import numpy as np
import pytest

from tinyrl.agents.behavioural_cloning import BehaviouralCloning
from tinyrl.agents.run_imitation import train_imitation
from tinyrl.cli import main


def test_the_bc_job_records_fits_races_and_writes_its_result(tmp_path):
    run = train_imitation("bc", seed=0, out=tmp_path, verbose=0, race_laps=1)
    assert [row["track"] for row in run.races] == ["random1", "track3"]
    assert run.races[0]["laps"] == 1  # the clone drives the track it was shown
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["algorithm"] == "bc" and result["pairs"] > 2000
    assert (tmp_path / "demonstrations.npz").exists()
    clone = BehaviouralCloning.load(tmp_path / "model.npz")
    obs = np.zeros((2, 16)) + 5.0
    np.testing.assert_array_equal(clone.act_batch(obs), run.driver.act_batch(obs))


@pytest.mark.parametrize("algorithm", ["gail", "curriculum"])
def test_the_ppo_based_jobs_run_and_save(algorithm, tmp_path):
    run = train_imitation(
        algorithm, steps=256, num_envs=4, out=tmp_path, verbose=0, race_laps=1, max_lap_steps=100
    )
    assert run.history.total_steps == 256
    assert (tmp_path / "model.npz").exists()
    result = json.loads((tmp_path / "result.json").read_text())
    assert len(result["races"]) == 2
    if algorithm == "curriculum":
        assert result["switches"][0] == [0, 0, 0]  # lesson 0 from the start
    else:
        assert (tmp_path / "demonstrations.npz").exists()


def test_bad_input():
    with pytest.raises(ValueError, match="env_id: expected RaceTrack-v0"):
        train_imitation("gail", "CartPole-v1")
    with pytest.raises(ValueError, match="algorithm: expected"):
        train_imitation("dagger")
    with pytest.raises(ValueError, match="steps: expected None for bc"):
        train_imitation("bc", steps=100)


def test_the_command(tmp_path, capsys, monkeypatch):
    from tinyrl.agents import run_imitation

    race_table = run_imitation.race_table
    monkeypatch.setattr(  # an untrained car's race stops after 100 steps, not 1500
        run_imitation, "race_table", lambda *a, **k: race_table(*a, **{**k, "max_lap_steps": 100})
    )
    with pytest.raises(SystemExit) as exit_:
        main(["train", "gail", "CartPole-v1", "--out", str(tmp_path)])
    assert exit_.value.code == 2
    assert "env_id: expected RaceTrack-v0" in capsys.readouterr().err
    assert main(["train", "bc", "RaceTrack-v0", "--steps", "5", "--quiet"]) == 2
    assert "steps: expected None for bc" in capsys.readouterr().err
    code = main(
        ["train", "curriculum", "RaceTrack-v0", "--steps", "64", "--quiet", "--out", str(tmp_path)]
    )
    assert code == 0
    printed = capsys.readouterr().out
    assert "curriculum trained" in printed and "track3" in printed
    assert np.isfinite(json.loads((tmp_path / "result.json").read_text())["train_time"])
