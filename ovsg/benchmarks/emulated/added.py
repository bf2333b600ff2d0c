"""Facts for what people add to a referring expression: query trees, negation and size.

Each added kind is decided by the generator's own readings of the boxes (``facts``), never by
a scorer under test, and is chosen so that it is what tells the target apart:

- ``chain``: "the cup on the table that is next to the sofa". The anchor's label is ambiguous,
  a distractor stands in the same relation to another instance of it (the star alone does not
  tell the target apart), and the anchor's own spatial fact holds for it and for no other
  object of its label.
- ``negation``: "the chair that is not next to a bin". The target is clearly not in the
  relation to any object of the anchor's label (every base margin below ``-NEGATION_CLEARANCE``);
  the distractors the query leaves are in it. Alone, or after one spatial fact of the target
  when the negation alone does not rule every distractor out.
- ``size``: "the largest chair" / "the large chair": the target clearly wins a size rule
  (``facts.SIZE_RULES``) against every other object of its label.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ovsg.benchmarks.emulated.facts import SIZE_RULES, BuildingFacts, Fact, size_rule_holds
from ovsg.benchmarks.emulated.nouns import concept
from ovsg.benchmarks.emulated.vocabulary import SUPPORTS
from ovsg.graph.scene_graph import Node
from ovsg.spatial.rules import margin

#: Relation sets a negated fact may deny: the ones people negate ("not on", "not in", "not under",
#: "not next to", "that doesn't have a bag on it").
NEGATABLE: tuple[tuple[str, ...], ...] = (("on",), ("in",), ("under",), ("near",), SUPPORTS)
#: A denied relation is clearly false of the target: every anchor's rule margin is below minus this (m).
NEGATION_CLEARANCE = 0.2


def clearly_fails(relations: tuple[str, ...], subject: np.ndarray, anchors: np.ndarray) -> bool:
    """Whether "subject <relations> anchor" is false by more than ``NEGATION_CLEARANCE`` for every anchor.

    Shapes:
        subject: (6,), anchors: (K, 6)
    """
    sub = np.broadcast_to(subject, anchors.shape)
    if relations == SUPPORTS:
        worst = margin("on", anchors, sub)
    else:
        worst = np.min([margin(r, sub, anchors) for r in relations], axis=0)
    return bool(np.all(worst < -NEGATION_CLEARANCE))


def _draw(rng: np.random.Generator, options: Sequence[list[Fact]]) -> list[Fact]:
    """One option, uniformly among those asserting the fewest base relations."""
    if not options:
        return []
    cost = [sum(len(f.relations) for f in option) for option in options]
    best = [o for o, c in zip(options, cost) if c == min(cost)]
    return best[int(rng.integers(len(best)))]


def choose_chain(
    rng: np.random.Generator, facts: BuildingFacts, target: Node, distractors: Sequence[Node]
) -> list[Fact]:
    """[target fact, anchor fact] of a query tree that tells the target apart where the star does not; [] if none."""
    options = []
    picking: dict[str, list[Fact]] = {}  # anchor key -> its facts that no other object of its label satisfies
    for first in facts.candidate_facts(target):
        anchor = facts.key_to[first.object]
        same = facts.same_label(anchor)
        if first.relations == SUPPORTS or len(same) < 2 or not facts.satisfied(first, distractors):
            continue
        if anchor.key not in picking:
            picking[anchor.key] = [
                f
                for f in facts.candidate_facts(anchor)
                if f.relations != SUPPORTS and facts.satisfied(f, same) == {anchor.key}
            ]
        for second in picking[anchor.key]:
            if concept(facts.key_to[second.object].text) == concept(target.text):
                continue
            if not facts.satisfying_all([first, second], distractors):
                options.append([first, second])
    return _draw(rng, options)


def choose_negation(
    rng: np.random.Generator, facts: BuildingFacts, target: Node, distractors: Sequence[Node]
) -> list[Fact]:
    """A negated fact that rules out every distractor (after one spatial fact of the target if need be); [] if none."""
    denied: dict[tuple[tuple[str, ...], str], str] = {}  # (relations, anchor label) -> an anchor a distractor has
    for d in distractors:
        for f in facts.candidate_facts(d):
            if f.relations in NEGATABLE:
                denied.setdefault((f.relations, facts.key_to[f.object].text), f.object)
    negations = []
    for (relations, label), anchor in denied.items():
        anchors = np.stack([o.box for o in facts.objects if o.text == label])  # (K, 6)
        if clearly_fails(relations, target.box, anchors):
            negations.append(Fact("spatial", target.key, relations, anchor, negated=True))
    alone = [[n] for n in negations if not facts.satisfied(n, distractors)]
    if alone:
        return _draw(rng, alone)
    paired = []
    for first in facts.candidate_facts(target):
        left = facts.satisfied(first, distractors)
        for n in negations:
            same_anchor = facts.key_to[n.object].text == facts.key_to[first.object].text
            if left and not same_anchor and not facts.satisfying_all([first, n], distractors):
                paired.append([first, n])
    return _draw(rng, paired)


def choose_size(
    rng: np.random.Generator, facts: BuildingFacts, target: Node, distractors: Sequence[Node]
) -> list[Fact]:
    """A size fact the target clearly wins against every distractor; [] if none."""
    others = np.stack([d.box for d in distractors])  # (D, 6)
    rules = [r for r in SIZE_RULES if size_rule_holds(r, target.box, others)]
    if not rules:
        return []
    return [Fact("size", target.key, (rules[int(rng.integers(len(rules)))],), "")]


#: The fact chooser of each added kind: (rng, facts, target, distractors) -> the query's facts ([] if none).
CHOOSERS: dict[str, Callable[[np.random.Generator, BuildingFacts, Node, Sequence[Node]], list[Fact]]] = {
    "chain": choose_chain,
    "negation": choose_negation,
    "size": choose_size,
}
