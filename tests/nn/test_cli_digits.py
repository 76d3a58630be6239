"""`tinyrl digits`: trains the digit classifier and prints its test accuracy."""

import re

import pytest

from tinyrl.cli import main


def test_tinyrl_digits_prints_test_accuracy(capsys):
    assert main(["digits", "--epochs", "3", "--hidden", "20", "--seed", "1"]) == 0
    out = capsys.readouterr()
    match = re.search(
        r"64-20-10 sigmoid MLP, 3 epochs .* test accuracy (\d+\.\d)% "
        r"\((\d+)/397\)",
        out.out,
    )
    assert match, out.out
    assert float(match.group(1)) > 80.0
    assert "training" in out.err  # the tqdm progress bar goes to stderr


def test_tinyrl_digits_rejects_a_non_positive_epoch_count(capsys):
    with pytest.raises(SystemExit):
        main(["digits", "--epochs", "0"])
    assert "--epochs: must be a positive integer; got 0" in capsys.readouterr().err
