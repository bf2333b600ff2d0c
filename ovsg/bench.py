"""``ovsg bench``: graph build time and match latency on synthetic and ScanNet scenes.

Synthetic scenes are rooms of furniture with small objects resting on it, laid out
on a grid so that a 10,000-object scene is a building of ~400 rooms. Queries are
drawn from each scene with the geometric rules (a relation that really holds
between the target and a nearby object), so every query has real context to match.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from ovsg.encoders.encoder_set import EncoderSet
from ovsg.graph.box import box_from_center_size, box_from_position, box_gap
from ovsg.graph.scene_graph import Node, Relation
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode
from ovsg.scenes.scannet import ScanNetScenes
from ovsg.scenes.spec import SceneSpec
from ovsg.spatial.rules import holds

log = logging.getLogger(__name__)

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
#: Pose pairs of one SRP batch: every candidate-neighbour pair of a 130-object scene (16 neighbours each).
SRP_BATCH = 130 * 16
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


def synthetic_scene(n_objects: int, rng: np.random.Generator) -> SceneSpec:
    """A building of rooms with ``n_objects`` objects, one region per room, and agents with preferences."""
    nodes: list[Node] = []
    relations: list[Relation] = []
    rooms = max(1, int(np.ceil(n_objects / OBJECTS_PER_ROOM)))
    side = int(np.ceil(np.sqrt(rooms)))
    small_ids: list[int] = []
    for r in range(rooms):
        ox, oy = (r % side) * ROOM_SIZE, (r // side) * ROOM_SIZE
        room_type = ROOM_TYPES[int(rng.integers(len(ROOM_TYPES)))]
        nodes.append(
            Node(
                id=f"room{r}",
                type="region",
                text=room_type,
                box=np.array([ox, oy, 0, ox + ROOM_SIZE, oy + ROOM_SIZE, 3.0]),
            )
        )
        budget = min(OBJECTS_PER_ROOM, n_objects - r * OBJECTS_PER_ROOM)
        tops = []
        for slot in range(budget):
            if slot < 4:
                label = list(FURNITURE)[int(rng.integers(len(FURNITURE)))]
                size = np.asarray(FURNITURE[label])
                cx, cy = 0.8 + slot * 1.4, rng.uniform(1.0, 5.0)
                center = (ox + cx, oy + cy, size[2] / 2)
                tops.append(box_from_center_size(center, size))
            elif slot < 10 or not tops:
                label = list(FLOOR_OBJECTS)[int(rng.integers(len(FLOOR_OBJECTS)))]
                size = np.asarray(FLOOR_OBJECTS[label])
                center = (
                    ox + rng.uniform(0.5, 5.5),
                    oy + rng.uniform(0.3, 0.9) if slot % 2 else oy + rng.uniform(5.1, 5.7),
                    size[2] / 2,
                )
            else:
                label = list(SMALL_OBJECTS)[int(rng.integers(len(SMALL_OBJECTS)))]
                size = np.asarray(SMALL_OBJECTS[label])
                top = tops[int(rng.integers(len(tops)))]
                center = (
                    rng.uniform(top[0] + 0.1, top[3] - 0.1),
                    rng.uniform(top[1] + 0.05, top[4] - 0.05),
                    top[5] + size[2] / 2,
                )
                small_ids.append(len(nodes))
            box = tops[-1] if slot < 4 else box_from_center_size(center, size)
            nodes.append(Node(id=len(nodes), type="object", text=label, box=box))
    for a in range(max(1, rooms // 2)):
        name = f"agent {a}"
        r = int(rng.integers(rooms))
        nodes.append(
            Node(
                id=name,
                type="agent",
                text=name,
                box=box_from_position(((r % side) * ROOM_SIZE + 3, (r // side) * ROOM_SIZE + 3, 0)),
            )
        )
        for predicate in ("likes", "dislikes", "owns"):
            if small_ids:
                target = small_ids[int(rng.integers(len(small_ids)))]
                relations.append(Relation(subject=name, predicate=predicate, object=str(nodes[target].id)))
    return SceneSpec(name=f"synthetic-{n_objects}", nodes=nodes, relations=relations)


def sample_queries(spec: SceneSpec, n: int, rng: np.random.Generator) -> list[QueryGraph]:
    """Queries whose relations hold in the scene (checked with the geometric rules)."""
    objects = [node for node in spec.nodes if node.type == "object"]
    regions = [node for node in spec.nodes if node.type == "region"]
    boxes = np.stack([o.box for o in objects])
    stated = {r.object: r for r in spec.relations}
    queries = []
    for i in rng.permutation(len(objects))[: 4 * n]:
        target = objects[int(i)]
        t = QueryNode(target.text)
        edges = []
        gaps = box_gap(boxes, target.box[None])
        for j in np.argsort(gaps)[1:6]:
            anchor = objects[int(j)]
            if anchor.text == target.text:
                continue
            rel = next((r for r in QUERY_RELATIONS if holds(r, target.box[None], anchor.box[None])[0]), None)
            if rel:
                edges.append(QueryEdge(t, RELATION_PHRASES[rel[0]], QueryNode(anchor.text)))
                break
        room = next((r for r in regions if holds(("in",), target.box[None], r.box[None])[0]), None)
        if room is not None and rng.random() < 0.5:
            edges.append(QueryEdge(t, "in", QueryNode(room.text, "region")))
        if target.key in stated:
            rel = stated[target.key]
            agent = next(node for node in spec.nodes if node.key == rel.subject)
            edges.append(QueryEdge(QueryNode(agent.text, "agent"), rel.predicate, t, "abstract"))
        if edges:
            queries.append(QueryGraph(t, tuple(edges)))
        if len(queries) == n:
            break
    return queries


def time_scene(
    spec: SceneSpec, encoders: EncoderSet, queries: list[QueryGraph], config: GroundingConfig
) -> dict[str, float | int | str]:
    start = time.perf_counter()
    graph = spec.build(encoders)
    build_ms = (time.perf_counter() - start) * 1e3
    grounder = Grounder(graph, config)
    for q in queries:  # warm-up: encodes each query string once
        grounder.ground(q)
    times = []
    for q in queries:
        t0 = time.perf_counter()
        grounder.ground(q)
        times.append((time.perf_counter() - t0) * 1e3)
    return {
        "scene": spec.name,
        "objects": sum(1 for n in spec.nodes if n.type == "object"),
        "queries": len(queries),
        "build_ms": round(build_ms, 2),
        "p50_ms": round(float(np.percentile(times, 50)), 3),
        "p95_ms": round(float(np.percentile(times, 95)), 3),
    }


def run_benchmark(
    sizes: list[int], queries: int = 50, seed: int = 0, data_root: str | Path | None = None, method: str = "likelihood"
) -> dict[str, object]:
    """Build and match timings for synthetic scenes of ``sizes`` objects and the largest ScanNet scan."""
    if not sizes or min(sizes) < 1:
        raise ValueError(f"scene sizes must be positive integers, got {sizes}")
    config = GroundingConfig(method=method)
    t0 = time.perf_counter()
    encoders = EncoderSet.from_config()
    encoders.object.encode(["warm up"])
    encoders.words.encode(["warm"])
    load_s = time.perf_counter() - t0
    rows = []
    try:
        scans = ScanNetScenes(data_root)
    except FileNotFoundError as err:
        log.warning("skipping the ScanNet row: %s", err)
    else:
        largest = max(scans.scene_ids(), key=scans.num_objects)
        spec = scans.load(largest)
        rows.append(time_scene(spec, encoders, sample_queries(spec, queries, np.random.default_rng(seed)), config))
    for n in sizes:
        rng = np.random.default_rng(seed)
        spec = synthetic_scene(n, rng)
        rows.append(time_scene(spec, encoders, sample_queries(spec, queries, rng), config))
    from ovsg.evaluation.parse_eval import REAL_BENCHMARK, load_benchmark, load_real_benchmark
    from ovsg.evaluation.srp_eval import time_srp_batch
    from ovsg.parsing import time_offline_parse

    try:
        srp = time_srp_batch(SRP_BATCH)
    except FileNotFoundError as err:
        log.warning("skipping the SRP timing: %s", err)
        srp = None
    return {
        "encoder_load_s": round(load_s, 2),
        "method": method,
        "seed": seed,
        "rows": rows,
        "offline_parse": time_offline_parse([case.query for case in load_benchmark()]),
        # the human descriptions of the real benchmark's dev file (1-4 sentences each; never the held-out file)
        "offline_parse_real": time_offline_parse([case.query for case in load_real_benchmark(REAL_BENCHMARK[:1])]),
        "srp_batch": srp,
    }
