"""End to end on the bundled demo scene: four identical cups that only context tells apart."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder, GroundingError

# (query, id of the cup it names)
CONTEXT_QUERIES = [
    ("target @ cup; zoro {agent} -- likes [abstract] -- cup", 3),
    ("target @ cup; zoro {agent} -- dislikes [abstract] -- cup", 4),
    ("target @ cup; nami {agent} -- likes [abstract] -- cup", 8),
    ("target @ mug; luffy {user} -- owns [abstract] -- mug", 6),
    ("target @ cup; cup -- in -- living room {region}", 8),
    ("target @ cup; cup -- on -- shelf", 6),
    ("target @ cup; cup -- on top of -- coffee table", 8),
    ("target @ cup; cup -- right of -- espresso machine", 3),
    ("target @ cup; cup -- to the left of -- espresso machine", 4),
    ("target @ cup; coffee kettle -- behind -- cup", 3),
    ("target @ cup; cup -- in -- kitchen {region}; zoro {agent} -- hates [abstract] -- cup", 4),
]


@pytest.mark.parametrize("query,expected", CONTEXT_QUERIES)
def test_likelihood_picks_the_cup_the_context_names(demo_graph, query, expected):
    results = Grounder(demo_graph, GroundingConfig(method="likelihood")).ground(query)
    assert results[0].node.id == expected
    assert results[0].score > results[1].score


def test_semantic_baseline_cannot_tell_the_cups_apart(demo_graph):
    results = Grounder(demo_graph, GroundingConfig(method="semantic", top_k=10)).ground(CONTEXT_QUERIES[0][0])
    cups = [r for r in results if r.node.text == "cup"]
    assert len(cups) == 4
    assert max(r.score for r in cups) - min(r.score for r in cups) < 1e-6


def test_direction_of_a_relation_matters(demo_graph):
    """'cup behind kettle' is not 'kettle behind cup': the cup in front of the kettle must not win."""
    grounder = Grounder(demo_graph)
    forward = grounder.ground("target @ cup; coffee kettle -- behind -- cup")[0]
    reverse = grounder.ground("target @ cup; cup -- behind -- coffee kettle")[0]
    assert forward.node.id == 3
    assert reverse.node.id != 3


@pytest.mark.parametrize("method", ["jaccard", "simpson"])
def test_set_similarities_use_context(demo_graph, method):
    results = Grounder(demo_graph, GroundingConfig(method=method)).ground(
        "target @ cup; cup -- in -- living room {region}"
    )
    assert results[0].node.id == 8


def test_results_carry_box_and_explanation(demo_graph):
    result = Grounder(demo_graph).ground("target @ cup; zoro {agent} -- likes [abstract] -- cup")[0]
    doc = result.to_dict()
    assert doc["box"] == {"min": [2.3, 2.05, 0.75], "max": [2.4, 2.15, 0.86]}
    edge = doc["explanation"]["edges"][0]
    assert edge["matched"]["id"] == "zoro"
    assert edge["relation"] == "likes"
    assert doc["score"] == pytest.approx(
        doc["explanation"]["target"]["node_likelihood"] * edge["node_likelihood"] * edge["edge_likelihood"], rel=1e-3
    )


def test_query_without_context_ties_identical_objects(demo_graph):
    results = Grounder(demo_graph, GroundingConfig(top_k=4)).ground("target @ cup")
    assert {r.node.id for r in results} == {3, 4, 6, 8}


def test_missing_target_type_is_a_clear_error(demo_graph):
    with pytest.raises(GroundingError, match="no region nodes.*'garage'"):
        Grounder(_without_regions(demo_graph)).ground("target @ garage {region}")


def test_unreadable_spatial_phrase_is_ignored_and_reported(demo_graph, caplog):
    """The rule scorer reads keywords only (the SRP reads any wording)."""
    rules = GroundingConfig(spatial_scorer="rules")
    with caplog.at_level("WARNING", logger="ovsg.grounding.engine"):
        results = Grounder(demo_graph, rules).ground("target @ cup; cup -- hovering -- sofa; cup -- on -- shelf")
    assert "ignoring the relation" in caplog.text and "'hovering'" in caplog.text
    assert results[0].node.id == 6  # the readable relation still decides
    assert "hovering" in results[0].explanation["ignored"][0]


def test_context_the_scene_lacks_gives_zero_scores(demo_graph):
    """No region in the scene can play 'kitchen': every candidate scores 0 rather than a made-up winner."""
    results = Grounder(_without_regions(demo_graph)).ground("target @ cup; cup -- in -- kitchen {region}")
    assert all(r.score == 0 for r in results)
    assert all(r.explanation["edges"][0]["matched"] is None for r in results)


def _without_regions(graph):
    from ovsg.graph.scene_graph import SceneGraph

    nodes = [n for n in graph.nodes if n.type != "region"]
    return SceneGraph(nodes, [], graph.encoders, name="no regions")


def test_unmatched_target_name_is_reported(demo_graph, caplog):
    with caplog.at_level("WARNING", logger="ovsg.grounding.engine"):
        Grounder(demo_graph).ground("target @ xyzzyqq")
    assert "matches 'xyzzyqq' well" in caplog.text and "guesses" in caplog.text


def test_superlatives_and_between_on_the_demo(demo_graph):
    grounder = Grounder(demo_graph)
    assert grounder.ground("target @ cup; cup -- closest to [superlative] -- sofa")[0].node.id == 8
    assert grounder.ground("target @ cup; cup -- highest [superlative]")[0].node.id == 6
    best = grounder.ground("target @ cup; cup -- between -- espresso machine & coffee kettle")[0]
    assert best.node.id == 3
    assert best.explanation["edges"][0]["matched2"]["id"] == 15


def test_comparative_relation_prefers_the_exactly_named_anchor(encoders):
    """'the lamp near the chair': an armchair touching one lamp must not outvote the chair near the other."""
    from ovsg.graph.scene_graph import Node, SceneGraph

    def box(x, y, w=0.4, h=0.8):
        return np.array([x, y, 0.0, x + w, y + w, h])

    nodes = [
        Node(1, "object", "lamp", box(0.0, 0.0)),
        Node(2, "object", "lamp", box(5.0, 0.0)),
        Node(3, "object", "chair", box(1.5, 0.0)),  # 1.1 m from lamp 1
        Node(4, "object", "armchair", box(5.45, 0.0)),  # touching lamp 2
    ]
    graph = SceneGraph(nodes, [], encoders, name="lamps")
    assert Grounder(graph).ground("target @ lamp; lamp -- near -- chair")[0].node.id == 1
    # without comparison (and names read on the absolute scale), the look-alike anchor wins
    absolute = GroundingConfig(relative_relations=False, ablate=("scene_names",))
    assert Grounder(graph, absolute).ground("target @ lamp; lamp -- near -- chair")[0].node.id == 2


class _EverythingHolds:
    """A spatial scorer that only says whether a phrase holds, and says it always does."""

    name = "everything-holds"
    pragmatic = False

    def check_phrase(self, phrase: str) -> None:
        pass

    def log_score(self, phrase: str, subject: np.ndarray, anchor: np.ndarray) -> np.ndarray:
        return np.zeros(len(subject))


def test_the_engine_adds_the_pragmatic_prior_to_a_scorer_without_it(demo_graph):
    """With truth tied everywhere, "near" still means the nearest cup (what the SRP relies on)."""
    from ovsg.spatial.rules import proximity

    grounder = Grounder(demo_graph, spatial_scorer=_EverythingHolds())  # type: ignore[arg-type]
    top = grounder.ground("target @ cup; cup -- near -- sofa")[0]
    boxes = demo_graph.boxes
    cups = [i for i, n in enumerate(demo_graph.nodes) if n.text == "cup"]
    sofa = next(i for i, n in enumerate(demo_graph.nodes) if n.text == "sofa")
    gaps = proximity(boxes[cups], np.repeat(boxes[[sofa]], len(cups), axis=0))
    assert top.node.id == demo_graph.nodes[cups[int(np.argmin(gaps))]].id


def test_other_names_the_kind_and_never_the_candidate_itself(demo_graph):
    results = Grounder(demo_graph, GroundingConfig(top_k=4)).ground("target @ cup; cup -- near -- other cup")
    for result in results:
        matched = result.explanation["edges"][0]["matched"]
        assert matched["label"] == "cup" and matched["id"] != result.node.id
