"""Synthetic buildings for ``ovsg bench``: rooms of furniture with small objects on it, on one floor or many.

Rooms are laid out on a grid, one region per room, so that a 10,000-object scene is a floor of
~400 rooms; with ``floors`` > 1 the rooms are shared out over storeys stacked ``FLOOR_HEIGHT``
apart, each storey a region of its own ("second floor") holding its rooms. Queries are drawn
from each scene with the geometric rules (a relation that really holds between the target and
a nearby object), so every query has real context to match. Everything is drawn from the
``rng`` given, so a seed fixes the scene and its queries.
"""

from __future__ import annotations

import numpy as np

from ovsg.graph.box import box_from_center_size, box_from_position, box_gap
from ovsg.graph.scene_graph import Node, Relation
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode
from ovsg.scenes.spec import SceneSpec
from ovsg.spatial.rules import holds

ROOM_TYPES = ("kitchen", "bedroom", "office", "living room", "bathroom")
FURNITURE = {"table": (1.2, 0.8, 0.75), "desk": (1.4, 0.7, 0.75), "shelf": (1.0, 0.35, 1.8), "cabinet": (0.8, 0.5, 0.9)}
FLOOR_OBJECTS = {
    "chair": (0.5, 0.5, 0.9),
    "trash can": (0.35, 0.35, 0.5),
    "floor lamp": (0.4, 0.4, 1.6),
    "box": (0.4, 0.4, 0.4),
}
SMALL_OBJECTS = {
    "cup": (0.09, 0.09, 0.11),
    "book": (0.2, 0.15, 0.04),
    "laptop": (0.35, 0.25, 0.03),
    "bottle": (0.08, 0.08, 0.25),
    "plant": (0.3, 0.3, 0.4),
    "bowl": (0.18, 0.18, 0.08),
    "phone": (0.08, 0.15, 0.01),
}
ROOM_SIZE = 6.0
#: Storey height in metres: a room of storey ``f`` spans z from ``f * FLOOR_HEIGHT`` to ``(f + 1) * FLOOR_HEIGHT``.
FLOOR_HEIGHT = 3.0
#: Region names of the storeys, from the bottom.
FLOOR_NAMES = tuple(
    f"{ordinal} floor"
    for ordinal in ("ground", "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth")
)
OBJECTS_PER_ROOM = 25
#: Relations tried, in order, when turning a (target, anchor) pair into a query edge.
QUERY_RELATIONS = (("on",), ("under",), ("left",), ("right",), ("front",), ("behind",), ("near",))
RELATION_PHRASES = {
    "on": "on",
    "under": "under",
    "left": "left of",
    "right": "right of",
    "front": "in front of",
    "behind": "behind",
    "near": "near",
}


def synthetic_scene(n_objects: int, rng: np.random.Generator, floors: int = 1) -> SceneSpec:
    """A building of rooms with ``n_objects`` objects, one region per room (and per storey), agents with preferences.

    With one floor there is no storey region: the scene is what ``ovsg bench`` has always timed.
    """
    if not 1 <= floors <= len(FLOOR_NAMES):
        raise ValueError(f"a synthetic building has 1 to {len(FLOOR_NAMES)} floors, got {floors}")
    nodes: list[Node] = []
    small_ids: list[int] = []
    rooms = max(1, int(np.ceil(n_objects / OBJECTS_PER_ROOM)))
    per_floor = int(np.ceil(rooms / floors))
    side = int(np.ceil(np.sqrt(per_floor)))
    origins = [_room_origin(r, per_floor, side) for r in range(rooms)]
    for r, origin in enumerate(origins):
        budget = min(OBJECTS_PER_ROOM, n_objects - r * OBJECTS_PER_ROOM)
        _furnish_room(nodes, small_ids, f"room{r}", origin, budget, rng)
    if floors > 1:
        rows = int(np.ceil(per_floor / side))
        for f in range(int(np.ceil(rooms / per_floor))):
            z = f * FLOOR_HEIGHT
            box = np.array([0.0, 0.0, z, side * ROOM_SIZE, rows * ROOM_SIZE, z + FLOOR_HEIGHT])
            nodes.append(Node(id=f"floor{f}", type="region", text=FLOOR_NAMES[f], box=box))
    relations: list[Relation] = []
    for a in range(max(1, rooms // 2)):
        name = f"agent {a}"
        ox, oy, oz = origins[int(rng.integers(rooms))]
        nodes.append(Node(id=name, type="agent", text=name, box=box_from_position((ox + 3, oy + 3, oz))))
        for predicate in ("likes", "dislikes", "owns"):
            if small_ids:
                target = small_ids[int(rng.integers(len(small_ids)))]
                relations.append(Relation(subject=name, predicate=predicate, object=str(nodes[target].id)))
    name = f"synthetic-{n_objects}" if floors == 1 else f"building-{n_objects}-{floors}-floors"
    return SceneSpec(name=name, nodes=nodes, relations=relations)


def _room_origin(room: int, per_floor: int, side: int) -> tuple[float, float, float]:
    """The (x, y, z) corner of a room: its place on its storey's grid, and the storey's floor height."""
    floor, k = divmod(room, per_floor)
    return (k % side) * ROOM_SIZE, (k // side) * ROOM_SIZE, floor * FLOOR_HEIGHT


def _furnish_room(
    nodes: list[Node],
    small_ids: list[int],
    room_id: str,
    origin: tuple[float, float, float],
    budget: int,
    rng: np.random.Generator,
) -> None:
    """Append a room's region and ``budget`` objects: 4 pieces of furniture, floor objects, small objects on tops."""
    ox, oy, oz = origin
    room_type = ROOM_TYPES[int(rng.integers(len(ROOM_TYPES)))]
    box = np.array([ox, oy, oz, ox + ROOM_SIZE, oy + ROOM_SIZE, oz + FLOOR_HEIGHT])
    nodes.append(Node(id=room_id, type="region", text=room_type, box=box))
    tops = []
    for slot in range(budget):
        if slot < 4:
            label = list(FURNITURE)[int(rng.integers(len(FURNITURE)))]
            size = np.asarray(FURNITURE[label])
            cx, cy = 0.8 + slot * 1.4, rng.uniform(1.0, 5.0)
            tops.append(box_from_center_size((ox + cx, oy + cy, oz + size[2] / 2), size))
            box = tops[-1]
        elif slot < 10 or not tops:
            label = list(FLOOR_OBJECTS)[int(rng.integers(len(FLOOR_OBJECTS)))]
            size = np.asarray(FLOOR_OBJECTS[label])
            center = (
                ox + rng.uniform(0.5, 5.5),
                oy + rng.uniform(0.3, 0.9) if slot % 2 else oy + rng.uniform(5.1, 5.7),
                oz + size[2] / 2,
            )
            box = box_from_center_size(center, size)
        else:
            label = list(SMALL_OBJECTS)[int(rng.integers(len(SMALL_OBJECTS)))]
            size = np.asarray(SMALL_OBJECTS[label])
            top = tops[int(rng.integers(len(tops)))]
            center = (
                rng.uniform(top[0] + 0.1, top[3] - 0.1),
                rng.uniform(top[1] + 0.05, top[4] - 0.05),
                top[5] + size[2] / 2,
            )
            box = box_from_center_size(center, size)
            small_ids.append(len(nodes))
        nodes.append(Node(id=len(nodes), type="object", text=label, box=box))


def sample_queries(spec: SceneSpec, n: int, rng: np.random.Generator) -> list[QueryGraph]:
    """Queries whose relations hold in the scene (checked with the geometric rules), in a mix of kinds.

    Besides the target's relation to a nearby object, its room and an agent's relation, a query
    may carry what people add: a chain (the anchor's own relation to its nearest object), a
    negated relation (one that the rules say fails) and a size attribute (the larger or smaller
    half of the target's label), so the timings cover query trees and attributes. In a building
    of several floors the room is placed on its storey ("the kitchen in the second floor").
    """
    objects = [node for node in spec.nodes if node.type == "object"]
    regions = [node for node in spec.nodes if node.type == "region"]
    region_boxes = np.stack([r.box for r in regions]) if regions else np.zeros((0, 6))
    boxes = np.stack([o.box for o in objects])
    volumes = np.prod(boxes[:, 3:] - boxes[:, :3], axis=1)
    labels = np.array([o.text for o in objects])
    stated = {r.object: r for r in spec.relations}
    queries = []
    for i in rng.permutation(len(objects))[: 4 * n]:
        target = objects[int(i)]
        same = labels == target.text
        size = "large" if volumes[i] >= np.median(volumes[same]) else "small"
        t = QueryNode(target.text, attributes=(size,) if same.sum() > 1 and rng.random() < 0.3 else ())
        edges = []
        anchor_edge = _holding_edge(objects, boxes, int(i), t)
        if anchor_edge is not None:
            edges.append(anchor_edge[0])
            if rng.random() < 0.5:  # a chain: the anchor's own relation
                chain = _holding_edge(objects, boxes, anchor_edge[1], anchor_edge[0].object, avoid=target.text)
                if chain is not None:
                    edges.append(chain[0])
        # regions holding the target, the room first (rooms precede storeys in the node list)
        holding = np.flatnonzero(holds(("in",), np.broadcast_to(target.box, region_boxes.shape), region_boxes))
        if len(holding) and rng.random() < 0.5:
            room = QueryNode(regions[holding[0]].text, "region")
            edges.append(QueryEdge(t, "in", room))
            if len(holding) > 1:  # the room's storey
                edges.append(QueryEdge(room, "in", QueryNode(regions[holding[1]].text, "region")))
        if target.key in stated:
            rel = stated[target.key]
            agent = next(node for node in spec.nodes if node.key == rel.subject)
            edges.append(QueryEdge(QueryNode(agent.text, "agent"), rel.predicate, t, "abstract"))
        if edges and rng.random() < 0.25:  # a negated relation: "not under" a label it is not under
            other = labels[int(rng.integers(len(labels)))]
            anchors = boxes[labels == other]
            if (
                other != target.text
                and not holds(("under",), np.broadcast_to(target.box, anchors.shape), anchors).any()
            ):
                edges.append(QueryEdge(t, "under", QueryNode(other), negated=True))
        if edges:
            queries.append(QueryGraph(t, tuple(edges)))
        if len(queries) == n:
            break
    return queries


def _holding_edge(
    objects: list[Node], boxes: np.ndarray, i: int, subject: QueryNode, avoid: str = ""
) -> tuple[QueryEdge, int] | None:
    """A relation that holds from object ``i`` to one of its 5 nearest objects of another label, and that object."""
    gaps = box_gap(boxes, boxes[i][None])
    for j in np.argsort(gaps)[1:6]:
        anchor = objects[int(j)]
        if anchor.text in (objects[i].text, avoid, subject.name):
            continue
        rel = next((r for r in QUERY_RELATIONS if holds(r, boxes[i][None], boxes[j][None])[0]), None)
        if rel:
            return QueryEdge(subject, RELATION_PHRASES[rel[0]], QueryNode(anchor.text)), int(j)
    return None
