"""``ovsg bench`` query mix: relations that hold by the rules, with chains, negations and size attributes."""

from __future__ import annotations

import numpy as np

from ovsg.benchmarks.synthetic import RELATION_PHRASES, sample_queries, synthetic_scene
from ovsg.spatial.rules import holds

PHRASE_RELATION = {phrase: rel for rel, phrase in RELATION_PHRASES.items()}


def test_the_mix_holds_by_the_rules_and_covers_trees_negation_and_attributes():
    rng = np.random.default_rng(0)
    spec = synthetic_scene(300, rng)
    queries = sample_queries(spec, 60, rng)
    objects = [n for n in spec.nodes if n.type == "object"]
    boxes = {label: np.stack([o.box for o in objects if o.text == label]) for label in {o.text for o in objects}}
    chains = negations = attributes = 0
    for q in queries:
        attributes += bool(q.target.attributes)
        chains += any(b.depth > 1 for b in q.tree())
        for edge in q.edges:
            if edge.type != "spatial" or edge.object.type != "object":
                continue
            rel = (PHRASE_RELATION[edge.phrase],)
            subject, anchor = boxes[edge.subject.name], boxes[edge.object.name]
            pairs = holds(rel, np.repeat(subject, len(anchor), 0), np.tile(anchor, (len(subject), 1)))
            if edge.negated:  # the target (one of its label) is under no object of the anchor's label
                negations += 1
                assert edge.subject == q.target and not pairs.reshape(len(subject), -1).any(axis=1).all()
            else:
                assert pairs.any(), edge
    assert len(queries) == 60 and min(chains, negations, attributes) >= 3


def test_a_building_stacks_its_rooms_on_storeys_and_its_queries_name_them():
    spec = synthetic_scene(600, np.random.default_rng(0), floors=3)
    storeys = [n for n in spec.nodes if n.type == "region" and n.key.startswith("floor")]
    assert [s.text for s in storeys] == ["ground floor", "first floor", "second floor"]
    objects = np.stack([n.box for n in spec.nodes if n.type == "object"])
    floor_boxes = np.stack([s.box for s in storeys])
    inside = holds(("in",), np.repeat(objects, 3, 0), np.tile(floor_boxes, (len(objects), 1))).reshape(-1, 3)
    assert (inside.sum(axis=1) == 1).all() and inside.any(axis=0).all()  # each object on one storey, none empty
    queries = sample_queries(spec, 40, np.random.default_rng(1))
    placed = [e for q in queries for e in q.edges if e.subject.type == "region"]
    assert len(placed) >= 5 and {e.object.name for e in placed} <= {s.text for s in storeys}
    again = synthetic_scene(600, np.random.default_rng(0), floors=3)
    assert [(n.key, n.text) for n in again.nodes] == [(n.key, n.text) for n in spec.nodes]  # the seed fixes it
