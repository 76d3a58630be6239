"""Weights on disk: arrays and JSON metadata in one ``.npz`` file, checked when read back.

``save_npz(path, arrays, metadata, key=...)`` writes the arrays (name -> ndarray) and the JSON
of ``metadata`` under ``key``; ``load_npz(path, key=...)`` reads them back with
``allow_pickle=False`` (a file can carry no code) and turns every way a file can be wrong
(truncated, not an ``.npz``, pickled objects, arrays of strings or complex numbers, sizes
that cannot be true, bad JSON, NaN weights) into one ``ValueError`` that names the file and
says what is wrong. ``check_parameters`` compares the arrays with the ones a model expects:
its weights must be float or int arrays (ints are cast to the model's float dtype).
Networks save and load through these (``Sequential.save`` / ``Sequential.load``, with the
architecture as metadata); so can any model with weights.

>>> import tempfile, pathlib
>>> path = pathlib.Path(tempfile.mkdtemp()) / "w.npz"
>>> save_npz(path, {"w": np.ones(2)}, {"lr": 0.1}, key="__meta__")
>>> load_npz(path, key="__meta__")
({'w': array([1., 1.])}, {'lr': 0.1})
"""

from __future__ import annotations

import inspect
import json
import math
import os
import zipfile
import zlib

import numpy as np

from tinyrl._checks import check_finite_array
from tinyrl.nn.activations import ACTIVATIONS
from tinyrl.nn.dropout import Dropout
from tinyrl.nn.layers import Dense

ARCHITECTURE_KEY = "__architecture__"  # the metadata key of a saved network
LAYER_TYPES = {cls.__name__: cls for cls in (Dense, Dropout, *ACTIVATIONS.values())}


def bad_file(path, expected: str, got: str):
    """Raise ``ValueError("<path>: expected <expected>, got <got>")``."""
    raise ValueError(f"{_name(path)}: expected {expected}, got {got}")


def _name(path) -> str:
    return os.fspath(path) if isinstance(path, (str, os.PathLike)) else repr(path)


def save_npz(path, arrays: dict, metadata, *, key: str) -> None:
    """Save ``arrays`` (name -> ndarray) and the JSON of ``metadata`` under ``key`` to ``path``.

    ``np.savez``: an uncompressed ``.npz`` (``.npz`` is appended to a name without it).
    """
    np.savez(
        path,
        **{name: np.asarray(a) for name, a in arrays.items()},
        **{key: np.array(json.dumps(metadata))},
    )


def load_npz(path, *, key: str, allow_nonfinite=()) -> tuple[dict, object]:
    """The arrays and the metadata of a file written by :func:`save_npz`.

    Parameters
    ----------
    path : str or path-like
    key : str
        The name the metadata was saved under (e.g. ``"__architecture__"``).
    allow_nonfinite : collection of str
        Names of float arrays that may hold inf or NaN (e.g. the bounds of a Box space);
        every other float array must be finite.

    Returns
    -------
    arrays : dict of name -> ndarray
        Every array of the file but the metadata, read into memory; each of a bool, int or
        float dtype.
    metadata : the JSON value saved under ``key``

    Raises
    ------
    ValueError
        Naming the file, if it is a directory or not an ``.npz`` archive (truncated,
        garbage, a lone ``.npy``), holds pickled objects, a member that is not a ``.npy``
        array or whose header declares more data than the member holds (checked before
        anything is allocated), an array of another dtype than bool, int or float (str,
        bytes, complex, structured, datetime), lacks ``key``, has metadata that is not JSON
        (or that ``json.loads`` cannot take: nested too deep, an int of too many digits), or
        holds NaN or inf. A missing file raises ``FileNotFoundError`` as usual.
    """
    try:
        with open(path, "rb") as file:  # np.load(path) would leave it open on a damaged file
            arrays = _read_members(path, file, key)
    except IsADirectoryError:
        bad_file(path, "an .npz file (a zip archive)", "a directory")
    raw = arrays.pop(key)
    if raw.ndim != 0 or raw.dtype.kind != "U":
        bad_file(
            path,
            f"a JSON string in {key!r}",
            f"an array of shape {raw.shape} and dtype {raw.dtype}",
        )
    try:
        metadata = json.loads(str(raw))
    except (ValueError, RecursionError) as error:  # JSONDecodeError is a ValueError
        bad_file(path, f"JSON in {key!r}", f"{str(raw)[:40]!r} ({error})")
    for name, array in arrays.items():
        if array.dtype.kind not in "biuf":
            bad_file(
                path,
                "arrays of real numbers (bool, int or float)",
                f"{name!r} of dtype {array.dtype}",
            )
        if name not in allow_nonfinite:
            check_finite_array(f"{_name(path)}[{name!r}]", array, dtype=array.dtype)
    return arrays, metadata


def _read_members(path, file, key: str) -> dict:
    """Every array of the open ``.npz`` ``file``, by name, after :func:`_check_headers`."""
    try:
        data = np.load(file, allow_pickle=False)
    except (zipfile.BadZipFile, EOFError) as error:
        bad_file(path, "an .npz file (a zip archive)", f"a truncated or damaged file ({error})")
    except ValueError:  # numpy took it for a pickle, which it may not load
        bad_file(path, "an .npz file (a zip archive)", "other bytes (neither zip nor .npy)")
    if not isinstance(data, np.lib.npyio.NpzFile):
        bad_file(
            path, "an .npz file (a zip archive)", f"a single .npy array of shape {np.shape(data)}"
        )
    with data:
        if key not in data.files:
            bad_file(
                path, f"an .npz file saved with its {key!r} entry", f"the entries {data.files[:8]}"
            )
        _check_headers(path, data.zip, os.fstat(file.fileno()).st_size)
        arrays = {}
        for name in data.files:
            try:
                arrays[name] = data[name]
            except ValueError as error:  # allow_pickle=False refused an object array
                bad_file(path, "arrays of numbers", f"{name!r} that is not one ({error})")
            except (zipfile.BadZipFile, EOFError, zlib.error) as error:
                bad_file(path, "an intact .npz file", f"{name!r} damaged ({error})")
    return arrays


# The most a member can expand: deflate's limit is about 1032 to 1 (stored members: 1 to 1).
_MAX_EXPANSION = {zipfile.ZIP_STORED: 1, zipfile.ZIP_DEFLATED: 1100}


def _check_headers(path, archive: zipfile.ZipFile, archive_size: int) -> None:
    """Refuse members whose sizes cannot be true, before NumPy allocates what they declare.

    NumPy allocates the array a ``.npy`` header declares before reading it, so a 100-byte
    member declaring shape (10**13,) is a ``MemoryError`` (73 TiB). Each member's header is
    read here and the bytes it declares compared with the member's size in the zip
    directory, itself bounded by the archive's size (and deflate's expansion limit).
    """
    for info in archive.infolist():
        name = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
        limit = _MAX_EXPANSION.get(info.compress_type)
        if info.compress_size > archive_size or (
            limit is not None and info.file_size > limit * info.compress_size + 1024
        ):
            bad_file(
                path,
                "an intact .npz file",
                f"{name!r} declaring {info.file_size} bytes in {info.compress_size}",
            )
        try:
            with archive.open(info) as member:
                header = _npy_header(member)
                available = info.file_size - member.tell()
        except (ValueError, EOFError, zipfile.BadZipFile, zlib.error) as error:
            bad_file(path, "an intact .npz file", f"{name!r} damaged ({error})")
        if header is None:
            bad_file(path, "arrays of numbers", f"{name!r} that is not a .npy array")
        shape, dtype = header
        declared = math.prod(shape) * dtype.itemsize
        if not dtype.hasobject and declared > available:  # (object arrays are refused later)
            bad_file(
                path,
                "arrays no larger than their data",
                f"{name!r} declaring shape {shape} of {dtype} ({declared} bytes) "
                f"in {max(available, 0)} bytes",
            )


def _npy_header(member):
    """``(shape, dtype)`` from the ``.npy`` header at the start of ``member``, or None if
    ``member`` does not start like a ``.npy`` file; a ``ValueError`` for a bad header."""
    if member.read(len(np.lib.format.MAGIC_PREFIX)) != np.lib.format.MAGIC_PREFIX:
        return None
    version = tuple(member.read(2))
    readers = {
        (1, 0): np.lib.format.read_array_header_1_0,
        (2, 0): np.lib.format.read_array_header_2_0,
    }
    if version not in readers:  # 3.0 is only for structured dtypes, which are refused anyway
        raise ValueError(f".npy format version {version} is not 1.0 or 2.0")
    shape, _, dtype = readers[version](member)
    return shape, dtype


def check_parameters(path, arrays: dict, params: dict, *, prefix: str = "") -> dict:
    """The arrays of a file for a model's ``params``: ``arrays[prefix + name]`` for each name.

    Raises a ``ValueError`` naming the file if one is missing, has another shape than
    ``params[name]``, or is not of a real float or int dtype (ints are cast to the model's
    dtype; bool, str, bytes, complex, structured and datetime arrays are refused, since no
    weight is one), or holds values beyond the range of the model's float dtype (1e300 for a
    float32 network). Returns them by the model's names (without ``prefix``).
    """
    missing = [prefix + name for name in params if prefix + name not in arrays]
    if missing:
        bad_file(path, f"the arrays {[prefix + n for n in params]}", f"no {missing}")
    for name, p in params.items():
        array = np.asarray(arrays[prefix + name])
        if array.shape != p.shape:
            bad_file(path, f"{prefix + name!r} of shape {p.shape}", f"shape {array.shape}")
        if array.dtype.kind not in "iuf":
            bad_file(path, f"{prefix + name!r} of a float or int dtype", f"dtype {array.dtype}")
        if p.dtype.kind == "f" and array.size and np.abs(array).max() > np.finfo(p.dtype).max:
            bad_file(
                path,
                f"{prefix + name!r} within the range of {p.dtype}",
                f"{float(np.abs(array).max())!r} in it",
            )
    return {name: arrays[prefix + name] for name in params}


def build_layers(path, architecture, *, rng) -> list:
    """The layers that ``architecture`` (``[{"type": "Dense", "n_in": 64, ...}, ...]``) lists.

    Each type is a name of ``LAYER_TYPES``; ``rng`` goes to the layers that draw random
    numbers (those taking ``rng=``: Dense, Dropout). Errors name the file.
    """
    if not isinstance(architecture, list) or not all(
        isinstance(entry, dict) and isinstance(entry.get("type"), str) for entry in architecture
    ):
        bad_file(
            path,
            f"a list of layers [{{'type': ...}}, ...] in {ARCHITECTURE_KEY!r}",
            repr(architecture)[:80],
        )
    layers = []
    for entry in architecture:
        arguments = {k: v for k, v in entry.items() if k != "type"}
        layer_type = LAYER_TYPES.get(entry["type"])
        if layer_type is None:
            bad_file(path, f"layer types among {sorted(LAYER_TYPES)}", repr(entry["type"]))
        if "rng" in inspect.signature(layer_type).parameters:
            arguments["rng"] = rng
        try:
            layers.append(layer_type(**arguments))
        except (TypeError, ValueError) as error:
            bad_file(path, f"arguments that make a {entry['type']}", f"{entry} ({error})")
    return layers
