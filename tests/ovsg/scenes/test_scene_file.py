"""Scene files (format version 1): parsing, validation messages, round trip, the bundled demo."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ovsg.graph.box import AGENT_SIZE
from ovsg.graph.types import NODE_TYPES, NodeType
from ovsg.scenes import DEMO_SCENE
from ovsg.scenes.scene_file import SceneFileError, load_scene_file, parse_scene, scene_to_dict
from ovsg.scenes.spec import SceneSpec

SRC = "kitchen.json"
UNIT = {"min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 1.0]}


@pytest.fixture
def robot_type(monkeypatch: pytest.MonkeyPatch) -> str:
    """A node type registered for the duration of one test only."""
    monkeypatch.setitem(NODE_TYPES._entries, "robot", NodeType("robot", "name", "a test robot"))
    return "robot"


def valid_doc() -> dict[str, Any]:
    """A small scene using every kind of entry; a fresh copy per call."""
    return {
        "format": "ovsg-scene",
        "version": 1,
        "name": "tiny kitchen",
        "objects": [
            {"id": 1, "label": "table", "box": {"min": [0.0, 0.0, 0.0], "max": [2.0, 1.0, 0.75]}},
            {
                "id": 2,
                "label": " cup ",
                "box": {"center": [0.5, 0.5, 0.8], "size": [0.1, 0.1, 0.1]},
                "feature": [0.0, 3.0, 4.0],
                "points": [7, 8, 9],
                "front": [0.0, -2.0],
                "color": [200, 30, 30.5],
            },
        ],
        "agents": [
            {"id": "zoro", "name": "Zoro", "position": [3.0, 1.0, 0.0]},
            {"id": "nami", "name": "Nami", "box": {"min": [4.0, 0.0, 0.0], "max": [4.4, 0.4, 1.6]}, "front": [1, 0]},
        ],
        "regions": [{"id": "kitchen", "name": "kitchen", "box": {"min": [0, 0, 0], "max": [5, 4, 3]}}],
        "relations": [
            {"subject": "zoro", "predicate": "likes", "object": 2, "type": "abstract"},
            {"subject": "nami", "predicate": " owns ", "object": "2"},
        ],
    }


def error(where: str, word: str, source: str = SRC) -> Any:
    """``pytest.raises`` for a message that names the source, the entry and the problem."""
    return pytest.raises(SceneFileError, match=rf"^{re.escape(source)}: {re.escape(where)}: .*{word}")


def by_key(spec: SceneSpec) -> dict[str, Any]:
    return {n.key: n for n in spec.nodes}


# --------------------------------------------------------------------------- valid documents
def test_valid_document_nodes_and_types() -> None:
    spec = parse_scene(valid_doc(), source=SRC)
    assert spec.name == "tiny kitchen"
    assert [(n.id, n.type) for n in spec.nodes] == [
        (1, "object"),
        (2, "object"),
        ("zoro", "agent"),
        ("nami", "agent"),
        ("kitchen", "region"),
    ]
    nodes = by_key(spec)
    assert nodes["2"].text == "cup"  # label stripped
    assert nodes["zoro"].text == "Zoro"
    assert nodes["kitchen"].text == "kitchen"


def test_box_from_min_max_and_center_size() -> None:
    nodes = by_key(parse_scene(valid_doc(), source=SRC))
    np.testing.assert_allclose(nodes["1"].box, [0.0, 0.0, 0.0, 2.0, 1.0, 0.75])
    np.testing.assert_allclose(nodes["2"].box, [0.45, 0.45, 0.75, 0.55, 0.55, 0.85])
    assert nodes["1"].box.shape == (6,)


def test_feature_points_and_front() -> None:
    nodes = by_key(parse_scene(valid_doc(), source=SRC))
    cup = nodes["2"]
    assert cup.feature is not None and cup.feature.dtype == np.float32
    np.testing.assert_allclose(cup.feature, [0.0, 3.0, 4.0])
    assert cup.points is not None and cup.points.tolist() == [7, 8, 9]
    np.testing.assert_allclose(cup.facing, [0.0, -1.0])  # normalised to a unit vector
    np.testing.assert_allclose(nodes["nami"].facing, [1.0, 0.0])
    np.testing.assert_allclose(cup.color, [200.0, 30.0, 30.5])
    table = nodes["1"]
    assert table.feature is None and table.points is None and table.facing is None and table.color is None


def test_agent_position_gives_person_sized_box_standing_on_it() -> None:
    zoro = by_key(parse_scene(valid_doc(), source=SRC))["zoro"]
    w, d, h = AGENT_SIZE
    np.testing.assert_allclose(zoro.box, [3.0 - w / 2, 1.0 - d / 2, 0.0, 3.0 + w / 2, 1.0 + d / 2, 0.0 + h])
    np.testing.assert_allclose((zoro.box[:2] + zoro.box[3:5]) / 2, [3.0, 1.0])  # centred over the point
    assert zoro.box[2] == 0.0  # feet on the floor point, not centred on it


def test_agent_box_is_used_as_given() -> None:
    nami = by_key(parse_scene(valid_doc(), source=SRC))["nami"]
    np.testing.assert_allclose(nami.box, [4.0, 0.0, 0.0, 4.4, 0.4, 1.6])


def test_relations_reference_node_keys_and_default_to_abstract() -> None:
    spec = parse_scene(valid_doc(), source=SRC)
    assert [(r.subject, r.predicate, r.object, r.type) for r in spec.relations] == [
        ("zoro", "likes", "2", "abstract"),
        ("nami", "owns", "2", "abstract"),  # int 2 and "2" name the same node; predicate stripped
    ]


def test_custom_node_type(robot_type: str) -> None:
    doc = valid_doc()
    doc["nodes"] = [{"id": "r2", "type": "Robot", "name": "R2", "box": UNIT, "front": [0, 1]}]
    doc["relations"].append({"subject": "zoro", "predicate": "commands", "object": "r2"})
    spec = parse_scene(doc, source=SRC)
    r2 = by_key(spec)["r2"]
    assert r2.type == robot_type and r2.text == "R2"
    np.testing.assert_allclose(r2.facing, [0.0, 1.0])
    assert spec.relations[-1].object == "r2"


def test_name_defaults_to_file_stem(tmp_path: Path) -> None:
    doc = valid_doc()
    del doc["name"]
    path = tmp_path / "my_flat.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    spec = load_scene_file(path)
    assert spec.name == "my_flat"
    assert len(spec.nodes) == 5


def test_format_and_version_are_optional() -> None:
    doc = valid_doc()
    del doc["format"], doc["version"]
    assert len(parse_scene(doc, source=SRC).nodes) == 5


def test_round_trip_through_scene_to_dict(robot_type: str) -> None:
    doc = valid_doc()
    doc["nodes"] = [{"id": 40, "type": "robot", "name": "R2", "box": UNIT}]
    spec = parse_scene(doc, source=SRC)
    written = scene_to_dict(spec)
    again = parse_scene(json.loads(json.dumps(written)), source="again.json")  # must be plain JSON
    assert again.name == spec.name
    assert [(n.id, n.type, n.text) for n in again.nodes] == [(n.id, n.type, n.text) for n in spec.nodes]
    for a, b in zip(spec.nodes, again.nodes):
        np.testing.assert_allclose(b.box, a.box, atol=1e-4)
        for field in ("facing", "feature", "points", "color"):
            x, y = getattr(a, field), getattr(b, field)
            assert (x is None) == (y is None), (a.id, field)
            if x is not None:
                np.testing.assert_allclose(y, x, atol=1e-4)
    assert again.relations == spec.relations


def test_bundled_demo_scene_loads() -> None:
    spec = load_scene_file(DEMO_SCENE)
    types = [n.type for n in spec.nodes]
    assert types.count("object") == 16
    assert types.count("agent") == 3
    assert types.count("region") == 2
    assert len(spec.relations) == 5
    assert sum(n.text == "cup" for n in spec.nodes) == 4


# --------------------------------------------------------------------------- file-level errors
def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="nope.json"):
        load_scene_file(tmp_path / "nope.json")


def test_not_json(tmp_path: Path) -> None:
    path = tmp_path / "broken.json"
    path.write_text('{"objects": [', encoding="utf-8")
    with pytest.raises(SceneFileError, match=rf"^{re.escape(str(path))}: .*not valid JSON"):
        load_scene_file(path)


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "binary.json"
    path.write_bytes(b"\xff\xfe{")
    with pytest.raises(SceneFileError, match=rf"^{re.escape(str(path))}: .*not valid JSON"):
        load_scene_file(path)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_nan_literal_in_file(tmp_path: Path, literal: str) -> None:
    path = tmp_path / "nan.json"
    text = json.dumps(valid_doc()).replace('"max": [2.0, 1.0, 0.75]', f'"max": [2.0, {literal}, 0.75]')
    assert literal in text
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SceneFileError, match=rf"^{re.escape(str(path))}: .*(NaN|Infinity|infinite)"):
        load_scene_file(path)


def test_nan_literal_in_file_names_the_entry(tmp_path: Path) -> None:
    path = tmp_path / "nan.json"
    path.write_text(json.dumps(valid_doc()).replace("[2.0, 1.0, 0.75]", "[2.0, NaN, 0.75]"), encoding="utf-8")
    with error("objects[0]", "NaN", source=str(path)):
        load_scene_file(path)


def test_error_from_file_names_the_path(tmp_path: Path) -> None:
    doc = valid_doc()
    doc["objects"][1]["label"] = ""
    path = tmp_path / "flat.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    with error("objects[1]", "label must be a non-empty", source=str(path)):
        load_scene_file(path)


# --------------------------------------------------------------------------- entry-level errors
def _set(section: str, i: int, **fields: Any) -> Callable[[dict[str, Any]], None]:
    def edit(doc: dict[str, Any]) -> None:
        doc[section][i].update(fields)

    return edit


def _drop(section: str, i: int, field: str) -> Callable[[dict[str, Any]], None]:
    def edit(doc: dict[str, Any]) -> None:
        del doc[section][i][field]

    return edit


def _top(**fields: Any) -> Callable[[dict[str, Any]], None]:
    return lambda doc: doc.update(fields)


def _box(lo: list[float], hi: list[float]) -> dict[str, list[float]]:
    return {"min": lo, "max": hi}


NAN, INF = float("nan"), float("inf")

ERRORS = {
    "wrong format": (_top(format="ply"), "top level", "'format' is 'ply'"),
    "wrong version": (_top(version=2), "top level", "'version' is 2.*version 1"),
    "version as string": (_top(version="1"), "top level", "'version' is '1'"),
    "unknown top-level field": (_top(colour="red"), "top level", "unknown field.*colour"),
    "name not a string": (_top(name=3), "top level", "'name' must be a string"),
    "section not a list": (_top(objects={"id": 1}), "objects", "must be a list"),
    "relations not a list": (_top(relations={}), "relations", "must be a list"),
    "entry not an object": (lambda d: d["objects"].append([1, "cup"]), "objects[2]", "must be a JSON object"),
    "unknown field in an entry": (_set("objects", 1, colour="red"), "objects[1]", "unknown field.*colour"),
    "unknown field in an agent": (_set("agents", 0, label="x"), "agents[0]", "unknown field.*label"),
    "missing label": (_drop("objects", 1, "label"), "objects[1]", "missing field.*label"),
    "missing id": (_drop("agents", 1, "id"), "agents[1]", "missing field.*id"),
    "region missing box": (_drop("regions", 0, "box"), "regions[0]", "missing field.*box"),
    "object without box": (_drop("objects", 0, "box"), "objects[0]", "needs a 'box'"),
    "agent without box or position": (_drop("agents", 1, "box"), "agents[1]", "needs a 'box' or a 'position'"),
    "relation missing predicate": (
        lambda d: d["relations"][0].pop("predicate"),
        "relations[0]",
        "missing field.*predicate",
    ),
    "unknown field in a relation": (
        lambda d: d["relations"][1].update(weight=1),
        "relations[1]",
        "unknown field.*weight",
    ),
    "NaN in box": (_set("objects", 1, box=_box([0, NAN, 0], [1, 1, 1])), "objects[1]", "box min has a NaN"),
    "NaN in position": (_set("agents", 0, position=[1.0, NAN, 0.0]), "agents[0]", "position has a NaN"),
    "NaN in feature": (_set("objects", 1, feature=[1.0, NAN]), "objects[1]", "feature has a NaN"),
    "colour of two numbers": (
        _set("objects", 1, color=[10, 20]),
        "objects[1]",
        r"'color' \(\[r, g, b\], 0-255\) must be 3",
    ),
    "colour as a name": (_set("objects", 0, color="red"), "objects[0]", "'color'.*must be 3 numbers"),
    "colour above 255": (_set("objects", 1, color=[0, 256, 0]), "objects[1]", "'color' values must lie in 0-255"),
    "negative colour": (_set("objects", 1, color=[-1, 0, 0]), "objects[1]", "'color' values must lie in 0-255"),
    "NaN in colour": (_set("objects", 1, color=[1.0, NAN, 0.0]), "objects[1]", "'color'.*has a NaN"),
    "colour on an agent": (_set("agents", 0, color=[1, 2, 3]), "agents[0]", "unknown field.*color"),
    "infinite box": (
        _set("objects", 0, box=_box([0, 0, 0], [1, INF, 1])),
        "objects[0]",
        "box max has a NaN or infinite",
    ),
    "infinite size": (
        _set("objects", 0, box={"center": [0, 0, 0], "size": [1, 1, -INF]}),
        "objects[0]",
        "box size has a NaN or infinite",
    ),
    "min > max": (_set("objects", 1, box=_box([0, 2, 0], [1, 1, 1])), "objects[1]", "min > max on axis y"),
    "zero-size box": (_set("objects", 0, box=_box([0, 0, 1], [1, 1, 1])), "objects[0]", "zero size on axis z"),
    "zero size from center/size": (
        _set("regions", 0, box={"center": [0, 0, 0], "size": [1, 0, 1]}),
        "regions[0]",
        "zero size on axis y",
    ),
    "negative size": (
        _set("objects", 1, box={"center": [0, 0, 0], "size": [1, -1, 1]}),
        "objects[1]",
        "negative extent",
    ),
    "box with min/max and center/size": (
        _set("objects", 0, box={"min": [0, 0, 0], "max": [1, 1, 1], "center": [0, 0, 0], "size": [1, 1, 1]}),
        "objects[0]",
        "exactly min\\+max or center\\+size",
    ),
    "box with min and size": (
        _set("objects", 0, box={"min": [0, 0, 0], "size": [1, 1, 1]}),
        "objects[0]",
        "exactly min\\+max or center\\+size",
    ),
    "box as a list": (_set("objects", 0, box=[0, 0, 0, 1, 1, 1]), "objects[0]", "'box' must be an object"),
    "box with two coordinates": (
        _set("objects", 0, box=_box([0, 0], [1, 1])),
        "objects[0]",
        "box min must be 3 numbers",
    ),
    "box with a string": (_set("objects", 0, box=_box([0, "0", 0], [1, 1, 1])), "objects[0]", "only numbers"),
    "box with a bool": (_set("objects", 0, box=_box([0, True, 0], [1, 2, 1])), "objects[0]", "only numbers"),
    "duplicate id": (_set("objects", 1, id=1), "objects[1]", "duplicate id 1 .*objects\\[0\\]"),
    "duplicate id across sections": (_set("regions", 0, id="zoro"), "regions[0]", "duplicate id 'zoro'.*agents\\[0\\]"),
    "duplicate id int vs string": (
        lambda d: (d["objects"][0].update(id=12), d["agents"][0].update(id="12")),
        "agents[0]",
        "duplicate id '12'.*objects\\[0\\]",
    ),
    "dangling relation object": (
        lambda d: d["relations"][1].update(object=99),
        "relations[1]",
        "'object' is 99, which is not the id of any node",
    ),
    "dangling relation subject": (
        lambda d: d["relations"][0].update(subject="sanji"),
        "relations[0]",
        "'subject' is 'sanji'.*not the id",
    ),
    "spatial relation": (
        lambda d: d["relations"][1].update(type="spatial"),
        "relations[1]",
        "spatial relations come from the boxes",
    ),
    "unknown relation type": (
        lambda d: d["relations"][0].update(type="magic"),
        "relations[0]",
        "unknown relation type 'magic'.*abstract",
    ),
    "empty predicate": (lambda d: d["relations"][0].update(predicate="  "), "relations[0]", "'predicate' must be"),
    "bool relation end": (
        lambda d: d["relations"][0].update(subject=True),
        "relations[0]",
        "'subject' must be a node id",
    ),
    "unknown node type": (
        lambda d: d.update(nodes=[{"id": "r", "type": "spaceship", "name": "R", "box": UNIT}]),
        "nodes[0]",
        "unknown node type 'spaceship'.*object",
    ),
    "empty label": (_set("objects", 1, label="   "), "objects[1]", "label must be a non-empty string"),
    "empty agent name": (_set("agents", 1, name=""), "agents[1]", "name must be a non-empty string"),
    "bool as id": (_set("objects", 0, id=True), "objects[0]", "'id' must be an integer or a non-empty string"),
    "float as id": (_set("objects", 0, id=1.5), "objects[0]", "'id' must be an integer"),
    "empty id": (_set("regions", 0, id=""), "regions[0]", "'id' must be an integer or a non-empty string"),
    "zero front": (_set("objects", 1, front=[0.0, 0.0]), "objects[1]", "'front'.*zero vector"),
    "3D front": (_set("objects", 1, front=[0.0, 1.0, 0.0]), "objects[1]", "front must be 2 numbers"),
    "all-zero feature": (_set("objects", 1, feature=[0.0, 0.0, 0.0]), "objects[1]", "feature is all zeros"),
    "empty feature": (_set("objects", 1, feature=[]), "objects[1]", "feature must be a non-empty list"),
    "features of two lengths": (
        _set("objects", 0, feature=[1.0, 2.0]),
        "objects[1]",
        "feature has 3 numbers but objects.0.'s has 2",
    ),
    "negative point index": (_set("objects", 1, points=[1, -2]), "objects[1]", "non-negative integer point"),
    "float point index": (_set("objects", 1, points=[1.0]), "objects[1]", "non-negative integer point"),
}


@pytest.mark.parametrize("edit, where, word", ERRORS.values(), ids=ERRORS.keys())
def test_invalid_entry_is_reported(edit: Callable[[dict[str, Any]], None], where: str, word: str) -> None:
    doc = valid_doc()
    edit(doc)
    with error(where, word):
        parse_scene(doc, source=SRC)


@pytest.mark.parametrize("data", [[], "scene", 3, None], ids=["list", "string", "number", "null"])
def test_top_level_not_an_object(data: Any) -> None:
    with error("top level", "must be a JSON object"):
        parse_scene(data, source=SRC)


@pytest.mark.parametrize(
    "data",
    [{}, {"objects": [], "agents": [], "relations": []}, {"format": "ovsg-scene", "version": 1, "name": "x"}],
    ids=["empty", "empty sections", "header only"],
)
def test_empty_scene(data: dict[str, Any]) -> None:
    with error("top level", "no objects, agents, regions or nodes"):
        parse_scene(data, source=SRC)


def test_first_problem_wins_and_later_entries_are_not_reached() -> None:
    doc = valid_doc()
    doc["objects"][0]["label"] = ""
    doc["objects"][1]["box"] = _box([0, 2, 0], [1, 1, 1])
    with error("objects[0]", "label"):
        parse_scene(doc, source=SRC)


def test_scene_file_error_is_a_value_error() -> None:
    assert issubclass(SceneFileError, ValueError)
