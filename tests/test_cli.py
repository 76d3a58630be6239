"""The ``tinyrl`` command: one table of subcommands, and one BLAS thread for its runs."""

import os
import re
import subprocess
import sys

import pytest

import tinyrl
from tinyrl.cli import SUBCOMMANDS, build_parser, main


def test_every_subcommand_of_the_table_is_in_the_help_in_its_order(capsys):
    assert main([]) == 2  # no command: the help, exit code 2
    help_text = capsys.readouterr().out
    positions = [re.search(rf"^ +{c.name}\b", help_text, re.MULTILINE).start() for c in SUBCOMMANDS]
    assert positions == sorted(positions)
    assert [c.name for c in SUBCOMMANDS] == ["digits", "grade", "exercises", "train", "race"]
    for command in SUBCOMMANDS:
        assert command.help in " ".join(help_text.split())
        parser = build_parser()
        with pytest.raises(SystemExit):
            parser.parse_args([command.name, "--help"])
        assert " ".join(command.description.split()) in " ".join(capsys.readouterr().out.split())


def test_each_subcommand_runs_its_own_function():
    parser = build_parser()
    assert [
        parser.parse_args(argv).func
        for argv in (
            ["digits"],
            ["grade", "x.py"],
            ["exercises", "check"],
            ["train", "dqn", "CartPole-v1"],
            ["race"],
        )
    ] == [c.run for c in SUBCOMMANDS]


def _without_blas_variables():
    return {k: v for k, v in os.environ.items() if k not in tinyrl.BLAS_THREAD_VARIABLES}


def test_the_console_script_asks_for_one_blas_thread_before_numpy_loads():
    code = (
        "import contextlib, io, os, sys\n"
        "from tinyrl.cli import main\n"  # what the console script does first
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main([])\n"
        "print('numpy' in sys.modules, [os.environ.get(v) for v in "
        "('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS')])\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=_without_blas_variables(),
        check=True,
    ).stdout
    assert out.strip() == "False ['1', '1', '1']"


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads in /proc")
def test_tinyrl_train_dqn_runs_blas_on_one_thread(tmp_path):
    # OpenBLAS starts its worker threads when NumPy loads: count the process's threads after
    # a short run, as the console script starts it, and with two BLAS threads asked for.
    code = (
        "import os\n"
        "from tinyrl.cli import main\n"
        f"main(['train', 'dqn', 'CartPole-v1', '--steps', '40', '--quiet',\n"
        f"      '--out', {str(tmp_path)!r}])\n"
        "print(len(os.listdir('/proc/self/task')))\n"
    )

    def threads(**env):
        out = subprocess.run(
            [sys.executable, "-c", code],
            capture_output=True,
            text=True,
            env={**_without_blas_variables(), **env},
            check=True,
        ).stdout
        return int(out.splitlines()[-1])

    assert threads() == threads(OPENBLAS_NUM_THREADS="2", OMP_NUM_THREADS="2") - 1
    assert (tmp_path / "learning_curve.png").exists() and (tmp_path / "model.npz").exists()


def test_train_with_fewer_steps_than_an_episode_saves_the_model_and_says_no_curve(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "tinyrl.cli", "train", "dqn", "CartPole-v1", "--steps", "5",
         "--out", str(tmp_path / "run"), "--quiet"],
        check=False, capture_output=True, text=True, timeout=120,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )  # fmt: skip
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr[-400:]
    assert "no learning curve: no episode finished in 5 steps" in out.stdout
    assert (tmp_path / "run" / "model.npz").exists()
    assert not (tmp_path / "run" / "learning_curve.png").exists()


@pytest.mark.parametrize(
    "argv, message",
    [
        (
            ["train", "dqn", "CartPole-v1", "--seed", "-1"],
            "--seed: must be an integer >= 0; got -1",
        ),
        (["train", "dqn", "CartPole-v1", "--steps", "0"], "--steps: must be a positive integer"),
        (["train", "dqn", "NoSuchEnv-v0"], "ENV: dqn: no environment 'NoSuchEnv-v0'"),
        (["train", "dqn", "GridWorld-v0"], "ENV: DQN needs a Box observation space"),
        (["digits", "--seed", "-1"], "--seed: must be an integer >= 0; got -1"),
        (["train", "dqn", "Pong-v0", "--steps", "10"], "ENV: DQN needs a Box observation space"),
        (["train", "ppo", "Pong-v0"], "ENV: PPO needs a Box observation space of shape"),
        (["train", "reinforce", "RaceTrack-v0"], "ENV: reinforce: expected Pong-v0"),
    ],
    ids=["seed", "steps", "unknown-env", "discrete-env", "digits-seed", "dqn-frames",
         "ppo-frames", "reinforce-not-pong"],
)  # fmt: skip
def test_bad_arguments_are_one_line_and_exit_code_2(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)  # --seed -1 used to end in numpy's traceback, after the env was made
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("tinyrl ")  # argparse's "tinyrl ...: error:"


def test_tinyrl_train_dqn_highway_uses_its_preset(tmp_path, monkeypatch, capsys):
    """Highway-v0 trains with its preset's input and network, prints the lecture's score and
    writes the model and the curve (a short budget and a short score here)."""
    import dataclasses

    from tinyrl.agents import DQN, presets
    from tinyrl.cli import main

    short = dataclasses.replace(
        presets.PRESETS["Highway-v0"], final_episodes=1, score_runs=2, score_minutes=0.5
    )
    monkeypatch.setitem(presets.PRESETS, "Highway-v0", short)
    out = tmp_path / "run"
    assert main(["train", "dqn", "Highway-v0", "--steps", "500", "--quiet", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "score" in printed and "median of 2 runs of 0.5 simulated minutes" in printed
    assert (out / "learning_curve.png").stat().st_size > 0
    agent = DQN.load(out / "model.npz")
    assert agent.obs_shape == (203,) and agent.config.hidden == (64, 64)


def test_train_out_that_is_a_file_is_one_line_and_exit_code_2(tmp_path, capsys):
    target = tmp_path / "a-file"
    target.write_text("not a folder")
    assert main(["train", "dqn", "CartPole-v1", "--steps", "10", "--out", str(target)]) == 2
    err = capsys.readouterr().err
    assert f"--out: expected a folder, got the file {target}" in err and "Traceback" not in err
    assert target.read_text() == "not a folder"
