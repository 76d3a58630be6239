"""Saved networks: every way a file can be wrong is one ValueError naming the file."""

import gc
import io
import json
import pickle
import re
import warnings
import zipfile

import numpy as np
import pytest

from tinyrl.nn import MLP, Sequential
from tinyrl.nn.serialization import check_parameters, load_npz, save_npz


@pytest.fixture
def saved(tmp_path):
    """A small saved network: (path, its architecture, its arrays)."""
    net = MLP([3, 4, 2], activation="relu", seed=0)
    path = tmp_path / "net.npz"
    net.save(path)
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files if k != "__architecture__"}
    return path, net.architecture(), arrays


def rewrite(path, arrays, architecture=None, *, raw_architecture=None):
    """Write ``path`` again with other arrays or another architecture entry."""
    meta = raw_architecture if raw_architecture is not None else json.dumps(architecture)
    np.savez(path, __architecture__=np.array(meta), **arrays)


def raises_naming(path, expected_then_got):
    return pytest.raises(
        ValueError, match="^" + re.escape(f"{path}: expected ") + expected_then_got
    )


def test_a_truncated_file(saved):
    path, _, _ = saved
    path.write_bytes(path.read_bytes()[:200])
    with raises_naming(
        path,
        re.escape(
            "an .npz file (a zip archive), got a truncated or damaged file (File is not a zip file)"
        )
        + "$",
    ):
        MLP.load(path)


@pytest.mark.parametrize("content", [b"not a model at all" * 4, pickle.dumps({"W": [1.0]}), b""])
def test_garbage_a_pickle_or_an_empty_file(saved, content):
    path, _, _ = saved
    path.write_bytes(content)
    with raises_naming(path, r"an .npz file \(a zip archive\), got "):
        Sequential.load(path)


def test_a_lone_npy_array(tmp_path):
    path = tmp_path / "w.npy"
    np.save(path, np.ones((2, 3)))
    with raises_naming(
        path,
        re.escape("an .npz file (a zip archive), got a single .npy array of shape (2, 3)") + "$",
    ):
        MLP.load(path)


def test_a_pickled_object_inside(saved):
    path, architecture, arrays = saved
    rewrite(path, {**arrays, "dense0.W": np.array([{"evil": 1}], dtype=object)}, architecture)
    with raises_naming(
        path,
        re.escape(
            "arrays of numbers, got 'dense0.W' that is not one "
            "(Object arrays cannot be loaded when allow_pickle=False)"
        ),
    ):
        MLP.load(path)


@pytest.mark.parametrize(
    "raw, got",
    [
        (
            "[{'type': 'Dense'}]",
            r"JSON in '__architecture__', got \"\[\{'type': 'Dense'\}\]\" "
            r"\(Expecting property name enclosed in double quotes",
        ),
        (
            '{"type": "Dense"}',
            r"a list of layers \[\{'type': \.\.\.\}, \.\.\.\] in '__architecture__', "
            r"got \{'type': 'Dense'\}$",
        ),
        ('[{"type": "Conv2d"}]', r"layer types among \['Dense', 'Dropout', .*\], got 'Conv2d'$"),
    ],
)
def test_bad_architecture_metadata(saved, raw, got):
    path, _, arrays = saved
    rewrite(path, arrays, raw_architecture=raw)
    with raises_naming(path, got):
        MLP.load(path)


def test_no_architecture_at_all(saved):
    path, _, arrays = saved
    np.savez(path, **arrays)
    with raises_naming(
        path,
        re.escape(
            "an .npz file saved with its '__architecture__' entry, got the entries ['dense0.W', "
        ),
    ):
        MLP.load(path)


def test_an_unknown_layer_keyword_or_a_bad_layer_argument(saved):
    path, architecture, arrays = saved
    architecture[0]["units"] = architecture[0].pop("n_out")
    rewrite(path, arrays, architecture)
    with raises_naming(
        path,
        r"arguments that make a Dense, got \{.*'units': 4\} \(.*unexpected "
        r"keyword argument 'units'\)$",
    ):
        MLP.load(path)
    architecture[0]["n_out"] = -4
    del architecture[0]["units"]
    rewrite(path, arrays, architecture)
    with raises_naming(
        path,
        r"arguments that make a Dense, got .* \(n_out: expected an int >= 1, "
        r"got -4\)$",
    ):
        MLP.load(path)


def test_layers_that_do_not_fit_together(saved):
    path, architecture, arrays = saved
    architecture[2]["n_in"] = 5
    rewrite(path, arrays, architecture)
    with raises_naming(
        path,
        re.escape(
            "layers that fit together, got layers: expected dense1 "
            "to take the 4 outputs of dense0, got n_in=5"
        )
        + "$",
    ):
        MLP.load(path)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_weights(saved, bad):
    path, architecture, arrays = saved
    arrays["dense1.b"][1] = bad
    rewrite(path, arrays, architecture)
    with pytest.raises(
        ValueError,
        match="^"
        + re.escape(f"{path}['dense1.b']: expected finite values, got {bad} at index 1")
        + "$",
    ):
        MLP.load(path)


def test_missing_or_misshapen_weights(saved):
    path, architecture, arrays = saved
    rewrite(path, {k: v for k, v in arrays.items() if k != "dense1.W"}, architecture)
    with raises_naming(
        path,
        re.escape(
            "the arrays ['dense0.W', 'dense0.b', 'dense1.W', 'dense1.b'], got no ['dense1.W']"
        )
        + "$",
    ):
        MLP.load(path)
    rewrite(path, {**arrays, "dense1.W": np.zeros((4, 3))}, architecture)
    with raises_naming(path, re.escape("'dense1.W' of shape (4, 2), got shape (4, 3)") + "$"):
        MLP.load(path)


def test_a_missing_file_is_still_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        MLP.load(tmp_path / "nowhere.npz")


def test_the_helpers_for_other_models(tmp_path):
    """What a model other than a network (a DQN) uses: metadata, non-finite bounds, prefixes."""
    path = tmp_path / "agent.npz"
    save_npz(
        path,
        {"q/w": np.ones((2, 3)), "low": np.array([-np.inf, 0.0])},
        {"steps": 7},
        key="__agent__",
    )
    arrays, meta = load_npz(path, key="__agent__", allow_nonfinite=("low",))
    assert meta == {"steps": 7} and sorted(arrays) == ["low", "q/w"]
    with pytest.raises(ValueError, match=re.escape(f"{path}['low']: expected finite values")):
        load_npz(path, key="__agent__")
    with raises_naming(path, re.escape("an .npz file saved with its '__net__' entry")):
        load_npz(path, key="__net__")
    assert check_parameters(path, arrays, {"w": np.zeros((2, 3))}, prefix="q/")["w"].sum() == 6
    with raises_naming(path, re.escape("the arrays ['target/w'], got no ['target/w']")):
        check_parameters(path, arrays, {"w": np.zeros((2, 3))}, prefix="target/")


def _npz_of_members(path, members):
    """An .npz whose members are written verbatim: bytes as they are, arrays as .npy."""
    with zipfile.ZipFile(path, "w") as archive:
        for name, value in members.items():
            if not isinstance(value, bytes):
                buffer = io.BytesIO()
                np.lib.format.write_array(buffer, np.asanyarray(value), allow_pickle=False)
                value = buffer.getvalue()
            archive.writestr(name + ".npy", value)
    return path


@pytest.mark.parametrize(
    "make_bad, dtype",
    [
        (lambda w: np.full(w.shape, "a"), "<U1"),
        (lambda w: np.full(w.shape, b"a"), "|S1"),
        (lambda w: w.astype(complex) + 1j, "complex128"),
        (lambda w: np.zeros(w.shape, dtype=[("a", "f8")]), re.escape("[('a', '<f8')]")),
        (lambda w: np.zeros(w.shape, dtype="M8[s]"), re.escape("datetime64[s]")),
        (lambda w: np.zeros(w.shape, dtype="m8[s]"), re.escape("timedelta64[s]")),
    ],
    ids=["str", "bytes", "complex", "structured", "datetime", "timedelta"],
)
def test_weights_of_a_non_numeric_dtype(saved, make_bad, dtype):
    """They used to reach set_parameters, whose np.copyto raised a TypeError without the file."""
    path, architecture, arrays = saved
    _npz_of_members(
        path,
        {
            **arrays,
            "dense0.W": make_bad(arrays["dense0.W"]),
            "__architecture__": np.array(json.dumps(architecture)),
        },
    )
    with raises_naming(
        path,
        re.escape("arrays of real numbers (bool, int or float), got 'dense0.W' of dtype ")
        + dtype
        + "$",
    ):
        MLP.load(path)


def test_int_weights_are_cast_and_bool_weights_refused(saved):
    """The documented rule of check_parameters: float or int arrays (cast to the network's)."""
    path, architecture, arrays = saved
    rewrite(path, {**arrays, "dense0.W": np.ones(arrays["dense0.W"].shape, int)}, architecture)
    net = MLP.load(path)
    assert net.parameters()["dense0.W"].dtype == np.float64
    assert (net.parameters()["dense0.W"] == 1).all()
    rewrite(path, {**arrays, "dense0.W": np.ones(arrays["dense0.W"].shape, bool)}, architecture)
    with raises_naming(path, re.escape("'dense0.W' of a float or int dtype, got dtype bool") + "$"):
        MLP.load(path)


def test_weights_beyond_the_range_of_a_float32_network(tmp_path):
    path = tmp_path / "net.npz"
    MLP([2, 3, 1], seed=0, dtype=np.float32).save(path)
    with np.load(path) as data:
        entries = {k: data[k] for k in data.files}
    entries["dense0.W"] = entries["dense0.W"].astype(np.float64)
    entries["dense0.W"][0, 0] = 1e300
    np.savez(path, **entries)
    with raises_naming(path, re.escape("'dense0.W' within the range of float32, got 1e+300 in it")):
        MLP.load(path)


@pytest.mark.parametrize(
    "text, error",
    [
        ("[" * 100_000 + "]" * 100_000, "maximum recursion depth"),
        ("1" * 5000, "Exceeds the limit"),
    ],
    ids=["deeply-nested", "5000-digit-int"],
)
def test_metadata_json_that_json_loads_refuses_otherwise(saved, text, error):
    """json.loads raises RecursionError and a plain ValueError, not JSONDecodeError, for
    these; load_npz reads the DQN files too, so this holds for them as well."""
    path, _, arrays = saved
    rewrite(path, arrays, raw_architecture=text)
    with raises_naming(path, r"JSON in '__architecture__', got '.*' \(" + error):
        MLP.load(path)
    np.savez(path, __agent__=np.array(text))
    with raises_naming(path, r"JSON in '__agent__', got "):
        load_npz(path, key="__agent__")


def _huge_npy_member(shape=(10**13,)):
    """A .npy header declaring ``shape`` of float64 (73 TiB) followed by 64 bytes of data."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": shape}
    )
    return header.getvalue() + b"\0" * 64


@pytest.mark.parametrize("name", ["dense0.W", "__architecture__"])
def test_a_member_declaring_more_than_it_holds_is_refused_before_allocating(saved, name):
    """NumPy allocates what a header declares before reading: a MemoryError, no file name."""
    path, architecture, arrays = saved
    members = {**arrays, "__architecture__": np.array(json.dumps(architecture))}
    members[name] = _huge_npy_member()
    _npz_of_members(path, members)
    with raises_naming(
        path,
        re.escape(
            f"arrays no larger than their data, got {name!r} declaring shape (10000000000000,) "
            "of float64 (80000000000000 bytes) in 64 bytes"
        )
        + "$",
    ):
        MLP.load(path)


def test_a_member_that_is_not_an_npy_array(saved):
    path, architecture, arrays = saved
    _npz_of_members(
        path,
        {**arrays, "notes": b"hello", "__architecture__": np.array(json.dumps(architecture))},
    )
    with raises_naming(path, re.escape("arrays of numbers, got 'notes' that is not a .npy array")):
        MLP.load(path)


def test_a_zip_directory_that_lies_about_a_member_size(saved):
    path, _, _ = saved
    raw = bytearray(path.read_bytes())
    # the central directory's uncompressed size of the first member, made 10**12
    entry = raw.index(b"PK\x01\x02")
    raw[entry + 24 : entry + 28] = (10**9).to_bytes(4, "little")
    path.write_bytes(bytes(raw))
    with raises_naming(
        path, re.escape("an intact .npz file, got ") + r"'.*' declaring 1000000000 "
    ):
        MLP.load(path)


def test_a_truncated_file_leaves_no_file_open(saved):
    """np.load(path) opened the file itself and left it open when the zip was damaged."""
    path, _, _ = saved
    path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        with pytest.raises(ValueError):
            MLP.load(path)
        gc.collect()
    assert not [w for w in caught if issubclass(w.category, ResourceWarning)]


def test_a_directory(tmp_path):
    with raises_naming(tmp_path, re.escape("an .npz file (a zip archive), got a directory") + "$"):
        MLP.load(tmp_path)
