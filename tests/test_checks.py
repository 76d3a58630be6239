"""The shared argument checker: one message format, bools and strings never taken as numbers."""

import doctest
import fractions
import warnings

import numpy as np
import pytest

from tinyrl import _checks
from tinyrl._checks import (
    ArgumentTypeError,
    check_bool,
    check_choice,
    check_finite_array,
    check_gamma,
    check_int,
    check_number,
)


def test_module_doctest():
    assert doctest.testmod(_checks).failed == 0


@pytest.mark.parametrize("bad", ["0.9", True, np.bool_(True), None, [0.9]])
def test_gamma_of_the_wrong_type_is_a_type_error_that_is_also_a_value_error(bad):
    with pytest.raises(ArgumentTypeError, match=r"^gamma: expected a number in \[0, 1\], got "):
        check_gamma(bad)
    with pytest.raises(ValueError):
        check_gamma(bad)
    with pytest.raises(TypeError):
        check_gamma(bad)


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan"), float("inf")])
def test_gamma_out_of_range(bad):
    with pytest.raises(ValueError, match=r"^gamma: expected a number in \[0, 1\], got "):
        check_gamma(bad)


def test_gamma_accepts_numpy_scalars_and_returns_a_python_float():
    value = check_gamma(np.float32(0.5))
    assert value == 0.5 and type(value) is float
    assert check_gamma(1) == 1.0


def test_int_messages():
    assert check_int("n", np.int64(3), low=1) == 3
    with pytest.raises(ArgumentTypeError, match=r"^n: expected an int >= 1, got float 2.0$"):
        check_int("n", 2.0, low=1)
    with pytest.raises(ValueError, match=r"^n: expected an int in \[1, 5\], got 7$"):
        check_int("n", 7, low=1, high=5)
    assert check_int("n", None, low=1, allow_none=True) is None
    with pytest.raises(ValueError, match="or None"):
        check_int("n", 0, low=1, allow_none=True)


def test_number_open_bounds():
    with pytest.raises(ValueError, match=r"^lr: expected a number > 0, got 0.0$"):
        check_number("lr", 0.0, low=0, low_open=True)
    assert check_number("lr", 1e-3, low=0, low_open=True) == 1e-3


def test_choice():
    assert check_choice("loss", "mse", ("mse", "huber")) == "mse"
    with pytest.raises(ValueError, match=r"^loss: expected one of 'mse', 'huber', got str 'l1'$"):
        check_choice("loss", "l1", ("mse", "huber"))
    with pytest.raises(ValueError, match="loss"):
        check_choice("loss", ["mse"], ("mse", "huber"))


def test_finite_array_names_the_first_bad_entry():
    with pytest.raises(ValueError, match=r"^obs: expected finite values, got nan at index 1$"):
        check_finite_array("obs", [0.0, np.nan, np.inf])
    with pytest.raises(ValueError, match=r"expected an array of shape \(any, 3\), got shape"):
        check_finite_array("X", np.zeros((2, 2)), shape=(None, 3))
    with pytest.raises(ArgumentTypeError, match="X: expected an array of numbers"):
        check_finite_array("X", ["a", "b"])
    out = check_finite_array("X", [[1, 2, 3]], shape=(None, 3))
    assert out.dtype == np.float64 and out.shape == (1, 3)


def test_index_refuses_floats_bools_and_wrapping():
    from tinyrl._checks import check_index

    assert check_index("action", 2, 3) == 2 and check_index("action", np.int64(0), 3) == 0
    assert check_index("action", -1, 3, start=-1) == 0 and check_index("s", 10**9) == 10**9
    with pytest.raises(ValueError, match=r"^action: expected an int in \[0, 3\], got -1$"):
        check_index("action", -1, 4)
    with pytest.raises(ValueError, match=r"^action: expected an int in \[0, 3\], got 4$"):
        check_index("action", 4, 4)
    with pytest.raises(ArgumentTypeError, match=r"^obs: expected an int >= 0, got float 1.7$"):
        check_index("obs", 1.7)
    with pytest.raises(ArgumentTypeError, match="got bool True"):
        check_index("action", True, 4)


def test_a_huge_int_is_a_value_error_in_the_usual_format_not_an_overflow():
    """float(10**400) raises OverflowError; Python refuses even to print an int of 5000 digits."""
    with pytest.raises(
        ValueError, match=r"^gamma: expected a number in \[0, 1\], got an int of 401"
    ):
        check_gamma(10**400)
    with pytest.raises(
        ValueError, match=r"^x: expected a finite number, got a negative int of 401"
    ):
        check_number("x", -(10**400))
    with pytest.raises(ValueError, match=r"^lr: expected a number > 0, got an int of about 5000 "):
        check_number("lr", 10**5000, low=0, low_open=True)
    with pytest.raises(ValueError, match=r"^n: expected an int in \[1, 5\], got an int of about "):
        check_int("n", 10**5000, low=1, high=5)
    assert check_number("x", 10**300) == 1e300  # a big int within float's range still passes


@pytest.mark.parametrize(
    "bad",
    [
        ["1", "2"],  # strings are never parsed
        np.array(["1.5", "2"]),
        [b"1", b"2"],
        np.array([1 + 1j, 2]),  # the imaginary part would be dropped, with a warning
        [1j, 0j],
        np.zeros(2, dtype=[("a", "f8")]),
        np.zeros(2, dtype="M8[s]"),
        np.zeros(2, dtype="m8[s]"),
        [None, 1.0],
        np.array([1.0, "x"], dtype=object),
        [[1.0], [1.0, 2.0]],  # ragged
    ],
    ids=repr,
)
def test_finite_array_refuses_what_it_would_have_to_parse_or_drop(bad):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning on the way
        with pytest.raises(
            ArgumentTypeError, match=r"^V: expected an array of (real )?numbers, got "
        ):
            check_finite_array("V", bad)


def test_finite_array_takes_numbers_bools_ints_and_float32_as_before():
    assert check_finite_array("V", [1, 2.5, np.float32(3)]).tolist() == [1.0, 2.5, 3.0]
    assert check_finite_array("mask", np.array([True, False])).tolist() == [1.0, 0.0]
    assert check_finite_array("mask", np.array([True]), dtype=bool).dtype == bool
    assert check_finite_array("n", np.arange(3, dtype=np.uint8)).dtype == np.float64
    assert check_finite_array("x", np.ones(2, np.float32), dtype=np.float32).dtype == np.float32
    objects = np.array([fractions.Fraction(1, 2), 3, np.int64(4)], dtype=object)
    assert check_finite_array("x", objects).tolist() == [0.5, 3.0, 4.0]
    assert check_finite_array("z", [1j], dtype=complex).dtype == complex
    with pytest.raises(ValueError, match=r"^x: expected finite values, got ndarray "):
        check_finite_array("x", np.array([10**400], dtype=object))


def test_the_callers_refuse_strings_and_complex_values():
    from tinyrl.mdp import bellman_backup, random_mdp
    from tinyrl.nn import MLP

    mdp = random_mdp(4, 2, seed=0)
    with pytest.raises(ArgumentTypeError, match=r"^V: expected an array of numbers, got list"):
        bellman_backup(mdp, ["1", "1", "1", "1"], 0.9)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ArgumentTypeError, match=r"^V: expected an array of real numbers"):
            bellman_backup(mdp, np.ones(4) * (1 + 1j), 0.9)
    with pytest.raises(ArgumentTypeError, match=r"^X: expected an array of numbers"):
        MLP([2, 3, 1], seed=0).fit([["1", "2"]] * 4, np.zeros((4, 1)), epochs=1, verbose=0)


def test_bool_takes_only_bools():
    assert check_bool("double", True) is True and check_bool("double", np.bool_(False)) is False
    assert check_bool("terminated", np.array(True)) is True  # 0-d, as a vector env's flag
    for bad in ["False", 0, 1, 0.5, None, np.array([True])]:
        with pytest.raises(ArgumentTypeError, match=r"^double: expected a bool \(True or False\)"):
            check_bool("double", bad)


def test_observation_check_is_the_one_per_step_check_of_shape_and_finiteness():
    from tinyrl._checks import check_observation

    obs = np.array([1.0, 2.0], dtype=np.float32)
    assert check_observation("obs", obs, (2,)) is obs  # returned as given, not converted
    big = np.array([1e200, 1e200])  # the dot product overflows, the values are finite
    assert check_observation("obs", big, (2,)) is big
    with pytest.raises(ValueError, match=r"^obs: expected an array of shape \(2,\), got shape"):
        check_observation("obs", [1.0, 2.0, 3.0], (2,))
    with pytest.raises(ValueError, match=r"^next_obs: expected finite values, got nan at index 1$"):
        check_observation("next_obs", [0.0, np.nan], (2,))
    with pytest.raises(ArgumentTypeError, match=r"^obs: expected an array of numbers"):
        check_observation("obs", np.array(["a", "b"]), (2,))


def test_reward_check_is_one_float_for_every_agent():
    from tinyrl._checks import check_reward

    for good in (1.0, np.float32(0.5), np.float64(-2.0), 3, np.int64(1)):
        value = check_reward(good)
        assert type(value) is float and value == float(good)
    for bad in (np.nan, np.float32(np.inf), -np.inf):
        with pytest.raises(ValueError, match=r"^reward: expected a finite number, got "):
            check_reward(bad)
    for bad in (True, "1.0", None, np.array([1.0])):
        with pytest.raises(ArgumentTypeError, match=r"^reward: expected a finite number, got "):
            check_reward(bad)
