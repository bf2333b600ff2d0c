"""The restricted unpickler reads what numpy and networkx pickle, and runs nothing a pickle names besides."""

from __future__ import annotations

import gzip
import os
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ovsg.scenes.formats.safe_pickle import PickledObject, load_pickle
from ovsg.scenes.scene_file import SceneFileError


class _Touch:
    """Unpickling this runs ``os.system`` (with the plain unpickler)."""

    def __init__(self, target: Path) -> None:
        self.target = target

    def __reduce__(self):
        return os.system, (f"touch {self.target}",)


class _Spawn:
    def __init__(self, target: Path) -> None:
        self.target = target

    def __reduce__(self):
        return subprocess.call, (["touch", str(self.target)],)


@pytest.mark.parametrize("payload", [_Touch, _Spawn])
def test_a_pickle_that_would_run_a_command_is_refused_and_runs_nothing(tmp_path: Path, payload) -> None:
    marker = tmp_path / "pwned"
    evil = tmp_path / "map.pkl.gz"
    with gzip.open(evil, "wb") as f:
        pickle.dump({"objects": [payload(marker)]}, f)
    with pytest.raises(SceneFileError) as err:
        load_pickle(evil, "a ConceptGraphs map")
    message = str(err.value)
    assert "\n" not in message
    assert str(evil) in message and "refused" in message
    assert ("posix.system" in message) or ("subprocess.call" in message)
    assert not marker.exists()


def test_builtins_that_run_code_are_refused(tmp_path: Path) -> None:
    evil = tmp_path / "eval.pkl"
    evil.write_bytes(b"cbuiltins\neval\n(S'1+1'\ntR.")  # protocol 0: builtins.eval('1+1')
    with pytest.raises(SceneFileError, match="builtins.eval"):
        load_pickle(evil, "an OVIR-3D prediction file")


@pytest.mark.parametrize("protocol", [2, 3, 4, 5])
def test_numpy_values_and_containers_load_under_every_protocol(tmp_path: Path, protocol: int) -> None:
    value = {
        "f64": np.arange(6, dtype=np.float64).reshape(2, 3),
        "f16": np.ones(4, dtype=np.float16),
        "i32": np.arange(3, dtype=np.int32),
        "mask": np.eye(2, dtype=bool),
        "scalar": np.float32(0.5),
        "objects": np.array([None, "a"], dtype=object),
        "plain": [1, 2.5, "x", None, (3, 4), {5, 6}],
    }
    path = tmp_path / "values.pkl"
    path.write_bytes(pickle.dumps(value, protocol=protocol))
    loaded = load_pickle(path, "a test file")
    for key in ("f64", "f16", "i32", "mask"):
        np.testing.assert_array_equal(loaded[key], value[key])
        assert loaded[key].dtype == value[key].dtype
    assert loaded["scalar"] == np.float32(0.5) and loaded["objects"].tolist() == [None, "a"]
    assert loaded["plain"] == value["plain"]


def test_a_networkx_graph_becomes_inert_state(tmp_path: Path) -> None:
    import networkx as nx

    graph = nx.DiGraph()
    graph.add_node(0)
    graph.nodes[0]["pt_indices"] = np.arange(3, dtype=np.int32)  # touching .nodes caches a NodeView in the pickle
    path = tmp_path / "graph.pkl"
    path.write_bytes(pickle.dumps(graph))
    loaded = load_pickle(path, "an OVIR-3D prediction file")
    assert isinstance(loaded, PickledObject)
    np.testing.assert_array_equal(loaded.state["_node"][0]["pt_indices"], [0, 1, 2])


def test_an_array_is_rebuilt_only_from_an_empty_one(tmp_path: Path) -> None:
    """numpy always pickles ``_reconstruct(ndarray, (0,), ...)``; a huge shape there would allocate unread memory."""
    crafted = pickle.dumps(np.zeros(2)).replace(b"K\x00\x85", b"J\x00\x00\x00\x40\x85")  # shape (0,) -> (2**30,)
    assert crafted != pickle.dumps(np.zeros(2))
    path = tmp_path / "huge.pkl"
    path.write_bytes(crafted)
    with pytest.raises(SceneFileError, match="empty ndarray"):
        load_pickle(path, "a test file")


def test_a_file_that_is_not_a_pickle_is_named(tmp_path: Path) -> None:
    path = tmp_path / "notes.pkl.gz"
    with gzip.open(path, "wb") as f:
        f.write(b"just some text\n")
    with pytest.raises(SceneFileError, match="not a readable pickle of a ConceptGraphs map"):
        load_pickle(path, "a ConceptGraphs map")
