"""Saved networks: every way a file can be wrong is one ValueError naming the file."""

import json
import pickle
import re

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
