"""Buildings: ScanNet scans composed side by side, agents placed on free floor, abstract relations drawn.

A *building* is ``rooms_per_building`` ScanNet scans laid side by side along x (a gap of
``room_gap`` metres between their bounds), each scan one region named by its ScanNet scene
type ("bathroom", "bedroom", ...). Node ids are prefixed with the room index (``"r2/17"`` is
object 17 of the building's third scan), so they are unique across the building. Scans are
drawn so that rooms share object labels: "the towel" is then ambiguous across rooms, and the
region or an agent is what tells the towels apart. *Agents* get a name from ``AGENT_NAMES``,
a position on free floor and 2-4 abstract relations to objects, drawn by a seeded process.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ovsg.benchmarks.emulated.config import EmulatedConfig
from ovsg.benchmarks.emulated.vocabulary import (
    AGENT_NAMES,
    NON_REFERABLE,
    PREDICATES,
    ROOM_NAMES,
    UNNAMED_SCENE_TYPES,
    WALKABLE,
)
from ovsg.graph.box import box_from_position
from ovsg.graph.scene_graph import Node, Relation
from ovsg.scenes.scannet import ScanNetScenes
from ovsg.scenes.spec import SceneSpec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EmulatedBuilding:
    """Several scans in one scene: ``spec`` has every node (ids ``r<room>/<id>``) and the agents' relations."""

    name: str
    scans: tuple[str, ...]
    spec: SceneSpec


def scan_pool(config: EmulatedConfig, scans: ScanNetScenes) -> dict[str, frozenset[str]]:
    """The scans buildings are drawn from, with their referable labels.

    The config's scene list or split, less scans with fewer than ``min_objects`` referable
    objects and scans whose scene type names no room (``UNNAMED_SCENE_TYPES``).
    """
    ids = list(config.scenes) if config.scenes is not None else scans.split(config.split)
    unknown = sorted(set(ids) - set(scans.scene_ids()))
    if unknown:
        raise ValueError(f"{len(unknown)} scene(s) are not in {scans.objects_file}: {unknown[:5]}")
    pool = {}
    for s in ids:
        if scans.scene_type(s) in UNNAMED_SCENE_TYPES:
            continue
        labels = [n.text for n in scans.load(s).nodes if n.type == "object" and n.text not in NON_REFERABLE]
        if len(labels) >= config.min_objects:
            pool[s] = frozenset(labels)
    if len(pool) < config.rooms_per_building:
        raise ValueError(
            f"only {len(pool)} scan(s) of {len(ids)} have >= {config.min_objects} referable objects and a named "
            f"scene type; a building needs {config.rooms_per_building}: pass more scenes or lower "
            "rooms_per_building / min_objects"
        )
    return pool


def room_name(scene_type: str) -> str:
    """The region name of a ScanNet scene type: the first part before "/", lower case, made a room word."""
    name = scene_type.split("/")[0].strip().lower()
    return ROOM_NAMES.get(name, name)


def choose_scans(
    config: EmulatedConfig, rng: np.random.Generator, pool: dict[str, frozenset[str]], scans: ScanNetScenes
) -> list[str]:
    """Scans of one building: the first uniform, each next one weighted by the labels it shares.

    Weight = (object labels shared with the building so far + 0.5) x (2 if its room name is new),
    so rooms share labels ("the towel" is ambiguous) and tend to differ in type (the room tells
    them apart). Two scans of the same ScanNet space (``sceneXXXX_00`` / ``_01``) never meet.
    """
    ids = sorted(pool)
    chosen = [ids[int(rng.integers(len(ids)))]]
    while len(chosen) < config.rooms_per_building:
        spaces = {c.rsplit("_", 1)[0] for c in chosen}
        types = {room_name(scans.scene_type(c)) for c in chosen}
        seen = frozenset().union(*(pool[c] for c in chosen))
        options = [s for s in ids if s.rsplit("_", 1)[0] not in spaces]
        if not options:
            raise ValueError(f"not enough distinct ScanNet spaces in the pool for {config.rooms_per_building} rooms")
        weights = np.array(
            [
                (len(pool[s] & seen) + 0.5) * (2.0 if room_name(scans.scene_type(s)) not in types else 1.0)
                for s in options
            ]
        )
        chosen.append(options[int(rng.choice(len(options), p=weights / weights.sum()))])
    return chosen


def compose_building(scan_ids: Sequence[str], scans: ScanNetScenes, gap: float) -> list[Node]:
    """The scans' nodes in one frame: room k is shifted along x to start ``gap`` after room k-1 ends.

    Each scan's y is shifted to start at 0; z is kept. Ids become ``r<k>/<id>`` and the scan's
    room region ``r<k>/room``; point indices (where a scan has them) are offset per room so
    that the point sets of different rooms never overlap.
    """
    nodes: list[Node] = []
    cursor = 0.0
    point_base = 0
    for k, scan_id in enumerate(scan_ids):
        spec = scans.load(scan_id)
        room = next(n for n in spec.nodes if n.type == "region")
        shift = np.array([cursor - room.box[0], -room.box[1], 0.0])
        offset = np.concatenate([shift, shift])
        top = point_base
        for n in spec.nodes:
            new_id = f"r{k}/room" if n is room else f"r{k}/{n.id}"
            text = room_name(scans.scene_type(scan_id)) if n is room else n.text
            points = None
            if n.points is not None:
                points = np.asarray(n.points) + point_base
                top = max(top, int(points.max()) + 1 if len(points) else top)
            nodes.append(Node(new_id, n.type, text, n.box + offset, n.facing, n.feature, points))
        point_base = top
        cursor = float(room.box[3] + shift[0]) + gap
    return nodes


def place_agents(
    config: EmulatedConfig, rng: np.random.Generator, nodes: Sequence[Node], tries: int = 400
) -> list[Node]:
    """Agents on free floor: a uniform point of a room whose person-sized footprint clears every object.

    Objects an agent would not bump into do not block: ``WALKABLE`` ones and those whose bottom is
    above the agent's head. The agent stands on the room's floor (the lowest object bottom in it).
    """
    names = [AGENT_NAMES[int(i)] for i in rng.choice(len(AGENT_NAMES), config.agents_per_building, replace=False)]
    rooms = [n for n in nodes if n.type == "region"]
    agents = []
    for name in names:
        box = None
        for r in rng.permutation(len(rooms)):
            box = _free_spot(rooms[int(r)], nodes, rng, tries)
            if box is not None:
                break
        if box is None:
            log.warning("no free floor for agent %s in %s; left out", name, [r.key for r in rooms])
            continue
        agents.append(Node(id=f"agent/{name.lower()}", type="agent", text=name, box=box))
    return agents


def room_objects(room: Node, nodes: Sequence[Node]) -> list[Node]:
    """Objects of the room ``r<k>/room`` (by id prefix)."""
    prefix = room.key.split("/", 1)[0] + "/"
    return [n for n in nodes if n.type == "object" and n.key.startswith(prefix)]


def blocking_boxes(room: Node, nodes: Sequence[Node]) -> tuple[np.ndarray, float]:
    """Boxes (B, 6) of the room's objects an agent cannot stand in, and the room's floor height."""
    objects = room_objects(room, nodes)
    floor = min(float(n.box[2]) for n in objects)
    head = floor + float(box_from_position((0, 0, 0))[5])
    blocking = [n.box for n in objects if n.text not in WALKABLE and n.box[2] < head]
    return (np.stack(blocking) if blocking else np.zeros((0, 6))), floor


def footprint_clear(box: np.ndarray, blocking: np.ndarray) -> bool:
    """Whether the xy footprint of ``box`` (6,) overlaps none of ``blocking`` (B, 6)."""
    if len(blocking) == 0:
        return True
    overlap = np.minimum.reduce(
        [box[3] - blocking[:, 0], blocking[:, 3] - box[0], box[4] - blocking[:, 1], blocking[:, 4] - box[1]]
    )
    return bool(np.all(overlap <= 0))


def _free_spot(room: Node, nodes: Sequence[Node], rng: np.random.Generator, tries: int) -> np.ndarray | None:
    blocking, floor = blocking_boxes(room, nodes)
    half = float(box_from_position((0, 0, 0))[3])
    lo, hi = room.box[:2] + half, room.box[3:5] - half
    if np.any(hi <= lo):
        return None
    for _ in range(tries):
        x, y = rng.uniform(lo, hi)
        box = box_from_position((x, y, floor))
        if footprint_clear(box, blocking):
            return box
    return None


def assign_relations(
    config: EmulatedConfig, rng: np.random.Generator, agents: Sequence[Node], nodes: Sequence[Node]
) -> list[Relation]:
    """Abstract relations of every agent to objects whose label has several instances in the building.

    A label is drawn uniformly, then an instance; with ``contrast_share`` the agent's next
    relation goes to another instance of a label it already relates to. Predicates are uniform.
    """
    by_label = _ambiguous_labels(nodes)
    labels = sorted(by_label)
    if not labels:
        return []
    predicates = list(PREDICATES)
    relations: list[Relation] = []
    lo, hi = config.relations_per_agent
    for agent in agents:
        used: set[str] = set()
        own_labels: list[str] = []
        for _ in range(int(rng.integers(lo, hi + 1))):
            if own_labels and rng.random() < config.contrast_share:
                label = own_labels[int(rng.integers(len(own_labels)))]
            else:
                label = labels[int(rng.integers(len(labels)))]
            free = [n for n in by_label[label] if n.key not in used]
            if not free:
                continue
            obj = free[int(rng.integers(len(free)))]
            used.add(obj.key)
            own_labels.append(label)
            predicate = predicates[int(rng.integers(len(predicates)))]
            relations.append(Relation(subject=agent.key, predicate=predicate, object=obj.key, type="abstract"))
    return relations


def _ambiguous_labels(nodes: Sequence[Node]) -> dict[str, list[Node]]:
    by_label: dict[str, list[Node]] = {}
    for n in nodes:
        if n.type == "object" and n.text not in NON_REFERABLE:
            by_label.setdefault(n.text, []).append(n)
    return {label: items for label, items in by_label.items() if len(items) >= 2}


def make_building(
    config: EmulatedConfig, rng: np.random.Generator, scans: ScanNetScenes, pool: dict[str, frozenset[str]], index: int
) -> EmulatedBuilding:
    """One building: scans, composed; agents, placed; abstract relations, assigned."""
    name = f"{config.split if config.scenes is None else 'scenes'}-b{index:03d}"
    scan_ids = choose_scans(config, rng, pool, scans)
    nodes = compose_building(scan_ids, scans, config.room_gap)
    agents = place_agents(config, rng, nodes)
    relations = assign_relations(config, rng, agents, nodes)
    return EmulatedBuilding(name=name, scans=tuple(scan_ids), spec=SceneSpec(name, [*nodes, *agents], relations))
