"""Facts: which relations hold in a building by the geometric rules, and which a query states.

A spatial fact is "target <relation> anchor" with margin > 0 for a nearby anchor of another
concept (boxes at most ``max_anchor_gap`` apart; a lone left/right/front/behind also within
the anchor's lateral strip; "in" with the whole box inside; see ``spatial_fact_holds``).
Targets are objects with same-label distractors; facts are chosen to rule the distractors
out, and the context of a whole query (the room, an agent relation) likewise. The added
kinds (``added``) also state facts about an anchor, negated facts and size facts
(``size_rule_holds``). No scorer that is evaluated (SRP, grounding engine) takes part: every
relation set is read once per building for every pair of objects (``BuildingFacts.pair_holds``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ovsg.benchmarks.emulated.building import EmulatedBuilding
from ovsg.benchmarks.emulated.config import EmulatedConfig
from ovsg.benchmarks.emulated.nouns import concept
from ovsg.benchmarks.emulated.vocabulary import FACT_RELATIONS, NON_REFERABLE, SIZE_WORDS, SUPPORTS
from ovsg.graph.box import box_gap
from ovsg.graph.scene_graph import Node, Relation
from ovsg.spatial.rules import DIRECTIONAL, holds, lateral_margin, margin

#: Every relation set a spatial fact may assert.
ASSERTABLE: tuple[tuple[str, ...], ...] = (*FACT_RELATIONS, SUPPORTS)
#: Slack (m) by which an object "in" another may stick out of its box.
IN_TOLERANCE = 0.05


@dataclass(frozen=True)
class Fact:
    """One relation of a query, true in the building by construction.

    ``kind`` "spatial": the base ``relations`` hold between ``subject`` and ``object`` (node
    keys) by the geometric rules (``relations == SUPPORTS``: ``subject`` is the target and the
    anchor ``object`` rests on it); "region": ``subject`` is in the region ``object``;
    "abstract": ``subject`` (an agent) has the stated predicate ``relations[0]`` to ``object``;
    "size": ``subject`` is the largest / smallest / tallest of its label by a clear margin
    (``relations[0]``, a key of ``SIZE_RULES``; ``object`` is empty).

    A ``negated`` spatial fact holds when the relation holds for no object of ``object``'s label
    ("the chair that is not next to a bin"); ``object`` is one such object, the one a distractor
    stands in that relation to. A spatial fact whose ``subject`` is not the target describes an
    anchor (a query tree: "the cup on the table that is next to the sofa").
    """

    kind: Literal["spatial", "region", "abstract", "size"]
    subject: str
    relations: tuple[str, ...]
    object: str
    negated: bool = False

    @property
    def about(self) -> str:
        """Key of the entity the fact describes: the subject, or the object an agent relates to."""
        return self.object if self.kind == "abstract" else self.subject


class BuildingFacts:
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
        # every fact relation set between every ordered pair of objects, once: (R, O, O), [r, subject, anchor]
        n = len(self.objects)
        si, ai = np.repeat(np.arange(n), n), np.tile(np.arange(n), n)
        self.pair_holds = np.stack(
            [self.spatial_holds(rels, self.boxes[si], self.boxes[ai]).reshape(n, n) for rels in ASSERTABLE]
        )
        self.pair_holds[:, np.arange(n), np.arange(n)] = False
        self._candidate_facts: dict[str, list[Fact]] = {}
        self.of_label = {label: np.flatnonzero(self.labels == label) for label in set(self.labels)}

    def spatial_holds(self, relations: tuple[str, ...], subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        """Whether a spatial fact holds for each (subject, anchor) pair. Shapes: (M, 6), (M, 6) -> (M,)."""
        return spatial_fact_holds(relations, subject, anchor, self.config.max_anchor_gap)

    def satisfied(self, fact: Fact, candidates: Sequence[Node], anchors: set[str] | None = None) -> set[str]:
        """Keys of the ``candidates`` that, put in the target's place, satisfy the fact.

        The other end is any entity of the same name: any object of the anchor's label (other
        than the candidate; only those in ``anchors`` when given: an anchor picked out by its own
        facts), any region of the room's name, or the same agent and predicate. A negated fact
        is satisfied by the candidates that do not satisfy it un-negated.
        """
        if not candidates:
            return set()
        if fact.negated:
            return {c.key for c in candidates} - self.satisfied(replace(fact, negated=False), candidates, anchors)
        if fact.kind == "size":
            return {c.key for c in candidates if self.size_rule_holds(fact.relations[0], c)}
        if fact.kind == "abstract":
            return {c.key for c in candidates if (fact.subject, fact.relations[0], c.key) in self.stated}
        if fact.kind == "region":
            name = self.key_to[fact.object].text
            rooms = np.stack([r.box for r in self.regions if r.text == name])  # (R, 6)
            boxes = np.stack([c.box for c in candidates])  # (C, 6)
            inside = margin("in", np.repeat(boxes, len(rooms), 0), np.tile(rooms, (len(boxes), 1))) > 0
            return {c.key for c, ok in zip(candidates, inside.reshape(len(boxes), -1).any(1)) if ok}
        if anchors is None:
            anchor_idx = self.of_label[self.key_to[fact.object].text]  # (A,)
        else:
            anchor_idx = np.array([self.position[a] for a in anchors], dtype=int)
        if len(anchor_idx) == 0:
            return set()
        cand = [self.position[c.key] for c in candidates]  # (C,)
        hit = self.pair_holds[ASSERTABLE.index(fact.relations)][cand][:, anchor_idx].any(1)  # (C,)
        return {c.key for c, h in zip(candidates, hit) if h}

    def satisfying_all(self, facts: Sequence[Fact], candidates: Sequence[Node]) -> set[str]:
        """Keys of the ``candidates`` that satisfy every one of ``facts`` (none left: the facts are unique).

        ``facts[0]`` is about the target. A fact about an anchor (a query tree) narrows the
        objects of the anchor's label that the fact naming it may be satisfied with: "on the
        table that is next to the sofa" holds on tables next to a sofa only.
        """
        if not facts:
            return {c.key for c in candidates}
        return self._satisfying(facts, candidates, facts[0].about)

    def _satisfying(self, facts: Sequence[Fact], candidates: Sequence[Node], about: str) -> set[str]:
        left = {c.key for c in candidates}
        for f in facts:
            if f.about != about:
                continue
            anchors = None
            if f.kind == "spatial" and any(g.about == f.object for g in facts):
                label = self.key_to[f.object].text
                anchors = self._satisfying(facts, [o for o in self.objects if o.text == label], f.object)
            left &= self.satisfied(f, candidates, anchors)
        return left

    def same_label(self, node: Node) -> list[Node]:
        """The referable objects with ``node``'s label, ``node`` included."""
        return [o for o in self.objects if o.text == node.text]

    def size_rule_holds(self, rule: str, node: Node) -> bool:
        """Whether ``node`` is, by the rule ``rule`` (``SIZE_RULES``), clearly the largest / smallest /
        tallest of the objects with its label (false when it has no other)."""
        others = [o for o in self.same_label(node) if o.key != node.key]
        return bool(others) and size_rule_holds(rule, node.box, np.stack([o.box for o in others]))

    def candidate_facts(self, target: Node) -> list[Fact]:
        """Spatial facts that hold between the target and its nearest objects of other labels
        (nearest anchor first, then in ``ASSERTABLE`` order)."""
        if target.key not in self._candidate_facts:
            other = np.flatnonzero(self.concepts != concept(target.text))  # not "the book behind the books"
            gaps = box_gap(self.boxes[other], target.box[None])
            order = np.argsort(gaps, kind="stable")[: self.config.anchor_candidates]
            near = other[order[gaps[order] <= self.config.max_anchor_gap]]
            t = self.position[target.key]
            self._candidate_facts[target.key] = [
                Fact("spatial", target.key, rels, self.objects[j].key)
                for j in near
                for k, rels in enumerate(ASSERTABLE)
                if self.pair_holds[k, t, j]
            ]
        return self._candidate_facts[target.key]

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


#: Size rules: what is compared and by how much the target must win (a ratio, and metres for heights).
#: "largest": volume >= SIZE_RATIO x every other's; "smallest": <= every other's / SIZE_RATIO;
#: "tallest": z extent >= HEIGHT_RATIO x and HEIGHT_MARGIN m more than every other's.
SIZE_RULES = ("largest", "smallest", "tallest")
SIZE_RATIO = 1.5
HEIGHT_RATIO = 1.25
HEIGHT_MARGIN = 0.15


def size_rule_holds(rule: str, box: np.ndarray, others: np.ndarray) -> bool:
    """The generator's reading of a size fact: ``box`` (6,) clearly wins ``rule`` against ``others`` (K, 6)."""
    extent, other_extent = box[3:] - box[:3], others[:, 3:] - others[:, :3]
    if rule == "largest":
        return bool(np.prod(extent) >= SIZE_RATIO * np.prod(other_extent, axis=1).max())
    if rule == "smallest":
        return bool(SIZE_RATIO * np.prod(extent) <= np.prod(other_extent, axis=1).min())
    if rule == "tallest":
        tallest = other_extent[:, 2].max()
        return bool(extent[2] >= HEIGHT_RATIO * tallest and extent[2] >= tallest + HEIGHT_MARGIN)
    raise ValueError(f"unknown size rule {rule!r}; choose one of: {', '.join(SIZE_RULES)}")


if set(SIZE_WORDS) != set(SIZE_RULES):
    raise ValueError(f"emulated_words.json: size_words must word exactly the size rules {SIZE_RULES}")


def choose_spatial_facts(
    config: EmulatedConfig, rng: np.random.Generator, facts: BuildingFacts, target: Node, distractors: Sequence[Node]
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
    config: EmulatedConfig, rng: np.random.Generator, facts: BuildingFacts, relations: Sequence[Relation]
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


def choose_context(
    config: EmulatedConfig, rng: np.random.Generator, facts: BuildingFacts, target: Node, distractors: Sequence[Node]
) -> list[Fact]:
    """What a whole query adds to the spatial facts: the target's room and/or an agent relation.

    The agent relation is the one that the fewest distractors share (ties at random); the room
    is named always when there is no agent relation, else with ``region_share``. Empty when
    the target has neither (it then gives no queries).
    """
    context: list[Fact] = []
    agent_rels = facts.of_object.get(target.key, [])
    if agent_rels:
        scored = [
            (len(facts.satisfied(Fact("abstract", r.subject, (r.predicate,), r.object), distractors)), i)
            for i, r in enumerate(agent_rels)
        ]
        fewest = min(s for s, _ in scored)
        best = [i for s, i in scored if s == fewest]
        r = agent_rels[best[int(rng.integers(len(best)))]]
        context.append(Fact("abstract", r.subject, (r.predicate,), target.key))
    region = facts.region_of(target)
    if region is not None and (not context or rng.random() < config.region_share):
        context.insert(0, Fact("region", target.key, ("in",), region.key))
    return context
