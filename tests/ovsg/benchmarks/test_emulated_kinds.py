"""The emulated benchmark's added kinds (chain, negation, size) on a few small buildings of the shared ScanNet data.

As in ``test_emulated.py``, the facts are checked with the geometric rules directly
(``ovsg.spatial.rules``), not with the generator's helpers: a generator that states a
relation the rules deny, or a distractor the query does not rule out, fails here.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from ovsg.benchmarks.emulated import ADDED_KINDS, EmulatedConfig, generate
from ovsg.benchmarks.emulated.added import NEGATION_CLEARANCE, clearly_fails
from ovsg.benchmarks.emulated.facts import HEIGHT_MARGIN, HEIGHT_RATIO, SIZE_RATIO, size_rule_holds
from ovsg.benchmarks.emulated.vocabulary import NON_REFERABLE, SIZE_WORDS, SUPPORTS
from ovsg.graph.box import box_gap
from ovsg.scenes import default_data_root
from ovsg.spatial.rules import DIRECTIONAL, lateral_margin, margin

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)
CONFIG = EmulatedConfig(seed=3, buildings=3, queries_per_building=8)


@pytest.fixture(scope="module")
def scans():
    from ovsg.scenes import ScanNetScenes

    return ScanNetScenes(DATA)


@pytest.fixture(scope="module")
def data(scans):
    return generate(CONFIG, np.random.default_rng(CONFIG.seed), scans)


def _objects(building, label):
    return [n for n in building.spec.nodes if n.type == "object" and n.text == label]


def _rule_holds(relations, subject, anchor) -> bool:
    """A spatial fact read from the rules: every margin > 0, straight out for a lone direction,
    the whole box inside for "in", boxes within the config's gap; SUPPORTS reads "anchor on subject"."""
    if subject.key == anchor.key or float(box_gap(subject.box, anchor.box)) > CONFIG.max_anchor_gap:
        return False
    s, a = subject.box[None], anchor.box[None]
    if relations == SUPPORTS:
        return bool(margin("on", a, s)[0] > 0)
    ok = all(margin(r, s, a)[0] > 0 for r in relations)
    if ok and len(relations) == 1 and relations[0] in DIRECTIONAL:
        ok = bool(lateral_margin(relations[0], s, a)[0] > 0)
    if ok and "in" in relations:
        ok = bool(np.all(s[0, :3] >= a[0, :3] - 0.05) and np.all(s[0, 3:] <= a[0, 3:] + 0.05))
    return ok


def _holds_with_any(building, relations, subject, anchor_label, only=None) -> bool:
    return any(
        _rule_holds(relations, subject, a) for a in _objects(building, anchor_label) if only is None or a.key in only
    )


def _of_kind(data, kind):
    out = [(b, q) for b, qs in data for q in qs if q.kind == kind]
    assert out, f"no {kind} queries generated"
    return out


def test_size_rule_needs_a_clear_margin():
    box = np.array([0, 0, 0, 1, 1, 1.0])
    smaller = np.array([[0, 0, 0, 1, 1, 1 / SIZE_RATIO], [0, 0, 0, 0.5, 0.5, 0.5]])
    assert size_rule_holds("largest", box, smaller)
    assert not size_rule_holds("largest", box, np.array([[0, 0, 0, 1, 1, 0.9]]))  # larger, but not clearly
    assert size_rule_holds("smallest", smaller[1], np.array([box]))
    low = 1.0 / HEIGHT_RATIO
    assert size_rule_holds("tallest", box, np.array([[0, 0, 0, 2, 2, low]]))  # tallest even if not largest
    assert not size_rule_holds("tallest", box * 0.3, np.array([[0, 0, 0, 1, 1, 0.3 / HEIGHT_RATIO]]))  # < margin
    assert 0.3 - 0.3 / HEIGHT_RATIO < HEIGHT_MARGIN
    with pytest.raises(ValueError, match="choose one of"):
        size_rule_holds("widest", box, smaller)
    assert set(SIZE_WORDS) == {"largest", "smallest", "tallest"}


def test_negation_needs_the_relation_clearly_false():
    chair = np.array([0, 0, 0, 0.5, 0.5, 1.0])
    far = np.array([[0.5 + NEGATION_CLEARANCE + 0.35, 0, 0, 2, 0.5, 1]])  # gap beyond "near" and the clearance
    close = np.array([[0.5 + 0.35, 0, 0, 2, 0.5, 1]])  # not near by the rule (gap > 0.3), but not clearly
    assert clearly_fails(("near",), chair, far)
    assert not clearly_fails(("near",), chair, close)
    assert not clearly_fails(("near",), chair, np.concatenate([far, close]))  # every anchor must be clear
    bag_on = np.array([[0.1, 0.1, 1.0, 0.4, 0.4, 1.3]])
    assert not clearly_fails(SUPPORTS, chair, bag_on) and clearly_fails(SUPPORTS, chair, bag_on + [3, 0, 0, 3, 0, 0])


@needs_data
def test_every_added_kind_is_generated_unique_and_reproducible(scans, data):
    kinds = Counter(q.kind for _, qs in data for q in qs)
    assert all(0 < kinds[k] <= CONFIG.buildings * CONFIG.queries_per_building for k in ADDED_KINDS), kinds
    assert all(q.unique for _, qs in data for q in qs if q.kind in ADDED_KINDS)
    again = generate(CONFIG, np.random.default_rng(CONFIG.seed), scans)
    assert [q.to_dict() for _, qs in again for q in qs] == [q.to_dict() for _, qs in data for q in qs]


@needs_data
def test_a_kind_left_out_leaves_the_others_unchanged(scans, data):
    """Each kind draws from its own generator: the paper's kinds are v1's, whatever else is generated."""

    def by_kind(generated, kind):
        return [(q.target, q.text, q.study_text, q.facts) for _, qs in generated for q in qs if q.kind == kind]

    paper = generate(
        EmulatedConfig(seed=3, buildings=3, queries_per_building=8, kinds=("object-only", "whole")),
        np.random.default_rng(3),
        scans,
    )
    assert {q.kind for _, qs in paper for q in qs} == {"object-only", "whole"}
    for kind in ("object-only", "whole"):
        assert by_kind(paper, kind) == by_kind(data, kind)
    sizes = generate(
        EmulatedConfig(seed=3, buildings=3, queries_per_building=8, kinds=("size",)), np.random.default_rng(3), scans
    )
    assert by_kind(sizes, "size") == by_kind(data, "size")
    with pytest.raises(ValueError, match="kinds"):
        EmulatedConfig(kinds=("colour",))  # type: ignore[arg-type]


@needs_data
def test_chain_anchor_is_picked_out_by_its_own_fact(data):
    for building, q in _of_kind(data, "chain"):
        nodes = {n.key: n for n in building.spec.nodes}
        first, second = q.facts
        target, anchor, far = nodes[q.target], nodes[first.object], nodes[second.object]
        assert first.subject == q.target and second.subject == anchor.key and not first.negated
        assert _rule_holds(first.relations, target, anchor) and _rule_holds(second.relations, anchor, far)
        same = _objects(building, anchor.text)
        picked = {a.key for a in same if _holds_with_any(building, second.relations, a, far.text)}
        assert picked == {anchor.key}, q.text  # only this anchor stands in its own relation
        distractors = [d for d in _objects(building, q.label) if d.key != q.target]
        # the star alone is ambiguous; the anchor's own fact is what rules the distractors out
        assert any(_holds_with_any(building, first.relations, d, anchor.text) for d in distractors), q.text
        assert not any(_holds_with_any(building, first.relations, d, anchor.text, picked) for d in distractors)
        e1, e2 = q.graph.edges
        assert e1.subject == q.graph.target and e2.subject == e1.object and e2.object.name in q.text.lower()
        assert [b.depth for b in q.graph.tree()] == [1, 2]


@needs_data
def test_negation_is_false_of_the_target_and_true_of_the_distractors(data):
    for building, q in _of_kind(data, "negation"):
        nodes = {n.key: n for n in building.spec.nodes}
        *positive, negated = q.facts
        target = nodes[q.target]
        assert negated.negated and negated.relations in (("on",), ("in",), ("under",), ("near",), SUPPORTS)
        label = nodes[negated.object].text
        for a in _objects(building, label):  # clearly false for every object of the anchor's name
            if negated.relations == SUPPORTS:
                assert margin("on", a.box[None], target.box[None])[0] < -NEGATION_CLEARANCE
            else:
                assert min(margin(r, target.box[None], a.box[None])[0] for r in negated.relations) < -0.2
        for f in positive:
            assert not f.negated and _rule_holds(f.relations, target, nodes[f.object])
        for d in _objects(building, q.label):
            if d.key == q.target or not all(
                _holds_with_any(building, f.relations, d, nodes[f.object].text) for f in positive
            ):
                continue
            assert _holds_with_any(building, negated.relations, d, label), f"{q.text!r}: {d.key} is not ruled out"
        edge = q.graph.edges[-1]
        assert edge.negated and sum(e.negated for e in q.graph.edges) == 1
        assert any(w in q.text.lower().split() for w in ("not", "no", "without", "isn't", "aren't", "doesn't", "don't"))
        if negated.relations == SUPPORTS:
            assert edge.object == q.graph.target and edge.phrase == "on"
        else:
            assert edge.subject == q.graph.target and edge.phrase.lower() in q.text.lower()


@needs_data
def test_size_target_clearly_wins_against_every_distractor(data):
    for building, q in _of_kind(data, "size"):
        (fact,) = q.facts
        extent = lambda n: n.box[3:] - n.box[:3]  # noqa: E731
        target = next(n for n in building.spec.nodes if n.key == q.target)
        others = [d for d in _objects(building, q.label) if d.key != q.target and d.text not in NON_REFERABLE]
        assert others and len(others) == q.distractors
        for d in others:
            if fact.relations == ("largest",):
                assert np.prod(extent(target)) >= 1.5 * np.prod(extent(d))
            elif fact.relations == ("smallest",):
                assert 1.5 * np.prod(extent(target)) <= np.prod(extent(d))
            else:
                assert extent(target)[2] >= max(1.25 * extent(d)[2], extent(d)[2] + 0.15)
        words = {word: form for form, word in SIZE_WORDS[fact.relations[0]]}
        node = q.graph.target
        if node.attributes:  # "the large chair"
            (word,) = node.attributes
            assert words[word] == "attribute" and not q.graph.edges
        else:  # "the largest chair"
            (edge,) = q.graph.edges
            word = edge.phrase
            assert words[word] == "superlative" and edge.type == "superlative" and edge.object is None
        assert f"{word} {node.name}" in q.text.lower()


@needs_data
def test_added_renderings_name_every_node_of_their_graph(data):
    queries = [q for _, qs in data for q in qs if q.kind in ADDED_KINDS]
    assert len({q.text for q in queries}) > 0.9 * len(queries)
    for q in queries:
        for graph, text in ((q.graph, q.text), (q.study_graph, q.study_text)):
            low = text.lower()
            for e in graph.edges:
                for n in (e.subject, *e.objects):
                    assert n.name.lower() in low, (n.name, text)
            attribute = bool(graph.target.attributes)  # a size said as an attribute has no edge
            assert len(graph.edges) == len(q.facts) - attribute
    assert sum(q.study_graph.target.name != q.graph.target.name for q in queries) > 0  # synonyms in the study
