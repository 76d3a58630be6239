"""The ``tinyrl`` command attacked as a careless user would: wrong case, typos, missing and
extra arguments, bad numbers, an unusable --out. Every user error is one line on stderr
(no usage block, no traceback) and exit code 2; the help is plain text and lists the
environments each agent trains on."""

import subprocess
import sys

import pytest

from tinyrl.cli import SUBCOMMANDS, build_parser, main

DQN_IDS = "dqn trains on CartPole-v0, CartPole-v1, Highway-v0"
CART = ["train", "dqn", "CartPole-v1"]


def _one_line_error(argv, capsys):
    """Run ``tinyrl argv`` in-process; its exit code and the single stderr line."""
    try:
        code = main(argv)
    except SystemExit as exit_:
        code = exit_.code
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("tinyrl") and "Traceback" not in err and "usage:" not in err
    return code, lines[0]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["train", "DQN", "CartPole-v1"], "invalid choice: 'DQN'"),
        (["trian", "dqn", "CartPole-v1"], "invalid choice: 'trian'"),
        (["train"], "the following arguments are required: algorithm, ENV"),
        (["train", "dqn"], "the following arguments are required: ENV"),
        (["train", "dqn", "cartpole-v1"], f"did you mean CartPole-v1? ({DQN_IDS})"),
        (["train", "dqn", "CARTPOLE-V1"], "did you mean CartPole-v1?"),
        (["train", "dqn", "CartPol-v1"], "did you mean CartPole-v1?"),
        (["train", "dqn", "cartpole"], "no environment 'cartpole'; did you mean CartPole-v"),
        (["train", "dqn", "gridworld-v0"], "did you mean GridWorld-v0?"),
        (["train", "dqn", "GridWorld-v0"], f"DQN needs a Box observation space of shape "
                                           f"(n_features,), got Discrete(11) ({DQN_IDS})"),
        (["train", "dqn", "NoSuchEnv-v0"], f"dqn: no environment 'NoSuchEnv-v0' ({DQN_IDS})"),
        (["train", "reinforce", "pong-v0"], "reinforce: expected Pong-v0"),
        ([*CART, "--steps", "abc"], "must be a positive integer; got 'abc'"),
        ([*CART, "--steps", "2.5"], "must be a positive integer; got '2.5'"),
        ([*CART, "--steps", "0"], "must be a positive integer; got 0"),
        ([*CART, "--steps", "-5"], "must be a positive integer; got -5"),
        ([*CART, "--steps", "nan"], "must be a positive integer; got 'nan'"),
        ([*CART, "--steps", "inf"], "must be a positive integer; got 'inf'"),
        ([*CART, "--steps"], "argument --steps: expected one argument"),
        ([*CART, "--seed", "x"], "--seed: must be an integer >= 0; got 'x'"),
        ([*CART, "--seed", "1e30"], "--seed: must be an integer >= 0; got '1e30'"),  # inexact
        ([*CART, "--stpes", "10"], "unrecognized arguments: --stpes 10"),
        ([*CART, "extra"], "unrecognized arguments: extra"),
        (["digits", "--hidden", "0"], "--hidden: must be a positive integer; got 0"),
        (["digits", "--hidden", "1000000000"], "--hidden: must be at most 10,000; got 1000000000"),
        (["digits", "--epochs", "ten"], "--epochs: must be a positive integer; got 'ten'"),
        (["grade"], "the following arguments are required: path"),
        (["grade", "x.ipynb", "--jobs", "x"], "--jobs: invalid int value: 'x'"),
        (["exercises", "bild"], "invalid choice: 'bild'"),
        (["exercises", "export"], "export needs --tool nbgrader|otter|gradescope and --out DIR"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)  # fmt: skip
def test_a_user_error_is_one_line_and_exit_code_2(argv, message, capsys):
    code, line = _one_line_error(argv, capsys)
    assert code == 2 and message in line, line


def test_a_gymnasium_id_in_the_wrong_case_gets_the_closest_one_for_ppo(capsys):
    pytest.importorskip("gymnasium")
    code, line = _one_line_error(["train", "ppo", "pendulum-v1"], capsys)
    assert code == 2 and "ppo: no environment 'pendulum-v1'; did you mean Pendulum-v1?" in line


def test_unusable_out_folders_are_refused_before_any_training(tmp_path, monkeypatch, capsys):
    import tinyrl.agents.run

    def no_training(*args, **kwargs):
        raise AssertionError("trained before --out was checked")

    monkeypatch.setattr(tinyrl.agents.run, "train_dqn", no_training)
    a_file = tmp_path / "a-file"
    a_file.write_text("not a folder")
    for out, message in (
        ("", "--out: expected a folder, got ''"),
        (str(a_file / "run"), f"--out: cannot create the folder {a_file / 'run'}: "),
    ):
        argv = ["train", "dqn", "CartPole-v1", "--steps", "10", "--quiet", "--out", out]
        code, line = _one_line_error(argv, capsys)
        assert code == 2 and message in line, line
    assert a_file.read_text() == "not a folder"


def test_exercises_outside_the_repository_root_say_where_the_solutions_are(tmp_path, capsys):
    missing = str(tmp_path / "solutions")
    for action in ("build", "check"):
        code, line = _one_line_error(["exercises", action, "--solutions", missing], capsys)
        assert code == 2 and f"expected a folder of NN_*.ipynb, got {missing!r}" in line, line
    assert not (tmp_path / "solutions").exists()


def test_ctrl_c_is_one_line_not_a_traceback(monkeypatch, capsys):
    import tinyrl.nn.demo

    def interrupted(**kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(tinyrl.nn.demo, "train_digits", interrupted)
    code, line = _one_line_error(["digits"], capsys)
    assert code == 130 and line == "tinyrl digits: interrupted"


def test_integers_may_be_written_the_way_people_write_them():
    parser = build_parser()
    for text, steps in (("50000", 50000), ("50_000", 50000), ("5e4", 50000), ("1E5", 100000)):
        assert parser.parse_args([*CART, "--steps", text]).steps == steps


def test_the_console_script_ends_in_one_line_not_a_traceback():
    out = subprocess.run(  # the example; the in-process cases above cover the rest
        [sys.executable, "-m", "tinyrl.cli", "train", "dqn", "GridWorld-v0"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 2 and out.stdout == ""
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr, out.stderr


def _help(argv, capsys):
    with pytest.raises(SystemExit) as info:
        build_parser().parse_args([*argv, "--help"])
    assert info.value.code == 0
    return capsys.readouterr().out


def test_every_help_is_plain_text_not_rst(capsys):
    for argv in [[]] + [[command.name] for command in SUBCOMMANDS]:
        text = _help(argv, capsys)
        assert "``" not in text and ":func:" not in text and ":class:" not in text, argv
    assert "The ``tinyrl`` command" not in _help([], capsys)


def test_train_help_lists_the_environments_of_each_agent(capsys):
    text = " ".join(_help(["train"], capsys).split())
    assert DQN_IDS in text
    assert "reinforce trains on Pong-v0" in text
    ppo = "ppo trains on CartPole-v0, CartPole-v1, Highway-v0, RaceTrack-v0 and Gymnasium's"
    assert ppo in text


def test_the_listed_environments_are_the_ones_the_check_accepts():
    from tinyrl.agents.train_envs import check_env_id, trainable_ids
    from tinyrl.envs import registry

    for algorithm in ("dqn", "ppo"):
        listed = trainable_ids(algorithm)
        for env_id in sorted(registry):
            if env_id in listed:
                assert check_env_id(env_id, algorithm) == env_id
            else:
                with pytest.raises(ValueError, match=f"{algorithm} trains on"):
                    check_env_id(env_id, algorithm)
    assert "GridWorld-v0" not in trainable_ids("dqn") and "Pong-v0" not in trainable_ids("ppo")


def test_digits_defaults_to_the_lectures_15_hidden_units(capsys):
    assert build_parser().parse_args(["digits"]).hidden == 15
    assert "train a 64-15-10 sigmoid MLP" in _help([], capsys)


def test_the_examples_in_the_env_list_module_run():
    import doctest

    import tinyrl.agents.train_envs

    result = doctest.testmod(tinyrl.agents.train_envs)
    assert result.attempted == 2 and result.failed == 0
