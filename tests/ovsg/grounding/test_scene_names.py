"""Query names read against the scene's own labels: synonyms, plurals, and a softmax over the room's kinds."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.scene_graph import Node, SceneGraph
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.grounding.scene_names import GROUP_PENALTY, GROUPS, SceneNames, kind_key


def box(x: float, y: float = 0.0, size: tuple[float, float, float] = (0.4, 0.4, 0.6)) -> np.ndarray:
    return np.array([x, y, 0.0, x + size[0], y + size[1], size[2]])


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ("door", "doors"),
        ("Kitchen Cabinets", "kitchen cabinet"),
        ("arm chair", "armchair"),
        ("shelves", "shelf"),
        ("boxes", "box"),
        ("wardrobe closet", "wardrobe"),
    ],
)
def test_one_kind_one_key(a: str, b: str) -> None:
    assert kind_key(a) == kind_key(b)


@pytest.mark.parametrize(("a", "b"), [("chair", "armchair"), ("glass", "grass"), ("table", "end table")])
def test_different_kinds_keep_their_keys(a: str, b: str) -> None:
    assert kind_key(a) != kind_key(b)


@pytest.fixture(scope="module")
def bedroom(encoders) -> SceneGraph:
    """One backpack and one bed, a lamp just left of each; the lamp by the bed is the more clearly left one."""
    nodes = [
        Node(1, "object", "lamp", box(0.0)),  # 0.5 m left of the backpack
        Node(2, "object", "backpack", box(0.9)),
        Node(3, "object", "lamp", box(4.0)),  # 0.2 m left of the bed
        Node(4, "object", "bed", box(4.6, size=(2.0, 1.6, 0.5))),
        Node(5, "object", "doors", box(8.0, size=(1.0, 0.1, 2.0))),
    ]
    return SceneGraph(nodes, [], encoders, name="bedroom")


def test_a_rucksack_is_this_rooms_backpack(bedroom: SceneGraph) -> None:
    query = "target @ lamp; lamp -- left of -- rucksack"
    best, other = Grounder(bedroom).ground(query)[:2]
    assert best.node.id == 1 and best.explanation["edges"][0]["matched"]["label"] == "backpack"
    assert other.explanation["edges"][0]["matched"]["label"] == "bed"
    # read against the room, the backpack is by far the better rucksack; on the absolute scale they nearly tie
    assert _anchor_likelihood(best) > 1.5 * _anchor_likelihood(other)
    absolute = Grounder(bedroom, GroundingConfig(ablate=("scene_names",))).ground(query)
    assert _anchor_likelihood(absolute[0]) < 1.15 * _anchor_likelihood(absolute[1])


def _anchor_likelihood(result) -> float:
    return result.explanation["edges"][0]["node_likelihood"]


def test_a_label_of_the_names_kind_is_an_exact_match(bedroom: SceneGraph) -> None:
    best = Grounder(bedroom).ground("target @ door")[0]
    assert best.node.text == "doors" and best.explanation["target"]["node_distance"] < 0.01
    ablated = Grounder(bedroom, GroundingConfig(ablate=("scene_names",))).ground("target @ door")[0]
    assert ablated.explanation["target"]["node_distance"] > 0.01


def test_a_scene_that_has_the_name_itself_means_that_label(encoders) -> None:
    nodes = [Node(1, "object", "kitchen cabinet", box(0.0)), Node(2, "object", "kitchen cabinets", box(2.0))]
    graph = SceneGraph(nodes, [], encoders, name="kitchen")
    for name, exact in (("kitchen cabinets", 2), ("kitchen cabinet", 1)):
        results = Grounder(graph).ground(f"target @ {name}")
        likelihoods = [r.explanation["target"]["node_likelihood"] for r in results]
        assert results[0].node.id == exact and likelihoods[0] > 1.5 * likelihoods[1]  # not merged into one kind


def test_words_no_table_scores_do_not_make_a_name_less_its_kind(encoders) -> None:
    """'the clean standard toilet' is the toilet: its unscored words must not let the toilet paper near it."""
    nodes = [Node(1, "object", "toilet", box(0.0)), Node(2, "object", "toilet paper", box(1.0, size=(0.1, 0.1, 0.1)))]
    grounder = Grounder(SceneGraph(nodes, [], encoders, name="bathroom"))
    plain = grounder.ground("target @ toilet")[0]
    described = grounder.ground("target @ toilet (clean, standard)", top_k=2)
    assert described[0].node.id == 1
    assert described[0].explanation["target"]["node_distance"] <= plain.explanation["target"]["node_distance"]
    assert len(described) == 1  # the toilet paper is not even a candidate


def test_a_name_that_says_no_kind_is_found_by_what_is_said_of_it(encoders) -> None:
    """'the object above the sink' is whatever is above the sink: ScanNet's label "object" is no better a
    fit than any other, and the room's walls are no object in it."""
    nodes = [
        Node(1, "object", "object", box(4.0)),
        Node(2, "object", "sink", box(0.0, size=(0.6, 0.5, 0.8))),
        Node(3, "object", "paper towel dispenser", np.array([0.1, 0.1, 1.2, 0.4, 0.3, 1.5])),
        Node(4, "object", "wall", np.array([-0.5, 0.5, 0.0, 3.0, 0.6, 2.5])),
    ]
    grounder = Grounder(SceneGraph(nodes, [], encoders, name="bathroom"))
    found = grounder.ground("target @ object; object -- above -- sink")
    assert found[0].node.id == 3 and 4 not in {r.node.id for r in found}
    alone = grounder.ground("target @ thing")
    assert {r.node.id for r in alone} == {1, 2, 3}
    assert len({round(r.explanation["target"]["node_distance"], 6) for r in alone}) == 1
    ablated = Grounder(grounder.graph, GroundingConfig(ablate=("scene_names",))).ground("target @ object")[0]
    assert ablated.node.id == 1  # read as a label, "object" is that label


def test_a_label_answers_to_its_category_groups_name(encoders) -> None:
    """'the bin' is the trash can (a ScanNet "garbage bin"), not the toilet that MiniLM puts nearer to
    "bin" than "trash can"; with names read on the absolute scale it is the toilet."""
    nodes = [Node(1, "object", "toilet", box(0.0)), Node(2, "object", "trash can", box(4.0, size=(0.3, 0.3, 0.5)))]
    graph = SceneGraph(nodes, [], encoders, name="bathroom")
    assert Grounder(graph).ground("target @ bin")[0].node.id == 2
    assert Grounder(graph, GroundingConfig(ablate=("scene_names",))).ground("target @ bin")[0].node.id == 1


def test_a_group_name_is_farther_than_the_labels_own(encoders) -> None:
    """Office chairs are a "chair" too, but only GROUP_PENALTY past the group's name: nearer labels keep
    their own distance, and a group never reaches the exact match's candidates by itself."""
    nodes = [Node(1, "object", "office chair", box(0.0)), Node(2, "object", "trash can", box(2.0))]
    graph = SceneGraph(nodes, [], encoders, name="office")
    names, labels = SceneNames(graph), graph.labels("object")
    encoder = encoders.for_node_type("object")
    for name in ("chair", "office chair", "garbage bin"):
        query = encoder.encode_one(name)
        plain, read = 1.0 - labels.features @ query, names.label_distances("object", query)
        for text, own, got in zip(labels.texts, plain, read):
            group = 1.0 - encoder.encode_one(GROUPS[text]) @ query + GROUP_PENALTY
            assert got == pytest.approx(min(own, group), abs=1e-6)
    assert names.label_distances("object", encoder.encode_one("garbage bin"))[labels.texts.index("trash can")] == (
        pytest.approx(GROUP_PENALTY, abs=1e-6)
    )
