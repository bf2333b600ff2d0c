"""Query trees: an anchor is scored by its own name and its own relations, from the leaves up.

A room of our own: two laptops on two desks, a mug left of each laptop. Anna owns the
laptop on the east desk; a bin stands beside the west desk and a plant beside the east one.
"""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.dsl import parse_dsl
from ovsg.scenes.scene_file import parse_scene


def box(cx: float, cy: float, cz: float, sx: float, sy: float, sz: float) -> dict:
    return {"center": [cx, cy, cz], "size": [sx, sy, sz]}


@pytest.fixture(scope="module")
def office(encoders):
    doc = {
        "format": "ovsg-scene",
        "version": 1,
        "name": "office",
        "objects": [
            {"id": 1, "label": "desk", "box": box(1.0, 2.0, 0.375, 1.4, 0.7, 0.75)},
            {"id": 2, "label": "desk", "box": box(6.0, 2.0, 0.375, 1.4, 0.7, 0.75)},
            {"id": 3, "label": "laptop", "box": box(1.2, 2.0, 0.76, 0.35, 0.25, 0.02)},
            {"id": 4, "label": "laptop", "box": box(6.2, 2.0, 0.76, 0.35, 0.25, 0.02)},
            {"id": 5, "label": "mug", "box": box(0.7, 2.0, 0.8, 0.08, 0.08, 0.1)},  # left of laptop 3
            {"id": 6, "label": "mug", "box": box(5.7, 2.0, 0.8, 0.08, 0.08, 0.1)},  # left of laptop 4
            {"id": 7, "label": "trash bin", "box": box(2.1, 2.0, 0.2, 0.3, 0.3, 0.4)},  # beside desk 1
            {"id": 8, "label": "potted plant", "box": box(7.1, 2.0, 0.3, 0.3, 0.3, 0.6)},  # beside desk 2
        ],
        "agents": [{"id": "anna", "name": "Anna", "position": [6.0, 1.0, 0.0]}],
        "relations": [{"subject": "anna", "predicate": "owns", "object": 4, "type": "abstract"}],
    }
    return parse_scene(doc, source="office.json").build(encoders)


CHAINS = [
    # (query, the mug it names): the anchor's own relation decides which laptop / desk it is
    ("target @ mug; mug -- left of -- laptop; anna {agent} -- owns [abstract] -- laptop", 6),
    ("target @ mug; mug -- on -- desk; desk -- next to -- trash bin", 5),
    ("target @ mug; mug -- on -- desk; desk -- next to -- potted plant", 6),
    # two levels down: the mug left of the laptop on the desk beside the plant
    ("target @ mug; mug -- left of -- laptop; laptop -- on -- desk; desk -- next to -- potted plant", 6),
    ("target @ mug; mug -- left of -- laptop; laptop -- on -- desk; desk -- next to -- trash bin", 5),
]


@pytest.mark.parametrize("method", ["likelihood", "jaccard", "simpson"])
@pytest.mark.parametrize("query,mug", CHAINS)
def test_the_anchors_own_relations_pick_the_target(office, query, mug, method):
    grounder = Grounder(office, GroundingConfig(method=method, spatial_scorer="rules"))
    assert grounder.ground(query)[0].node.id == mug


@pytest.mark.parametrize("reduction", ["max", "sum"])
def test_both_reductions_ground_chains(office, reduction):
    grounder = Grounder(office, GroundingConfig(spatial_scorer="rules", tree_reduction=reduction))
    for query, mug in CHAINS:
        assert grounder.ground(query)[0].node.id == mug, query


def test_ablating_trees_drops_the_anchors_relations(office):
    """The star alone cannot tell the two mugs apart: they tie, and both rank above nothing."""
    grounder = Grounder(office, GroundingConfig(spatial_scorer="rules", ablate=("trees",)))
    results = grounder.ground(CHAINS[1][0], top_k=2)
    assert results[0].score == pytest.approx(results[1].score)
    assert len(grounder.match_table(parse_dsl(CHAINS[1][0])).edges) == 1


def test_the_explanation_holds_the_whole_matched_tree(office):
    grounder = Grounder(office, GroundingConfig(spatial_scorer="rules"))
    best = grounder.ground(CHAINS[3][0])[0]
    (laptop,) = best.explanation["edges"]
    assert laptop["matched"]["id"] == 4
    (desk,) = laptop["context"]
    assert desk["matched"]["id"] == 2 and desk["query"].startswith("laptop {object} -- on")
    (plant,) = desk["context"]
    assert plant["matched"]["id"] == 8 and 0 < plant["edge_likelihood"] <= 1
    # the anchor's node likelihood is its name match times its context
    assert laptop["node_likelihood"] < 1.0 and "context" not in plant


def test_subtree_score_is_folded_into_the_anchor_node_distance(office):
    grounder = Grounder(office, GroundingConfig(spatial_scorer="rules"))
    star = grounder.match_table(parse_dsl("target @ mug; mug -- on -- desk"))
    tree = grounder.match_table(parse_dsl(CHAINS[1][0]))
    (plain,), (rich,) = star.edges, tree.edges
    assert np.array_equal(plain.scene_node, rich.scene_node)
    assert np.all(rich.node_dist >= plain.node_dist - 1e-12)
    context = rich.contexts[0]
    assert context is not None and set(context.candidates) == set(rich.scene_node)
    # the desk beside the bin keeps its name match; the other desk pays for its failed relation
    beside_bin = np.array([office.nodes[int(n)].id == 1 for n in rich.scene_node])
    assert rich.node_dist[beside_bin].max() < rich.node_dist[~beside_bin].min()


def test_a_cycle_is_left_out_with_a_warning(office, caplog):
    query = "target @ mug; mug -- on -- desk; desk -- next to -- trash bin; trash bin -- near -- mug"
    with caplog.at_level("WARNING", logger="ovsg.query.graph"):
        results = Grounder(office, GroundingConfig(spatial_scorer="rules")).ground(query)
    assert results[0].node.id == 5
    assert "closes a cycle" in caplog.text


def test_an_anchors_relation_to_what_the_scene_lacks_is_left_out(office):
    grounder = Grounder(office, GroundingConfig(spatial_scorer="rules"))
    table = grounder.match_table(parse_dsl("target @ mug; mug -- on -- desk; desk -- next to -- giraffe"))
    star = grounder.match_table(parse_dsl("target @ mug; mug -- on -- desk"))
    assert table.ignored == [
        "desk {object} -- next to [spatial] -- giraffe {object}: nothing in the scene resembles 'giraffe'"
    ]
    np.testing.assert_allclose(table.edges[0].node_dist, star.edges[0].node_dist)
