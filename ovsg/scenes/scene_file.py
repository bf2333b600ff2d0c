"""The ovsg scene file, format version 1 (JSON). See docs/scene_format.md.

Every problem is reported as ``SceneFileError`` naming the file, the entry and
what is wrong; nothing reaches the graph unchecked.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.graph.box import box_from_center_size, box_from_min_max, box_from_position, box_problem
from ovsg.graph.scene_graph import Node, Relation
from ovsg.graph.types import NODE_TYPES, node_type, relation_type
from ovsg.quoting import excerpt
from ovsg.scenes.spec import SceneSpec

FORMAT = "ovsg-scene"
VERSION = 1

_TOP_FIELDS = {"format", "version", "name", "objects", "agents", "regions", "nodes", "relations"}
_BOX_FIELDS = {"min", "max", "center", "size"}
_FIELDS = {
    "objects": ({"id", "label"}, {"box", "feature", "points", "front", "color"}),
    "agents": ({"id", "name"}, {"box", "position", "front"}),
    "regions": ({"id", "name", "box"}, set()),
    "nodes": ({"id", "type", "name", "box"}, {"feature", "front"}),
}
_RELATION_FIELDS = ({"subject", "predicate", "object"}, {"type"})

# Limits (docs/scene_format.md, "Limits"): what a scene file may hold before it is refused unread.
#: Largest scene file read (bytes); a 10,000-object scene with 512-d features is about 60 MB.
MAX_FILE_BYTES = 256 * 2**20
#: Deepest nesting of arrays and objects; the format itself needs 4 (top, objects, entry, box, min).
MAX_DEPTH = 32
#: Largest absolute coordinate or box size, in metres (100 km: a city block is 0.1 km).
MAX_COORDINATE = 1e5
#: Longest label, name, id or predicate, in characters.
MAX_TEXT_LENGTH = 200
_JSON_STRING = re.compile(r'"(?:[^"\\]|\\.)*"')


class SceneFileError(ValueError):
    """A scene file that cannot be loaded; the message names file, entry and problem."""


def load_scene_file(path: str | Path) -> SceneSpec:
    """Read and validate a scene file."""
    path = Path(path)
    if path.is_dir():
        raise SceneFileError(f"{path} is a folder; pass a scene JSON file (docs/scene_format.md)")
    if not path.is_file():
        raise FileNotFoundError(f"scene file {str(path)!r} does not exist")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise SceneFileError(f"{path}: {size:,} bytes; a scene file holds at most {MAX_FILE_BYTES:,}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise SceneFileError(f"{path}: not valid JSON ({err})") from None
    return parse_scene(decode_json(text, str(path)), source=str(path))


def decode_json(text: str, source: str) -> Any:
    """``json.loads`` that refuses nesting deeper than ``MAX_DEPTH`` before decoding (no RecursionError)."""
    depth = nesting_depth(text)
    if depth > MAX_DEPTH:
        raise SceneFileError(f"{source}: nested {depth:,} levels deep; a scene file nests at most {MAX_DEPTH}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise SceneFileError(f"{source}: not valid JSON ({err})") from None


def nesting_depth(text: str) -> int:
    """The deepest nesting of JSON arrays and objects in ``text`` (brackets inside strings do not count)."""
    bare = np.frombuffer(_JSON_STRING.sub('""', text).encode("utf-8"), dtype=np.uint8)
    step = np.isin(bare, (ord("["), ord("{"))).astype(np.int64) - np.isin(bare, (ord("]"), ord("}")))
    return int(np.cumsum(step).max(initial=0))


def parse_scene(data: Any, source: str = "<scene>") -> SceneSpec:
    """Validate a decoded scene document and turn it into a ``SceneSpec``."""
    fail = _failer(source)
    if not isinstance(data, dict):
        fail("top level", "must be a JSON object")
    _check_fields(data, set(), _TOP_FIELDS, fail, "top level")
    if data.get("format", FORMAT) != FORMAT:
        fail("top level", f"'format' is {excerpt(data['format'])}, expected {FORMAT!r}")
    version = data.get("version", VERSION)
    if type(version) is not int or version != VERSION:
        fail("top level", f"'version' is {excerpt(data['version'])}; this ovsg reads version {VERSION}")

    nodes: list[Node] = []
    seen: dict[str, str] = {}
    first_feature: tuple[str, int] | None = None
    for section in ("objects", "agents", "regions", "nodes"):
        entries = data.get(section, [])
        if not isinstance(entries, list):
            fail(section, "must be a list")
        for i, entry in enumerate(entries):
            where = f"{section}[{i}]"
            if not isinstance(entry, dict):
                fail(where, "must be a JSON object")
            required, optional = _FIELDS[section]
            _check_fields(entry, required, required | optional, fail, where)
            node = _parse_node(section, entry, lambda msg, w=where: fail(w, msg))
            if node.key in seen:
                fail(where, f"duplicate id {node.id!r} (already used by {seen[node.key]})")
            seen[node.key] = where
            first_feature = _check_feature_length(node, where, first_feature, fail)
            nodes.append(node)
    if not nodes:
        fail("top level", "the scene has no objects, agents, regions or nodes")

    relations = []
    entries = data.get("relations", [])
    if not isinstance(entries, list):
        fail("relations", "must be a list")
    for i, entry in enumerate(entries):
        where = f"relations[{i}]"
        if not isinstance(entry, dict):
            fail(where, "must be a JSON object")
        _check_fields(entry, _RELATION_FIELDS[0], _RELATION_FIELDS[0] | _RELATION_FIELDS[1], fail, where)
        relations.append(_parse_relation(entry, seen, lambda msg, w=where: fail(w, msg)))
    name = data.get("name", Path(source).stem)
    if not isinstance(name, str):
        fail("top level", "'name' must be a string")
    return SceneSpec(name=name, nodes=nodes, relations=relations)


# --------------------------------------------------------------------------- entries
def _parse_node(section: str, entry: dict[str, Any], fail: Callable[[str], None]) -> Node:
    node_id = entry["id"]
    if isinstance(node_id, bool) or not isinstance(node_id, (int, str)) or node_id == "":
        fail(f"'id' must be an integer or a non-empty string, got {excerpt(node_id)}")
    _check_length(node_id, "id", fail)
    text = entry["label"] if section == "objects" else entry["name"]
    what = "label" if section == "objects" else "name"
    if not isinstance(text, str) or not text.strip():
        fail(f"{what} must be a non-empty string")
    _check_length(text, what, fail)
    if section == "nodes":
        if not isinstance(entry["type"], str) or entry["type"] not in NODE_TYPES:
            fail(f"unknown node type {excerpt(entry['type'])}; registered types: {', '.join(NODE_TYPES.names())}")
        type_name = node_type(entry["type"]).name
    else:
        type_name = {"objects": "object", "agents": "agent", "regions": "region"}[section]

    if "box" in entry:
        box = _parse_box(entry["box"], fail)
    elif "position" in entry:
        position = _vector(entry["position"], 3, "position", fail)
        _check_range(np.asarray(position), "position", fail)
        box = box_from_position(position)
    else:
        fail("needs a 'box'" + (" or a 'position'" if section == "agents" else ""))
    feature = None
    if "feature" in entry:
        feature = np.asarray(_vector(entry["feature"], None, "feature", fail), dtype=np.float32)
        if not np.any(feature):
            fail("feature is all zeros")
    points = None
    if "points" in entry:
        pts = entry["points"]
        if not isinstance(pts, list) or not all(isinstance(p, int) and not isinstance(p, bool) and p >= 0 for p in pts):
            fail("'points' must be a list of non-negative integer point indices")
        points = np.asarray(pts, dtype=np.int64)
    facing = None
    if "front" in entry:
        front = np.asarray(_vector(entry["front"], 2, "front", fail))
        norm = float(np.linalg.norm(front))
        if norm == 0:
            fail("'front' (the xy direction the object faces) is a zero vector")
        facing = front / norm
    color = None
    if "color" in entry:
        color = np.asarray(_vector(entry["color"], 3, "'color' ([r, g, b], 0-255)", fail))
        if np.any((color < 0) | (color > 255)):
            fail(f"'color' values must lie in 0-255 (sRGB), got {entry['color']!r}")
    text = text.strip()
    return Node(node_id, type_name, text, box, facing=facing, feature=feature, points=points, color=color)


def _parse_box(box: Any, fail: Callable[[str], None]) -> np.ndarray:
    if not isinstance(box, dict):
        fail("'box' must be an object with min/max or center/size")
    keys = set(box)
    arr = np.zeros(6)
    if keys == {"min", "max"}:
        arr = box_from_min_max(_vector(box["min"], 3, "box min", fail), _vector(box["max"], 3, "box max", fail))
    elif keys == {"center", "size"}:
        size = _vector(box["size"], 3, "box size", fail)
        if any(s < 0 for s in size):
            fail(f"box size has a negative extent: {size}")
        arr = box_from_center_size(_vector(box["center"], 3, "box center", fail), size)
    else:
        fail(f"'box' must have exactly min+max or center+size, got {sorted(keys & _BOX_FIELDS) or sorted(keys)}")
    _check_range(arr, "box", fail)
    problem = box_problem(arr)
    if problem:
        fail(problem)
    return arr


def _check_feature_length(
    node: Node, where: str, first: tuple[str, int] | None, fail: Callable[[str, str], None]
) -> tuple[str, int] | None:
    """Every instance feature of a scene comes from one model, so all have one length; the first one seen is kept."""
    if node.feature is None:
        return first
    if first is not None and node.feature.size != first[1]:
        fail(
            where, f"feature has {node.feature.size} numbers but {first[0]}'s has {first[1]}; one model makes them all"
        )
    return first or (where, node.feature.size)


def _parse_relation(entry: dict[str, Any], ids: dict[str, str], fail: Callable[[str], None]) -> Relation:
    predicate = entry["predicate"]
    if not isinstance(predicate, str) or not predicate.strip():
        fail("'predicate' must be a non-empty string")
    _check_length(predicate, "predicate", fail)
    type_name = entry.get("type", "abstract")
    try:
        rtype = relation_type(type_name)
    except ValueError as err:
        fail(str(err))
    if rtype.encoder == "pose":
        fail(f"type {excerpt(type_name)}: spatial relations come from the boxes; state only abstract ones")
    ends = []
    for end in ("subject", "object"):
        ref = entry[end]
        if isinstance(ref, bool) or not isinstance(ref, (int, str)):
            fail(f"'{end}' must be a node id, got {excerpt(ref)}")
        if str(ref) not in ids:
            fail(f"'{end}' is {excerpt(ref)}, which is not the id of any node in this file")
        ends.append(str(ref))
    if ends[0] == ends[1]:
        fail(f"relates node {excerpt(entry['subject'])} to itself")
    return Relation(subject=ends[0], predicate=predicate.strip(), object=ends[1], type=rtype.name)


# --------------------------------------------------------------------------- helpers
def _vector(value: Any, length: int | None, what: str, fail: Callable[[str], None]) -> list[float]:
    if not isinstance(value, list) or (length is not None and len(value) != length) or not value:
        want = f"{length} numbers" if length else "a non-empty list of numbers"
        fail(f"{what} must be {want}, got {excerpt(value)}")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        fail(f"{what} must contain only numbers, got {excerpt(value)}")
    if not all(math.isfinite(v) for v in value):
        fail(f"{what} has a NaN or infinite value")
    return [float(v) for v in value]


def _check_range(values: np.ndarray, what: str, fail: Callable[[str], None]) -> None:
    """Coordinates and extents beyond ``MAX_COORDINATE`` are refused: they overflow the geometry downstream."""
    if np.any(np.abs(values) > MAX_COORDINATE):
        fail(f"{what} has a coordinate beyond {MAX_COORDINATE:g} m (ovsg scenes are in metres; docs/scene_format.md)")


def _check_length(value: Any, what: str, fail: Callable[[str], None]) -> None:
    if isinstance(value, str) and len(value) > MAX_TEXT_LENGTH:
        fail(f"{what} {excerpt(value)} is longer than {MAX_TEXT_LENGTH} characters")


def _check_fields(
    entry: dict[str, Any], required: set[str], allowed: set[str], fail: Callable[[str, str], None], where: str
) -> None:
    missing = sorted(required - set(entry))
    if missing:
        fail(where, f"missing field(s) {', '.join(missing)}")
    unknown = sorted(set(entry) - allowed)
    if unknown:
        fail(where, f"unknown field(s) {', '.join(unknown)}; allowed: {', '.join(sorted(allowed))}")


def _failer(source: str) -> Callable[[str, str], None]:
    def fail(where: str, message: str) -> None:
        raise SceneFileError(f"{source}: {where}: {message}")

    return fail


def scene_to_dict(spec: SceneSpec) -> dict[str, Any]:
    """The version-1 document for a spec (used to write generated scenes)."""
    sections: dict[str, list[dict[str, Any]]] = {"objects": [], "agents": [], "regions": [], "nodes": []}
    for n in spec.nodes:
        entry: dict[str, Any] = {"id": n.id}
        box = {"min": [round(float(v), 6) for v in n.box[:3]], "max": [round(float(v), 6) for v in n.box[3:]]}
        if n.type == "object":
            entry.update(label=n.text, box=box)
            if n.points is not None:
                entry["points"] = n.points.tolist()
        elif n.type in ("agent", "region"):
            entry.update(name=n.text, box=box)
        else:
            entry.update(type=n.type, name=n.text, box=box)
        if n.feature is not None:
            entry["feature"] = n.feature.tolist()
        if n.facing is not None:
            entry["front"] = [round(float(v), 4) for v in n.facing]
        if n.color is not None and n.type == "object":
            entry["color"] = [round(float(v), 2) for v in n.color]
        sections[n.type + "s" if n.type in ("object", "agent", "region") else "nodes"].append(entry)
    doc: dict[str, Any] = {"format": FORMAT, "version": VERSION, "name": spec.name}
    doc.update({k: v for k, v in sections.items() if v})
    doc["relations"] = [
        {"subject": r.subject, "predicate": r.predicate, "object": r.object, "type": r.type} for r in spec.relations
    ]
    return doc
