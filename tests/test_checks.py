"""The shared argument checker: one message format, bools and strings never taken as numbers."""

import doctest

import numpy as np
import pytest

from tinyrl import _checks
from tinyrl._checks import (
    ArgumentTypeError,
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
