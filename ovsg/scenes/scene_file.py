"""The ovsg scene file, format version 1 (JSON). See docs/scene_format.md.

Every problem is reported as ``SceneFileError`` naming the file, the entry and
what is wrong; nothing reaches the graph unchecked.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.graph.box import box_from_center_size, box_from_min_max, box_from_position, box_problem
from ovsg.graph.scene_graph import Node, Relation
from ovsg.graph.types import NODE_TYPES, node_type, relation_type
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


class SceneFileError(ValueError):
    """A scene file that cannot be loaded; the message names file, entry and problem."""


def load_scene_file(path: str | Path) -> SceneSpec:
    """Read and validate a scene file."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"scene file {str(path)!r} does not exist")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SceneFileError(f"{path}: not valid JSON ({err})") from None
    return parse_scene(data, source=str(path))


def parse_scene(data: Any, source: str = "<scene>") -> SceneSpec:
    """Validate a decoded scene document and turn it into a ``SceneSpec``."""
    fail = _failer(source)
    if not isinstance(data, dict):
        fail("top level", "must be a JSON object")
    _check_fields(data, set(), _TOP_FIELDS, fail, "top level")
    if data.get("format", FORMAT) != FORMAT:
        fail("top level", f"'format' is {data['format']!r}, expected {FORMAT!r}")
    version = data.get("version", VERSION)
    if type(version) is not int or version != VERSION:
        fail("top level", f"'version' is {data['version']!r}; this ovsg reads version {VERSION}")

    nodes: list[Node] = []
    seen: dict[str, str] = {}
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
        fail(f"'id' must be an integer or a non-empty string, got {node_id!r}")
    text = entry["label"] if section == "objects" else entry["name"]
    if not isinstance(text, str) or not text.strip():
        fail(f"{'label' if section == 'objects' else 'name'} must be a non-empty string")
    if section == "nodes":
        if not isinstance(entry["type"], str) or entry["type"] not in NODE_TYPES:
            fail(f"unknown node type {entry['type']!r}; registered types: {', '.join(NODE_TYPES.names())}")
        type_name = node_type(entry["type"]).name
    else:
        type_name = {"objects": "object", "agents": "agent", "regions": "region"}[section]

    if "box" in entry:
        box = _parse_box(entry["box"], fail)
    elif "position" in entry:
        box = box_from_position(_vector(entry["position"], 3, "position", fail))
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
    if keys == {"min", "max"}:
        arr = box_from_min_max(_vector(box["min"], 3, "box min", fail), _vector(box["max"], 3, "box max", fail))
    elif keys == {"center", "size"}:
        size = _vector(box["size"], 3, "box size", fail)
        if any(s < 0 for s in size):
            fail(f"box size has a negative extent: {size}")
        arr = box_from_center_size(_vector(box["center"], 3, "box center", fail), size)
    else:
        fail(f"'box' must have exactly min+max or center+size, got {sorted(keys & _BOX_FIELDS) or sorted(keys)}")
    problem = box_problem(arr)
    if problem:
        fail(problem)
    return arr


def _parse_relation(entry: dict[str, Any], ids: dict[str, str], fail: Callable[[str], None]) -> Relation:
    predicate = entry["predicate"]
    if not isinstance(predicate, str) or not predicate.strip():
        fail("'predicate' must be a non-empty string")
    type_name = entry.get("type", "abstract")
    try:
        rtype = relation_type(type_name)
    except ValueError as err:
        fail(str(err))
    if rtype.encoder == "pose":
        fail(f"type {type_name!r}: spatial relations come from the boxes; state only abstract ones")
    ends = []
    for end in ("subject", "object"):
        ref = entry[end]
        if isinstance(ref, bool) or not isinstance(ref, (int, str)):
            fail(f"'{end}' must be a node id, got {ref!r}")
        if str(ref) not in ids:
            fail(f"'{end}' is {ref!r}, which is not the id of any node in this file")
        ends.append(str(ref))
    if ends[0] == ends[1]:
        fail(f"relates node {entry['subject']!r} to itself")
    return Relation(subject=ends[0], predicate=predicate.strip(), object=ends[1], type=rtype.name)


# --------------------------------------------------------------------------- helpers
def _vector(value: Any, length: int | None, what: str, fail: Callable[[str], None]) -> list[float]:
    if not isinstance(value, list) or (length is not None and len(value) != length) or not value:
        want = f"{length} numbers" if length else "a non-empty list of numbers"
        fail(f"{what} must be {want}, got {value!r}")
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        fail(f"{what} must contain only numbers, got {value!r}")
    if not all(math.isfinite(v) for v in value):
        fail(f"{what} has a NaN or infinite value")
    return [float(v) for v in value]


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
