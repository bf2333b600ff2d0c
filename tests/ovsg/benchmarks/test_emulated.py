"""The emulated ScanNet benchmark generator on a few small buildings of the shared ScanNet data.

Checks are made with the geometric rules directly (``ovsg.spatial.rules``), not with the
generator's own helpers, so a generator that states a relation the rules deny fails here.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from ovsg.benchmarks.emulated import PAPER_KINDS, EmulatedConfig, concept, generate, manifest
from ovsg.benchmarks.emulated.vocabulary import (
    FACT_RELATIONS,
    NON_REFERABLE,
    REGION_PHRASES,
    RENDER_PHRASES,
    SUPPORTS,
    SYNONYMS,
    WALKABLE,
    study_phrases,
)
from ovsg.graph.box import AGENT_SIZE, box_gap
from ovsg.scenes import default_data_root
from ovsg.spatial.keywords import base_relations_of
from ovsg.spatial.rules import DIRECTIONAL, lateral_margin, margin

DATA = default_data_root()
needs_data = pytest.mark.skipif(
    not (DATA / "scannet" / "objects.jsonl.gz").is_file(), reason=f"ScanNet ground truth not found under {DATA}"
)
#: The paper's kinds (the added ones are tested in ``test_emulated_kinds.py``).
CONFIG = EmulatedConfig(seed=3, buildings=3, queries_per_building=8, kinds=PAPER_KINDS)


@pytest.fixture(scope="module")
def scans():
    from ovsg.scenes import ScanNetScenes

    return ScanNetScenes(DATA)


@pytest.fixture(scope="module")
def data(scans):
    return generate(CONFIG, np.random.default_rng(CONFIG.seed), scans)


def _nodes(building):
    return {n.key: n for n in building.spec.nodes}


def test_config_is_validated():
    with pytest.raises(ValueError, match="split"):
        EmulatedConfig(split="test")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="relations_per_agent"):
        EmulatedConfig(relations_per_agent=(3, 2))
    with pytest.raises(ValueError, match="agents_per_building"):
        EmulatedConfig(agents_per_building=100)
    assert EmulatedConfig(scenes=["a", "b"]).scenes == ("a", "b")  # type: ignore[arg-type]


def test_rendering_phrases_mean_what_they_are_filed_under():
    for rels, phrases in RENDER_PHRASES.items():
        assert rels in FACT_RELATIONS
        for phrase in phrases:
            assert base_relations_of(phrase) == tuple(sorted(rels)), phrase
    assert all(base_relations_of(p) == ("in",) for p in REGION_PHRASES)
    wording, source = study_phrases()
    assert set(wording) == set(FACT_RELATIONS)
    standard = {p for ps in RENDER_PHRASES.values() for p in ps}
    assert not standard & {p for ps in wording.values() for p in ps}, "study wording must be new wording"
    assert source.startswith("srp_phrases_heldout_v1") or source == "fallback"


@needs_data
def test_same_seed_same_benchmark(scans, data):
    again = generate(CONFIG, np.random.default_rng(CONFIG.seed), scans)
    assert [q.to_dict() for _, qs in data for q in qs] == [q.to_dict() for _, qs in again for q in qs]
    for (a, _), (b, _) in zip(data, again):
        assert a.scans == b.scans
        assert [(n.key, n.text) for n in a.spec.nodes] == [(n.key, n.text) for n in b.spec.nodes]
        assert np.array_equal(np.stack([n.box for n in a.spec.nodes]), np.stack([n.box for n in b.spec.nodes]))
        assert a.spec.relations == b.spec.relations
    other = generate(
        EmulatedConfig(seed=4, buildings=3, queries_per_building=8, kinds=PAPER_KINDS), np.random.default_rng(4), scans
    )
    assert [q.text for _, qs in other for q in qs] != [q.text for _, qs in data for q in qs]


@needs_data
def test_buildings_have_unique_ids_and_disjoint_rooms(data):
    for building, _ in data:
        keys = [n.key for n in building.spec.nodes]
        assert len(keys) == len(set(keys))
        regions = [n for n in building.spec.nodes if n.type == "region"]
        assert len(regions) == CONFIG.rooms_per_building == len(building.scans)
        assert len({s.rsplit("_", 1)[0] for s in building.scans}) == len(building.scans)
        for i, a in enumerate(regions):
            assert a.key == f"r{i}/room" and a.text and a.text == a.text.lower()
            for b in regions[i + 1 :]:
                assert a.box[3] < b.box[0] or b.box[3] < a.box[0], "rooms overlap"
        for n in building.spec.nodes:
            if n.type == "object":
                room = _nodes(building)[n.key.split("/")[0] + "/room"]
                assert margin("in", n.box[None], room.box[None])[0] > 0 or n.text in NON_REFERABLE
    labels = Counter(n.text for b, _ in data for n in b.spec.nodes if n.type == "object")
    assert labels  # the same label in several rooms of one building:
    assert any(
        len({n.key.split("/")[0] for n in b.spec.nodes if n.type == "object" and n.text == label}) > 1
        for b, _ in data
        for label in labels
        if label not in NON_REFERABLE
    )


@needs_data
def test_agents_stand_on_free_floor(data):
    for building, _ in data:
        agents = [n for n in building.spec.nodes if n.type == "agent"]
        assert len(agents) == CONFIG.agents_per_building
        assert len({a.text for a in agents}) == len(agents)
        for agent in agents:
            assert np.allclose(agent.box[3:] - agent.box[:3], AGENT_SIZE)
            room = next(
                r
                for r in building.spec.nodes
                if r.type == "region" and np.all(agent.box[:2] >= r.box[:2]) and np.all(agent.box[3:5] <= r.box[3:5])
            )
            prefix = room.key.split("/")[0] + "/"
            objects = [n for n in building.spec.nodes if n.type == "object" and n.key.startswith(prefix)]
            assert agent.box[2] == pytest.approx(min(o.box[2] for o in objects))  # on the room's floor
            for o in objects:
                if o.text in WALKABLE or o.box[2] >= agent.box[5]:
                    continue
                overlap = min(
                    agent.box[3] - o.box[0], o.box[3] - agent.box[0], agent.box[4] - o.box[1], o.box[4] - agent.box[1]
                )
                assert overlap <= 0, f"{agent.text} stands inside {o.text} {o.key}"


@needs_data
def test_abstract_relations(data):
    verbs = {"likes", "dislikes", "loves", "hates", "is neutral to", "owns"}
    for building, _ in data:
        nodes = _nodes(building)
        per_agent = Counter(r.subject for r in building.spec.relations)
        lo, hi = CONFIG.relations_per_agent
        assert all(lo <= c <= hi for c in per_agent.values())
        for r in building.spec.relations:
            assert r.type == "abstract" and r.predicate in verbs
            assert nodes[r.subject].type == "agent" and nodes[r.object].type == "object"


@needs_data
def test_queries_target_ambiguous_objects_with_rule_true_facts(data):
    for building, queries in data:
        nodes = _nodes(building)
        assert queries, building.name
        stated = {(r.subject, r.predicate, r.object) for r in building.spec.relations}
        for q in queries:
            target = nodes[q.target]
            assert target.type == "object" and target.text == q.label and q.label not in NON_REFERABLE
            same = [n for n in building.spec.nodes if n.type == "object" and n.text == q.label and n is not target]
            assert len(same) == q.distractors >= 1
            for f in q.facts:
                if f.kind == "spatial":
                    subject, anchor = nodes[f.subject], nodes[f.object]
                    assert f.subject == q.target and concept(anchor.text) != concept(q.label)
                    assert float(box_gap(subject.box, anchor.box)) <= CONFIG.max_anchor_gap
                    if f.relations == SUPPORTS:
                        assert margin("on", anchor.box[None], subject.box[None])[0] > 0
                        continue
                    for rel in f.relations:
                        assert margin(rel, subject.box[None], anchor.box[None])[0] > 0, (q.text, rel)
                    if "in" in f.relations:  # the whole box inside
                        assert np.all(subject.box[:3] >= anchor.box[:3] - 0.05)
                        assert np.all(subject.box[3:] <= anchor.box[3:] + 0.05)
                    if len(f.relations) == 1 and f.relations[0] in DIRECTIONAL:
                        assert lateral_margin(f.relations[0], subject.box[None], anchor.box[None])[0] > 0
                elif f.kind == "region":
                    assert f.object == q.target.split("/")[0] + "/room"
                    assert margin("in", target.box[None], nodes[f.object].box[None])[0] > 0
                else:
                    assert (f.subject, f.relations[0], q.target) in stated
            kinds = {f.kind for f in q.facts}
            if q.kind == "object-only":
                assert kinds == {"spatial"} and 1 <= len(q.facts) <= CONFIG.max_spatial_facts
            else:
                assert "spatial" in kinds and kinds & {"region", "abstract"}
            assert len(q.graph.edges) == len(q.facts) == len(q.study_graph.edges)
            assert q.graph.target.name == q.label
        pairs = Counter(q.target for q in queries)
        assert set(pairs.values()) == {2}  # each target: one object-only and one whole query
    assert sum(q.unique for _, qs in data for q in qs) > 0.8 * sum(len(qs) for _, qs in data)


@needs_data
def test_unique_queries_rule_out_every_distractor(data):
    """Object-only queries marked unique: no same-label object satisfies all their spatial facts."""
    for building, queries in data:
        nodes = _nodes(building)
        for q in queries:
            if q.kind != "object-only" or not q.unique:
                continue
            for d in (n for n in building.spec.nodes if n.type == "object" and n.text == q.label and n.key != q.target):
                ok_all = True
                for f in q.facts:
                    anchors = [n for n in building.spec.nodes if n.type == "object" and n.text == nodes[f.object].text]
                    ok = False
                    for a in anchors:
                        if a.key == d.key or float(box_gap(d.box, a.box)) > CONFIG.max_anchor_gap:
                            continue
                        if f.relations == SUPPORTS:
                            ok = margin("on", a.box[None], d.box[None])[0] > 0
                        else:
                            ok = all(margin(r, d.box[None], a.box[None])[0] > 0 for r in f.relations)
                            if ok and len(f.relations) == 1 and f.relations[0] in DIRECTIONAL:
                                ok = lateral_margin(f.relations[0], d.box[None], a.box[None])[0] > 0
                            if ok and "in" in f.relations:
                                ok = bool(
                                    np.all(d.box[:3] >= a.box[:3] - 0.05) and np.all(d.box[3:] <= a.box[3:] + 0.05)
                                )
                        if ok:
                            break
                    ok_all &= ok
                assert not ok_all, f"{q.text!r}: distractor {d.key} satisfies every fact"


@needs_data
def test_renderings_are_varied_and_name_the_graph(data):
    queries = [q for _, qs in data for q in qs]
    texts = [q.text for q in queries]
    assert all(t.strip() for t in texts) and all(q.study_text.strip() for q in queries)
    assert len(set(texts)) == len(texts)
    openings = Counter(" ".join(t.split()[:2]).lower() for t in texts)
    assert len(openings) >= 5
    for q in queries:
        low = q.text.lower()
        assert q.label in low
        for e in q.graph.edges:
            assert e.phrase.lower() in low or e.type == "abstract" or e.subject.name in low
            for n in (e.subject, *e.objects):
                assert n.name.lower() in low, (n.name, q.text)


@needs_data
def test_vocabulary_study_changes_names_and_wording(data):
    wording, _ = study_phrases()
    allowed = {p for ps in wording.values() for p in ps}
    standard = {p for ps in RENDER_PHRASES.values() for p in ps}
    queries = [q for _, qs in data for q in qs]
    renamed = sum(q.study_graph.target.name != q.graph.target.name for q in queries)
    with_synonym = sum(q.label in SYNONYMS for q in queries)
    assert 0 < renamed <= with_synonym  # a synonym that would clash with another name of the query is not used
    assert renamed >= 0.8 * with_synonym
    for q in queries:
        assert q.study_text != q.text
        for e, f in zip(q.study_graph.edges, q.facts):
            if f.kind == "spatial" and f.relations != SUPPORTS:
                assert e.phrase in allowed and e.phrase not in standard
                assert e.phrase.lower() in q.study_text.lower()


@needs_data
def test_explicit_scene_list_and_manifest(scans, data):
    train = tuple(scans.split("train")[:12])
    config = EmulatedConfig(split="train", scenes=train, buildings=2, rooms_per_building=2, queries_per_building=3)
    built = generate(config, np.random.default_rng(0), scans)
    assert all(set(b.scans) <= set(train) for b, _ in built)
    m = manifest(CONFIG, data)
    assert m["generator"] == "ovsg.benchmarks.emulated" and m["seed"] == CONFIG.seed
    assert m["buildings"] == 3 and set(m["queries"]) == {"object-only", "whole"}
    with pytest.raises(ValueError, match="not in"):
        generate(EmulatedConfig(scenes=("scene9999_99",)), np.random.default_rng(0), scans)
