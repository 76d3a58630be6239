"""The one argument checker: every public function validates its inputs through these helpers.

Every message has one format, ``"<argument>: expected <what>, got <value>"``, e.g.::

    gamma: expected a number in [0, 1], got 1.5
    batch_size: expected an int >= 1, got bool True

A value of the wrong *type* raises :class:`ArgumentTypeError`, which is both a ``TypeError``
and a ``ValueError`` (so ``except ValueError`` catches every bad argument, as it always has);
a value of the right type but out of range raises ``ValueError``. ``bool`` is never accepted
as a number (``True`` is an ``int`` to Python, never to tinyrl), and strings are never parsed.

>>> check_gamma(0.9)
0.9
>>> check_int("episodes", 3, low=1)
3
>>> check_int("episodes", True, low=1)
Traceback (most recent call last):
...
tinyrl._checks.ArgumentTypeError: episodes: expected an int >= 1, got bool True
"""

import math
import numbers
import re

import numpy as np

__all__ = [
    "ArgumentTypeError",
    "check_bool",
    "check_choice",
    "check_finite_array",
    "check_gamma",
    "check_int",
    "check_number",
    "check_probability",
    "config_from",
    "describe",
    "fail",
]


class ArgumentTypeError(TypeError, ValueError):
    """An argument of the wrong type (also a ``ValueError``, so one ``except`` catches all)."""


def describe(value) -> str:
    """How a message shows what it got: ``'1.5'``, ``"str '0.9'"``, ``'bool True'``.

    An int too long to show is described by its size (``'an int of 401 digits'``).
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        try:
            digits = str(len(str(abs(value))))
        except ValueError:  # over 4300 digits: Python refuses to convert it (int_max_str_digits)
            digits = f"about {int((value.bit_length() - 1) * math.log10(2)) + 1}"
        return f"{'a negative' if value < 0 else 'an'} int of {digits} digits"
    if isinstance(value, bool) or not isinstance(value, (numbers.Number, np.generic)):
        try:
            text = repr(value)
        except ValueError:  # e.g. an object array holding an int of over 4300 digits
            text = "(too large to show)"
        text = re.sub(r"\s*\n\s*", " ", text)  # an array's repr spans lines
        if len(text) > 60:
            text = text[:57] + "..."
        return f"{type(value).__name__} {text}"
    return repr(value.item() if isinstance(value, np.generic) else value)


def fail(name: str, expected: str, value, *, error=ValueError):
    """Raise ``error("<name>: expected <expected>, got <value>")``.

    For an :class:`ArgumentTypeError` the value is shown with its type (``got float 2.0``).
    """
    got = describe(value)
    if (
        issubclass(error, TypeError)
        and not got.startswith(type(value).__name__ + " ")
        and " int of " not in got
    ):
        got = f"{type(value).__name__} {got}"
    raise error(f"{name}: expected {expected}, got {got}")


def _is_int(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def _is_real(value) -> bool:
    return isinstance(value, (numbers.Real, np.integer, np.floating)) and not isinstance(
        value, (bool, np.bool_)
    )


def _interval(low, high, low_open=False, high_open=False) -> str:
    if low is not None and high is not None:
        return f"{'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}"
    if low is not None:
        return f"{'>' if low_open else '>='} {low}"
    if high is not None:
        return f"{'<' if high_open else '<='} {high}"
    return ""


def check_int(name: str, value, *, low=None, high=None, allow_none: bool = False):
    """``value`` as a Python ``int`` in ``[low, high]`` (either bound optional), or None."""
    if value is None and allow_none:
        return None
    bounds = _interval(low, high)
    expected = (
        "an int"
        + (
            f" in {bounds}"
            if low is not None and high is not None
            else f" {bounds}"
            if bounds
            else ""
        )
        + (" or None" if allow_none else "")
    )
    if not _is_int(value):
        fail(name, expected, value, error=ArgumentTypeError)
    if (low is not None and value < low) or (high is not None and value > high):
        fail(name, expected, value)
    return int(value)


def check_number(
    name: str,
    value,
    *,
    low=None,
    high=None,
    low_open: bool = False,
    high_open: bool = False,
    allow_none: bool = False,
):
    """``value`` as a finite Python ``float`` in the interval, or None if allowed."""
    if value is None and allow_none:
        return None
    bounds = _interval(low, high, low_open, high_open)
    expected = (
        "a finite number"
        if not bounds
        else f"a number in {bounds}"
        if low is not None and high is not None
        else f"a number {bounds}"
    ) + (" or None" if allow_none else "")
    if not _is_real(value):
        fail(name, expected, value, error=ArgumentTypeError)
    try:
        as_float = float(value)
    except OverflowError:  # an int (or Fraction) beyond float's range: 10**400
        fail(name, expected, value)
    value = as_float
    if not math.isfinite(value):
        fail(name, expected, value)
    if low is not None and (value <= low if low_open else value < low):
        fail(name, expected, value)
    if high is not None and (value >= high if high_open else value > high):
        fail(name, expected, value)
    return value


def check_gamma(gamma, name: str = "gamma") -> float:
    """The discount factor: a number in [0, 1] (every solver and agent checks it here)."""
    return check_number(name, gamma, low=0, high=1)


def check_probability(name: str, value) -> float:
    """A probability (epsilon, dropout rate, slip chance): a number in [0, 1]."""
    return check_number(name, value, low=0, high=1)


def check_bool(name: str, value) -> bool:
    """``value`` as a Python ``bool``: only ``bool``, ``np.bool_`` and 0-d bool arrays pass.

    Not ``bool(value)``: the string ``"False"`` is true to Python, and ``0``, ``0.5`` or
    ``None`` are not flags; each is an :class:`ArgumentTypeError`. Cheap for a Python bool
    (agents check ``terminated`` and ``truncated`` at every step). 0-d bool arrays are what
    indexing a vector env's flags can give.
    """
    if value is True or value is False:
        return value
    if isinstance(value, np.bool_) or (
        isinstance(value, np.ndarray) and value.shape == () and value.dtype == np.bool_
    ):
        return bool(value)
    fail(name, "a bool (True or False)", value, error=ArgumentTypeError)


def check_choice(name: str, value, options):
    """``value`` if it is one of ``options`` (compared with ``==``), else a ValueError."""
    options = tuple(options)
    if not isinstance(value, (str, int, float, type(None))) or value not in options:
        fail(name, "one of " + ", ".join(repr(o) for o in options), value)
    return value


def _real_elements(array: np.ndarray) -> bool:
    """True if every entry of an object array is a real number (no str, None, complex)."""
    return all(isinstance(x, numbers.Real) for x in array.flat)


def check_finite_array(name: str, array, *, shape=None, dtype=float) -> np.ndarray:
    """``array`` as an ndarray of ``dtype`` with only finite entries (and ``shape`` if given).

    ``shape`` may hold ``None`` for any size along that axis. NaN and inf are refused with
    the index of the first one, since one NaN observation turns a whole network into NaN.

    What ``array`` holds is checked before it is converted, so nothing is parsed or dropped:
    strings and bytes (``["1", "2"]``), structured, datetime and timedelta arrays, object
    arrays holding anything but real numbers, and complex values (unless ``dtype`` is
    complex) are an :class:`ArgumentTypeError`. Lists of Python numbers and bool, int and
    float arrays of any width pass and are converted to ``dtype``.
    """
    try:
        source = np.asarray(array)
    except (TypeError, ValueError):  # ragged nested lists
        fail(name, "an array of numbers", array, error=ArgumentTypeError)
    kind, wanted = source.dtype.kind, np.dtype(dtype)
    if kind == "c" and wanted.kind != "c":
        fail(name, "an array of real numbers", array, error=ArgumentTypeError)
    if not (kind in "biufc" or (kind == "O" and _real_elements(source))):
        fail(name, "an array of numbers", array, error=ArgumentTypeError)
    try:
        out = np.asarray(source, dtype=wanted)
    except OverflowError:  # an object array holding an int beyond float's range
        fail(name, "finite values", array)
    except (TypeError, ValueError):  # e.g. a Fraction to an int dtype
        fail(name, f"an array of numbers convertible to {wanted}", array, error=ArgumentTypeError)
    if shape is not None:
        ok = out.ndim == len(shape) and all(s is None or s == n for s, n in zip(shape, out.shape))
        if not ok:
            wanted_shape = (
                "("
                + ", ".join("any" if s is None else str(s) for s in shape)
                + (",)" if len(shape) == 1 else ")")
            )
            raise ValueError(
                f"{name}: expected an array of shape {wanted_shape}, got shape {out.shape}"
            )
    if out.dtype.kind in "fc":
        bad = ~np.isfinite(out)
        if bad.any():
            index = tuple(int(i) for i in np.argwhere(bad)[0])
            raise ValueError(
                f"{name}: expected finite values, got {out[index]} at index "
                f"{index if out.ndim != 1 else index[0]}"
            )
    return out


def check_index(name: str, value, n=None, *, start: int = 0) -> int:
    """The position ``value - start`` of ``value`` in the discrete set {start, ..., start + n - 1}.

    For states and actions of Discrete spaces (no upper end when ``n`` is None). Only ints and
    integral NumPy scalars pass: ``1.7`` is refused, not truncated to 1, and an index below
    ``start`` is refused, not wrapped around to the end of a table. Cheap when ``value`` is
    fine (agents call it at every step); the message is built only on failure.
    """
    if type(value) is int or isinstance(value, np.integer):
        i = int(value) - start
        if i >= 0 and (n is None or i < n):
            return i
    return check_int(name, value, low=start, high=None if n is None else start + n - 1) - start


def check_observation(name: str, obs, shape: tuple) -> np.ndarray:
    """``obs`` as an ndarray of exactly ``shape`` with finite values, cheaply (per step).

    The agents call this at every ``act`` and ``observe``, so a good observation costs one
    ``np.asarray`` and one dot product (a NaN or inf anywhere makes it NaN or inf); only a
    suspicious one goes through :func:`check_finite_array`, which names the bad entry, or
    passes it if the product merely overflowed. The array is returned as given, unconverted.
    """
    obs = np.asarray(obs)
    if obs.shape != shape:
        raise ValueError(f"{name}: expected an array of shape {shape}, got shape {obs.shape}")
    try:
        if math.isfinite(np.vdot(obs, obs)):
            return obs
    except (TypeError, ValueError):  # e.g. an array of strings
        pass
    check_finite_array(name, obs)
    return obs


_FLOAT_TYPES = frozenset({float, np.float64, np.float32})  # rewards that take the fast path


def check_reward(reward, name: str = "reward") -> float:
    """A reward as a finite Python ``float``; cheap for a float (agents call it every step).

    A float, ``np.float64`` or ``np.float32`` passes with one ``isfinite``; anything else
    goes through :func:`check_number`, which takes ints and NumPy numbers and refuses bools,
    strings, arrays, NaN and inf (one NaN reward would spread through Q or a network).
    """
    if type(reward) in _FLOAT_TYPES and math.isfinite(reward):
        return float(reward)
    return check_number(name, reward)


def config_from(owner: str, config_class, config, overrides: dict):
    """``config`` (an instance of the dataclass ``config_class``, or None for its defaults)
    with ``overrides`` replacing fields: what an agent's ``__init__(config=, **overrides)``
    builds. A config of another type, or an override that is not a field, is a
    ``TypeError`` naming ``owner`` and listing the fields.

    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class ToyConfig:
    ...     lr: float = 0.1
    >>> config_from("Toy", ToyConfig, None, {"lr": 0.5})
    ToyConfig(lr=0.5)
    >>> config_from("Toy", ToyConfig, None, {"lrr": 0.5})
    Traceback (most recent call last):
    ...
    TypeError: unknown Toy hyper-parameter(s) ['lrr']; the fields of ToyConfig are ['lr']
    """
    import dataclasses

    name = config_class.__name__
    if config is not None and not isinstance(config, config_class):
        fail("config", f"a {name} or None", config, error=ArgumentTypeError)
    fields = [f.name for f in dataclasses.fields(config_class)]
    unknown = sorted(set(overrides) - set(fields))
    if unknown:
        raise TypeError(
            f"unknown {owner} hyper-parameter(s) {unknown}; the fields of {name} are {fields}"
        )
    return dataclasses.replace(config or config_class(), **overrides)
