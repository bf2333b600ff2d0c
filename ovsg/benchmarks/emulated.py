"""The paper's ScanNet protocol, emulated: buildings of real scans, agents, and rule-decided queries.

A *building* is ``rooms_per_building`` ScanNet scans laid side by side along x (a gap of
``room_gap`` metres between their bounds), each scan one region named by its ScanNet scene
type ("bathroom", "bedroom", ...). Node ids are prefixed with the room index (``"r2/17"`` is
object 17 of the building's third scan), so they are unique across the building. Scans are
drawn so that rooms share object labels: "the towel" is then ambiguous across rooms, and the
region or an agent is what tells the towels apart.

*Agents* get a name from ``AGENT_NAMES``, a position on free floor (inside a room, their
footprint clear of every object they would bump into) and 2-4 abstract relations to objects
("likes", "dislikes", "loves", "hates", "is neutral to", "owns"), drawn by a seeded process.

*Queries* target an object with same-label distractors in the building. Their relations are
*facts* decided by the geometric rules (``ovsg.spatial.rules``): a spatial fact is "target
<relation> anchor" with margin > 0 for a nearby anchor of another concept (boxes at most
``max_anchor_gap`` apart; a lone left/right/front/behind also within the anchor's lateral
strip; "in" with the whole box inside; see ``spatial_fact_holds``), preferring facts that the
distractors do not satisfy. No scorer that is evaluated (SRP, grounding engine) takes part.
``unique`` records whether, by the same rules, no distractor satisfies all of a query's facts.
Each target gives two queries:

- ``object-only``: 1-2 spatial facts;
- ``whole``: the same facts plus the target's room and/or one of its agent relations.

Each query has its query graph (``graph``), an English rendering (``text``) with relation
wording from ``RENDER_PHRASES``, and a vocabulary-study rendering (``study_text``,
``study_graph``) in which object names are swapped for synonyms (``SYNONYMS``) and spatial
wording is taken from the SRP's held-out phrase table. The answer is ``target`` (a node key).

Everything is drawn from explicit ``numpy.random.Generator`` objects: the same config and
seed give the same buildings and queries, whatever else runs. ``generate(config, rng, scans)``
is the entry point; ``EmulatedConfig(split="train")`` gives training queries for a learned scorer.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any, Literal

import numpy as np

from ovsg.graph.box import box_from_position, box_gap
from ovsg.graph.scene_graph import Node, Relation
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode
from ovsg.scenes.scannet import ScanNetScenes
from ovsg.scenes.spec import SceneSpec
from ovsg.spatial.rules import DIRECTIONAL, holds, lateral_margin, margin

log = logging.getLogger(__name__)

GENERATOR = "ovsg.benchmarks.emulated"
#: Bumped whenever the same config would generate different queries.
GENERATOR_VERSION = 1

QueryKind = Literal["object-only", "whole"]
QUERY_KINDS: tuple[QueryKind, ...] = ("object-only", "whole")


@dataclass(frozen=True)
class EmulatedConfig:
    """What to generate. Every field is data; ``seed`` decides every random choice."""

    #: Seed of the whole benchmark (buildings, agents, relations, queries, renderings).
    seed: int = 0
    #: ScanNet split the scans come from (val for evaluation, train for training a scorer).
    split: Literal["train", "val"] = "val"
    #: Explicit scan ids instead of the split (None: the whole split).
    scenes: tuple[str, ...] | None = None
    #: Number of buildings.
    buildings: int = 100
    #: Scans composed into one building.
    rooms_per_building: int = 3
    #: Agents placed in each building.
    agents_per_building: int = 4
    #: Each agent gets between min and max (inclusive) abstract relations.
    relations_per_agent: tuple[int, int] = (2, 4)
    #: Targets per building; each gives one query of each kind.
    queries_per_building: int = 20
    #: Share of targets drawn among objects that an agent relates to (when the building has enough).
    agent_target_share: float = 0.5
    #: Chance that a whole query whose target has an agent relation also names the room.
    region_share: float = 0.5
    #: Chance that an agent's next relation goes to another instance of a label it already relates to
    #: ("the towel Nami likes" next to "the towel Nami hates").
    contrast_share: float = 0.3
    #: Largest number of spatial facts in a query.
    max_spatial_facts: int = 2
    #: Spatial facts relate the target to anchors at most this far (m, closest points of the boxes).
    max_anchor_gap: float = 1.0
    #: Anchors considered per target: its nearest this many objects of other labels.
    anchor_candidates: int = 10
    #: Gap (m) between neighbouring rooms of a building.
    room_gap: float = 1.0
    #: Scans with fewer usable objects (see ``NON_REFERABLE``) are not used.
    min_objects: int = 8

    def __post_init__(self) -> None:
        if self.split not in ("train", "val"):
            raise ValueError(f"EmulatedConfig.split must be 'train' or 'val', got {self.split!r}")
        for name in ("buildings", "rooms_per_building", "queries_per_building", "max_spatial_facts"):
            if getattr(self, name) < 1:
                raise ValueError(f"EmulatedConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.agents_per_building < 0 or self.agents_per_building > len(AGENT_NAMES):
            raise ValueError(
                f"EmulatedConfig.agents_per_building must be in 0..{len(AGENT_NAMES)}, got {self.agents_per_building}"
            )
        lo, hi = self.relations_per_agent
        if not 1 <= lo <= hi:
            raise ValueError(
                f"EmulatedConfig.relations_per_agent must be (min, max) with 1 <= min <= max, got {lo, hi}"
            )
        for name in ("agent_target_share", "region_share", "contrast_share"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"EmulatedConfig.{name} must be in [0, 1], got {getattr(self, name)}")
        if self.max_anchor_gap <= 0 or self.room_gap < 0:
            raise ValueError("EmulatedConfig.max_anchor_gap must be > 0 and room_gap >= 0")
        if self.scenes is not None and not isinstance(self.scenes, tuple):
            object.__setattr__(self, "scenes", tuple(self.scenes))


# ----------------------------------------------------------------------------- vocabulary
#: Agent names, drawn without replacement per building.
AGENT_NAMES = (
    "Zoro",
    "Nami",
    "Luffy",
    "Sanji",
    "Robin",
    "Usopp",
    "Chopper",
    "Franky",
    "Brook",
    "Mary",
    "Tom",
    "Alice",
    "Kenji",
    "Priya",
    "Omar",
    "Lena",
    "Marco",
    "Yuki",
    "Sofia",
    "Ahmed",
)
#: Abstract predicates as stored in the scene ("Nami likes r1/4") and the base verb a query graph names.
PREDICATES = {
    "likes": "like",
    "dislikes": "dislike",
    "loves": "love",
    "hates": "hate",
    "is neutral to": "neutral",
    "owns": "own",
}
#: ScanNet labels that are structure or a catch-all, never a target or an anchor.
NON_REFERABLE = frozenset(
    {
        "wall",
        "walls",
        "floor",
        "ceiling",
        "object",
        "objects",
        "shower wall",
        "shower walls",
        "closet wall",
        "closet walls",
        "shower floor",
        "person",
    }
)
#: ScanNet scene types whose first part is not a room name people say, and the name used instead.
ROOM_NAMES = {"copy": "copy room", "storage": "storage room", "stairs": "stairwell"}
#: Scene types that name no room at all: their scans are not used.
UNNAMED_SCENE_TYPES = frozenset({"Misc."})
#: Objects an agent may stand on (the floor itself, rugs).
WALKABLE = frozenset({"floor", "rug", "carpet", "mat", "yoga mat", "bath mat", "shower floor", "ceiling"})

#: Base relations (one or two at once) a spatial fact may assert, subject = target.
FACT_RELATIONS: tuple[tuple[str, ...], ...] = (
    ("on",),
    ("under",),
    ("above",),
    ("in",),
    ("left",),
    ("right",),
    ("front",),
    ("behind",),
    ("near",),
    ("front", "left"),
    ("front", "right"),
    ("behind", "left"),
    ("behind", "right"),
)
#: Slack (m) by which an object "in" another may stick out of its box.
IN_TOLERANCE = 0.05
#: Marks the inverse fact "anchor on target" ("the table with a lamp on it").
SUPPORTS = ("supports",)

#: Wording of each relation set in the standard rendering: phrasings of the SRP training table
#: (``srp_phrases_v1``) that the geometric-rule scorer and the offline parser read as meant.
RENDER_PHRASES: dict[tuple[str, ...], tuple[str, ...]] = {
    ("on",): ("on", "on top of", "resting on", "sitting on", "placed on"),
    ("under",): ("under", "underneath", "below", "beneath"),
    ("above",): ("above", "over", "directly above"),
    ("in",): ("in", "inside", "inside of", "within", "contained in"),
    ("left",): ("to the left of", "left of", "on the left side of", "at the left of", "on the left-hand side of"),
    ("right",): ("to the right of", "right of", "on the right side of", "at the right of", "on the right-hand side of"),
    ("front",): ("in front of", "at the front of", "on the front side of", "in the front of"),
    ("behind",): ("behind", "at the back of", "in back of", "to the rear of"),
    ("near",): ("near", "next to", "beside", "close to", "by"),
    ("front", "left"): ("in front of and to the left of", "at the left front corner of", "in front and to the left of"),
    ("front", "right"): (
        "in front of and to the right of",
        "at the right front corner of",
        "in front and to the right of",
    ),
    ("behind", "left"): ("behind and to the left of", "at the back left of", "at the left back corner of"),
    ("behind", "right"): ("behind and to the right of", "at the back right of", "at the right back corner of"),
}
#: "anchor on target", worded from the target's side; ``{a}`` is "a lamp" / "an oven".
SUPPORT_FORMS = ("with {a} on it", "with {a} on top of it", "supporting the {anchor}", "that has {a} on it")
#: The region fact "target in room".
REGION_PHRASES = ("in", "in", "inside", "somewhere in")
#: Ways of saying an agent relation: (form, template); a "prefix" form replaces the article.
AGENT_FORMS: dict[str, tuple[tuple[str, str], ...]] = {
    "like": (("clause", "that {agent} likes"), ("clause", "{agent} likes"), ("prefix", "{agent}'s favourite")),
    "love": (("clause", "that {agent} loves"), ("clause", "{agent} loves"), ("clause", "that {agent} really loves")),
    "dislike": (
        ("clause", "that {agent} dislikes"),
        ("clause", "that {agent} doesn't like"),
        ("prefix", "{agent}'s least favourite"),
    ),
    "hate": (("clause", "that {agent} hates"), ("clause", "{agent} hates"), ("clause", "that {agent} can't stand")),
    "neutral": (("clause", "that {agent} is neutral to"), ("clause", "that {agent} feels neutral about")),
    "own": (("prefix", "{agent}'s"), ("clause", "that {agent} owns"), ("clause", "that belongs to {agent}")),
}
#: How a query is asked; ``{np}`` is the noun phrase.
COMMANDS = (
    "{np}",
    "{np}",
    "find {np}",
    "please find {np}.",
    "can you get me {np}?",
    "where is {np}?",
    "bring me {np}.",
    "I'm looking for {np}.",
    "go to {np}",
    "show me {np}",
    "could you pick up {np}?",
)
#: A region said in a second sentence: "Find the towel next to the sink. It is in the bathroom."
REGION_SENTENCES = (
    "It is {phrase} the {region}.",
    "It should be {phrase} the {region}.",
    "It's {phrase} the {region}.",
)

#: Synonyms of common ScanNet labels for the vocabulary study (hand-written; WordNet synsets in
#: ScanNet's label table name a sense, not the words people use).
SYNONYMS: dict[str, tuple[str, ...]] = {
    "armchair": ("easy chair", "lounge chair"),
    "backpack": ("rucksack", "knapsack"),
    "bathtub": ("tub", "bath"),
    "blackboard": ("chalkboard",),
    "blanket": ("quilt", "throw"),
    "book": ("novel", "volume"),
    "books": ("novels", "volumes"),
    "bookshelf": ("bookcase",),
    "bottle": ("flask",),
    "box": ("carton",),
    "boxes": ("cartons",),
    "bulletin board": ("notice board", "corkboard"),
    "cabinet": ("cupboard",),
    "cart": ("trolley",),
    "clothes": ("clothing", "garments"),
    "coffee maker": ("espresso machine", "coffee machine"),
    "coffee table": ("cocktail table",),
    "computer tower": ("desktop computer", "pc"),
    "copier": ("photocopier",),
    "couch": ("sofa",),
    "counter": ("countertop",),
    "cup": ("mug",),
    "curtain": ("drape",),
    "curtains": ("drapes",),
    "desk lamp": ("reading lamp",),
    "dining table": ("kitchen table",),
    "doorframe": ("door frame",),
    "dresser": ("bureau",),
    "end table": ("side table",),
    "file cabinet": ("filing cabinet",),
    "jacket": ("coat",),
    "kitchen cabinet": ("kitchen cupboard",),
    "kitchen cabinets": ("kitchen cupboards",),
    "kitchen counter": ("kitchen countertop",),
    "lamp": ("light",),
    "laptop": ("notebook computer",),
    "laundry basket": ("clothes basket",),
    "laundry hamper": ("laundry basket",),
    "microwave": ("microwave oven",),
    "mini fridge": ("small refrigerator",),
    "mirror": ("looking glass",),
    "monitor": ("computer screen", "display"),
    "nightstand": ("bedside table", "night table"),
    "office chair": ("desk chair", "swivel chair"),
    "ottoman": ("footstool", "pouf"),
    "picture": ("painting", "photo"),
    "pillow": ("cushion",),
    "plant": ("houseplant", "potted plant"),
    "radiator": ("heater",),
    "recycling bin": ("recycle bin",),
    "refrigerator": ("fridge",),
    "shoes": ("sneakers",),
    "sink": ("basin", "washbasin"),
    "sofa": ("couch",),
    "sofa chair": ("armchair",),
    "storage bin": ("storage box",),
    "stove": ("cooker",),
    "suitcase": ("luggage",),
    "telephone": ("phone",),
    "toilet": ("lavatory",),
    "toilet paper": ("toilet tissue",),
    "towel": ("bath towel",),
    "towels": ("bath towels",),
    "trash bin": ("garbage can", "waste bin"),
    "trash can": ("garbage bin", "waste basket", "rubbish bin"),
    "tv": ("television",),
    "wardrobe closet": ("armoire",),
    "washing machine": ("washer",),
    "whiteboard": ("white board", "dry-erase board"),
}
#: Alternative spatial wordings used when the SRP held-out phrase table is absent (never the case
#: in a full checkout: ``ovsg/data/srp_phrases_heldout_v1.json`` ships with ovsg).
FALLBACK_STUDY_PHRASES: dict[tuple[str, ...], tuple[str, ...]] = {
    ("on",): ("atop", "lying on"),
    ("under",): ("located underneath", "situated below"),
    ("above",): ("located above", "high above"),
    ("in",): ("placed inside", "enclosed in"),
    ("left",): ("located left of", "off to the left of"),
    ("right",): ("located right of", "off to the right of"),
    ("front",): ("located in front of", "out in front of"),
    ("behind",): ("located behind", "at the rear of"),
    ("near",): ("adjacent to", "in the vicinity of"),
    ("front", "left"): ("front left of",),
    ("front", "right"): ("front right of",),
    ("behind", "left"): ("to the rear left of",),
    ("behind", "right"): ("to the rear right of",),
}


def study_phrases() -> tuple[dict[tuple[str, ...], tuple[str, ...]], str]:
    """Spatial wordings of the vocabulary study per relation set, and where they come from."""
    from ovsg.spatial.phrases import HELDOUT_TABLE, load_phrase_table

    try:
        table = load_phrase_table(HELDOUT_TABLE)
    except FileNotFoundError:
        log.warning("no %s phrase table: the vocabulary study uses ovsg's own alternative wordings", HELDOUT_TABLE)
        return FALLBACK_STUDY_PHRASES, "fallback"
    out: dict[tuple[str, ...], list[str]] = {}
    for phrase, rels in table.phrases.items():
        out.setdefault(tuple(rels), []).append(phrase)
    merged = {rels: tuple(out.get(rels, FALLBACK_STUDY_PHRASES[rels])) for rels in FACT_RELATIONS}
    return merged, f"{table.name} ({table.hash[:12]})"


# ----------------------------------------------------------------------------- data
@dataclass(frozen=True)
class Fact:
    """One relation of a query, true in the building by construction.

    ``kind`` "spatial": the base ``relations`` hold between ``subject`` and ``object`` (node
    keys) by the geometric rules (``relations == SUPPORTS``: ``subject`` is the target and the
    anchor ``object`` rests on it); "region": ``subject`` is in the region ``object``;
    "abstract": ``subject`` (an agent) has the stated predicate ``relations[0]`` to ``object``.
    """

    kind: Literal["spatial", "region", "abstract"]
    subject: str
    relations: tuple[str, ...]
    object: str


@dataclass(frozen=True)
class EmulatedQuery:
    """A generated query: the answer, the facts it states, its graph and its two renderings."""

    building: str
    index: int
    kind: QueryKind
    target: str  # node key of the answer in the building
    label: str
    distractors: int  # same-label objects in the building besides the target
    facts: tuple[Fact, ...]
    unique: bool  # no distractor satisfies every fact (by the same rules)
    graph: QueryGraph  # what a perfect parser would make of ``text``
    text: str
    study_graph: QueryGraph  # the same for ``study_text``
    study_text: str

    def to_dict(self) -> dict[str, Any]:
        doc = asdict(self)
        doc["graph"] = format_dsl(self.graph)
        doc["study_graph"] = format_dsl(self.study_graph)
        doc["facts"] = [asdict(f) for f in self.facts]
        return doc


@dataclass(frozen=True)
class EmulatedBuilding:
    """Several scans in one scene: ``spec`` has every node (ids ``r<room>/<id>``) and the agents' relations."""

    name: str
    scans: tuple[str, ...]
    spec: SceneSpec

    def node(self, key: str) -> Node:
        for n in self.spec.nodes:
            if n.key == key:
                return n
        raise KeyError(f"building {self.name} has no node {key!r}")


# ----------------------------------------------------------------------------- buildings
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


# ----------------------------------------------------------------------------- facts
class _Facts:
    """The rules, evaluated over one building: which facts hold, and for which same-label objects."""

    def __init__(self, building: EmulatedBuilding, config: EmulatedConfig) -> None:
        self.config = config
        nodes = building.spec.nodes
        self.objects = [n for n in nodes if n.type == "object" and n.text not in NON_REFERABLE]
        self.position = {n.key: i for i, n in enumerate(self.objects)}
        self.key_to = {n.key: n for n in nodes}
        self.boxes = np.stack([n.box for n in self.objects])  # (O, 6)
        self.labels = np.array([n.text for n in self.objects])
        self.concepts = np.array([concept(n.text) for n in self.objects])
        self.regions = [n for n in nodes if n.type == "region"]
        self.stated = {(r.subject, r.predicate, r.object) for r in building.spec.relations}
        self.of_object: dict[str, list[Relation]] = {}
        for r in building.spec.relations:
            self.of_object.setdefault(r.object, []).append(r)

    def spatial_holds(self, relations: tuple[str, ...], subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Whether a spatial fact holds for each (subject, anchor) pair. Shapes: (M, 6), (M, 6) -> (M,)."""
        return spatial_fact_holds(relations, subject, anchor, self.config.max_anchor_gap)

    def satisfied(self, fact: Fact, candidates: Sequence[Node]) -> set[str]:
        """Keys of the ``candidates`` that, put in the target's place, satisfy the fact.

        The other end is any entity of the same name: any object of the anchor's label (other
        than the candidate), any region of the room's name, or the same agent and predicate.
        """
        if not candidates:
            return set()
        if fact.kind == "abstract":
            return {c.key for c in candidates if (fact.subject, fact.relations[0], c.key) in self.stated}
        if fact.kind == "region":
            name = self.key_to[fact.object].text
            rooms = np.stack([r.box for r in self.regions if r.text == name])  # (R, 6)
            boxes = np.stack([c.box for c in candidates])  # (C, 6)
            inside = margin("in", np.repeat(boxes, len(rooms), 0), np.tile(rooms, (len(boxes), 1))) > 0
            return {c.key for c, ok in zip(candidates, inside.reshape(len(boxes), -1).any(1)) if ok}
        anchors = np.flatnonzero(self.labels == self.key_to[fact.object].text)  # (A,)
        cand = np.array([self.position[c.key] for c in candidates])  # (C,)
        ci, ai = np.repeat(cand, len(anchors)), np.tile(anchors, len(cand))
        ok = self.spatial_holds(fact.relations, self.boxes[ci], self.boxes[ai]) & (ci != ai)
        hit = ok.reshape(len(cand), len(anchors)).any(1)
        return {c.key for c, h in zip(candidates, hit) if h}

    def satisfies(self, fact: Fact, node: Node) -> bool:
        return node.key in self.satisfied(fact, [node])

    def candidate_facts(self, target: Node) -> list[Fact]:
        """Spatial facts that hold between the target and its nearest objects of other labels."""
        other = np.flatnonzero(self.concepts != concept(target.text))  # not "the book behind the books"
        if len(other) == 0:
            return []
        gaps = box_gap(self.boxes[other], target.box[None])
        order = np.argsort(gaps, kind="stable")[: self.config.anchor_candidates]
        near = other[order[gaps[order] <= self.config.max_anchor_gap]]
        subject = np.broadcast_to(target.box, (len(near), 6))
        found = [
            (int(j), rels)
            for rels in (*FACT_RELATIONS, SUPPORTS)
            for j in near[self.spatial_holds(rels, subject, self.boxes[near])]
        ]
        found.sort(key=lambda jr: (int(np.flatnonzero(near == jr[0])[0]), (*FACT_RELATIONS, SUPPORTS).index(jr[1])))
        return [Fact("spatial", target.key, rels, self.objects[j].key) for j, rels in found]

    def region_of(self, target: Node) -> Node | None:
        region = self.key_to.get(target.key.split("/", 1)[0] + "/room")
        if region is not None and margin("in", target.box[None], region.box[None])[0] > 0:
            return region
        return None

    def distractors(self, target: Node) -> list[Node]:
        return [o for o in self.objects if o.text == target.text and o.key != target.key]


def spatial_fact_holds(
    relations: tuple[str, ...], subject: np.ndarray, anchor: np.ndarray, max_gap: float
) -> np.ndarray:
    """The generator's reading of a spatial fact "subject <relations> anchor", by the geometric rules.

    Every base relation has margin > 0, a lone left/right/front/behind also holds within the
    anchor's lateral strip (``rules.lateral_margin``: straight out, not diagonal), "in" also
    needs the whole subject box inside the anchor's (``IN_TOLERANCE``), and the boxes are at
    most ``max_gap`` apart. ``relations == SUPPORTS`` reads "anchor on subject".

    Shapes:
        subject: (M, 6), anchor: (M, 6) -> (M,) bool
    """
    subject, anchor = np.atleast_2d(subject), np.atleast_2d(anchor)
    if relations == SUPPORTS:
        ok = holds(("on",), anchor, subject)
    else:
        ok = holds(relations, subject, anchor)
        if len(relations) == 1 and relations[0] in DIRECTIONAL:
            ok &= lateral_margin(relations[0], subject, anchor) > 0
        if "in" in relations:  # the whole box inside, not just its centre: a chair tucked under a table is not "in" it
            ok &= np.all(subject[:, :3] >= anchor[:, :3] - IN_TOLERANCE, axis=1)
            ok &= np.all(subject[:, 3:] <= anchor[:, 3:] + IN_TOLERANCE, axis=1)
    return ok & (box_gap(subject, anchor) <= max_gap)


def choose_spatial_facts(
    config: EmulatedConfig, rng: np.random.Generator, facts: _Facts, target: Node, distractors: Sequence[Node]
) -> list[Fact]:
    """1..``max_spatial_facts`` spatial facts of the target, each chosen to rule out the most distractors.

    Greedy: the fact that the fewest remaining distractors satisfy, then, among facts whose anchor
    names another concept, the one that leaves the fewest. Ties go to the fact asserting fewer
    base relations (a diagonal only where it says more), then are broken at random.
    """
    options = facts.candidate_facts(target)
    if not options:
        return []
    n = int(rng.integers(1, config.max_spatial_facts + 1))
    satisfied = [facts.satisfied(f, distractors) for f in options]
    chosen: list[int] = []
    remaining = {d.key for d in distractors}
    for _ in range(n):
        used = {concept(facts.key_to[options[i].object].text) for i in chosen}
        pick = [
            i
            for i in range(len(options))
            if i not in chosen and concept(facts.key_to[options[i].object].text) not in used
        ]
        if not pick:
            break
        # fewest distractors left, then the simplest wording ("left of" over "in front of and to the left of")
        cost = np.array([(len(remaining & satisfied[i]), len(options[i].relations)) for i in pick])
        least = cost[np.lexsort((cost[:, 1], cost[:, 0]))[0]]
        best = [pick[i] for i in np.flatnonzero(np.all(cost == least, axis=1))]
        i = best[int(rng.integers(len(best)))]
        chosen.append(i)
        remaining &= satisfied[i]
    return [options[i] for i in chosen]


def choose_targets(
    config: EmulatedConfig, rng: np.random.Generator, facts: _Facts, relations: Sequence[Relation]
) -> list[Node]:
    """Targets in draw order: labels uniform among ambiguous labels, then an instance; agent-related first.

    The first ``agent_target_share`` of the draws (as far as there are such objects) come from
    objects an agent relates to, so that whole queries can name an agent.
    """
    by_label: dict[str, list[Node]] = {}
    for o in facts.objects:
        by_label.setdefault(o.text, []).append(o)
    ambiguous = {label: items for label, items in by_label.items() if len(items) >= 2}
    related = {r.object for r in relations}
    order: list[Node] = []
    taken: set[str] = set()
    n_agent = int(round(config.agent_target_share * config.queries_per_building))
    pools = [{lb: [o for o in items if o.key in related] for lb, items in ambiguous.items()}, ambiguous]
    for pool_index, pool in enumerate(pools):
        pool = {lb: list(items) for lb, items in pool.items() if items}
        limit = n_agent if pool_index == 0 else None
        count = 0
        while pool and (limit is None or count < limit):
            labels = sorted(pool)
            label = labels[int(rng.integers(len(labels)))]
            items = pool[label]
            node = items.pop(int(rng.integers(len(items))))
            if not items:
                del pool[label]
            if node.key in taken:
                continue
            taken.add(node.key)
            order.append(node)
            count += 1
    return order


def make_queries(config: EmulatedConfig, rng: np.random.Generator, building: EmulatedBuilding) -> list[EmulatedQuery]:
    """``queries_per_building`` targets, each as an object-only and a whole query, rendered twice.

    Separate child generators draw the facts, the standard rendering and the study rendering,
    so the standard queries do not depend on the study's draws.
    """
    fact_rng, text_rng, study_rng = rng.spawn(3)
    facts = _Facts(building, config)
    study_wording, _ = study_phrases()
    out: list[EmulatedQuery] = []
    for target in choose_targets(config, fact_rng, facts, building.spec.relations):
        if len(out) >= 2 * config.queries_per_building:
            break
        distractors = facts.distractors(target)
        spatial = choose_spatial_facts(config, fact_rng, facts, target, distractors)
        if not spatial:
            continue
        context: list[Fact] = []
        agent_rels = facts.of_object.get(target.key, [])
        if agent_rels:
            scored = [
                (len(facts.satisfied(Fact("abstract", r.subject, (r.predicate,), r.object), distractors)), i)
                for i, r in enumerate(agent_rels)
            ]
            fewest = min(s for s, _ in scored)
            best = [i for s, i in scored if s == fewest]
            r = agent_rels[best[int(fact_rng.integers(len(best)))]]
            context.append(Fact("abstract", r.subject, (r.predicate,), target.key))
        region = facts.region_of(target)
        if region is not None and (not context or fact_rng.random() < config.region_share):
            context.insert(0, Fact("region", target.key, ("in",), region.key))
        if not context:
            continue
        for kind, query_facts in (("object-only", spatial), ("whole", [*spatial, *context])):
            left = {d.key for d in distractors}
            for f in query_facts:
                left &= facts.satisfied(f, distractors)
            unique = not left
            text, graph = render(query_facts, target, facts.key_to, text_rng, RENDER_PHRASES, {})
            study_text, study_graph = render(query_facts, target, facts.key_to, study_rng, study_wording, SYNONYMS)
            out.append(
                EmulatedQuery(
                    building=building.name,
                    index=len(out),
                    kind=kind,  # type: ignore[arg-type]
                    target=target.key,
                    label=target.text,
                    distractors=len(distractors),
                    facts=tuple(query_facts),
                    unique=unique,
                    graph=graph,
                    text=text,
                    study_graph=study_graph,
                    study_text=study_text,
                )
            )
    if len(out) < 2 * config.queries_per_building:
        log.info(
            "%s: %d targets with usable facts (asked for %d)", building.name, len(out) // 2, config.queries_per_building
        )
    return out


# ----------------------------------------------------------------------------- English
def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def concept(label: str) -> str:
    """A label up to number, so that "book" and "books" never anchor each other."""
    words = label.lower().split()
    if _plural(words[-1]):
        words[-1] = words[-1][:-2] if words[-1].endswith(("shes", "ches", "xes", "sses")) else words[-1][:-1]
    return " ".join(words)


def _plural(name: str) -> bool:
    """A rough English plural test, for "that is" / "that are" ("the kitchen cabinets that are ...")."""
    last = name.split()[-1]
    return last.endswith("s") and not last.endswith(("ss", "us", "is"))


def _pick(rng: np.random.Generator, options: Sequence[str]) -> str:
    return options[int(rng.integers(len(options)))]


def render(
    facts: Sequence[Fact],
    target: Node,
    nodes: dict[str, Node],
    rng: np.random.Generator,
    phrases: dict[tuple[str, ...], tuple[str, ...]],
    synonyms: dict[str, tuple[str, ...]],
) -> tuple[str, QueryGraph]:
    """English for a target and its facts, and the query graph that says exactly that.

    Clauses are ordered so that each describes the target when read by the offline parser's
    attachment rules: an agent clause right after the noun (then a comma), the room before
    the other relations or in a sentence of its own, several relations joined by "and" or ",".
    Names come from ``synonyms`` where a label has any (kept when a synonym would collide with
    another name of the query); spatial wording from ``phrases``.
    """
    labels = [target.text] + [nodes[f.object].text for f in facts if f.kind == "spatial"]
    names: dict[str, str] = {}
    for label in labels:
        if label in names:
            continue
        choice = _pick(rng, synonyms[label]) if synonyms.get(label) else label
        names[label] = label if choice in names.values() or choice in labels else choice
    t_name = names[target.text]
    t_node = QueryNode(t_name)
    edges: list[QueryEdge] = []
    prefix = ""
    agent_clause = ""
    region_text = ""
    region_sentence = False
    mods: list[str] = []
    for f in facts:
        if f.kind == "abstract":
            agent = nodes[f.subject].text
            verb = PREDICATES[f.relations[0]]
            form, template = AGENT_FORMS[verb][int(rng.integers(len(AGENT_FORMS[verb])))]
            if form == "prefix":
                prefix = template.format(agent=agent)
            else:
                agent_clause = template.format(agent=agent)
            edges.append(QueryEdge(QueryNode(agent.lower(), "agent"), verb, t_node, "abstract"))
        elif f.kind == "region":
            room = nodes[f.object].text
            phrase = _pick(rng, REGION_PHRASES)
            region_sentence = bool(rng.random() < 0.3) and not _plural(t_name)
            region_text = f"{phrase} the {room}"
            edges.append(QueryEdge(t_node, phrase, QueryNode(room, "region")))
        else:
            a_name = names[nodes[f.object].text]
            if f.relations == SUPPORTS:
                mods.append(_pick(rng, SUPPORT_FORMS).format(a=f"{_article(a_name)} {a_name}", anchor=a_name))
                edges.append(QueryEdge(QueryNode(a_name), "on", t_node))
            else:
                phrase = _pick(rng, phrases[f.relations])
                verb = "are" if _plural(t_name) else "is"
                lead = _pick(rng, ("", "", "", f"that {verb} ", f"which {verb} "))
                mods.append(f"{lead}{phrase} the {a_name}")
                edges.append(QueryEdge(t_node, phrase, QueryNode(a_name)))
    head = f"{prefix} {t_name}" if prefix else t_name
    parts: list[str] = []
    if region_text and not region_sentence:
        parts.append(region_text)
    parts += mods
    body = head
    if agent_clause:
        body += f" {agent_clause}"
        if parts:
            body += ","
    for i, part in enumerate(parts):
        if i == 0:
            body += f" {part}"
        else:
            body += _pick(rng, (" and ", ", ")) + part
    text = _pick(rng, COMMANDS).format(np=body if prefix else f"the {body}")
    if region_text and region_sentence:
        room_phrase, room = region_text.split(" the ", 1)
        text = text.rstrip(".?") + ". " + _pick(rng, REGION_SENTENCES).format(phrase=room_phrase, region=room)
    return text[0].upper() + text[1:], QueryGraph(t_node, tuple(edges))


# ----------------------------------------------------------------------------- entry point
def generate(
    config: EmulatedConfig, rng: np.random.Generator, scans: ScanNetScenes
) -> list[tuple[EmulatedBuilding, list[EmulatedQuery]]]:
    """Every building of the benchmark with its queries.

    Building i is drawn from the i-th child of ``rng`` (``rng.spawn``), so a building does not
    depend on how many others are generated, and evaluation can run them in any order.
    """
    pool = scan_pool(config, scans)
    out = []
    for index, child in enumerate(rng.spawn(config.buildings)):
        layout_rng, query_rng = child.spawn(2)
        building = make_building(config, layout_rng, scans, pool, index)
        out.append((building, make_queries(config, query_rng, building)))
    return out


def manifest(config: EmulatedConfig, data: Sequence[tuple[EmulatedBuilding, list[EmulatedQuery]]]) -> dict[str, Any]:
    """Generator, version, seed, config and counts of a generated benchmark."""
    queries = [q for _, qs in data for q in qs]
    kinds = Counter(q.kind for q in queries)
    _, source = study_phrases()
    return {
        "generator": GENERATOR,
        "version": GENERATOR_VERSION,
        "seed": config.seed,
        "config": asdict(config),
        "buildings": len(data),
        "scans": len({s for b, _ in data for s in b.scans}),
        "objects": sum(sum(1 for n in b.spec.nodes if n.type == "object") for b, _ in data),
        "agents": sum(sum(1 for n in b.spec.nodes if n.type == "agent") for b, _ in data),
        "abstract_relations": sum(len(b.spec.relations) for b, _ in data),
        "queries": dict(sorted(kinds.items())),
        "unique": {k: sum(q.unique for q in queries if q.kind == k) for k in sorted(kinds)},
        "study_phrases": source,
    }
