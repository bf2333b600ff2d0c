"""Attribute words scored against the scene: colour in CIELAB, size and shape from the boxes."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.scene_graph import Node, SceneGraph
from ovsg.grounding.attributes import attribute_distances, colour_of, read_attributes, srgb_to_lab
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.spatial.superlatives import goodness, read_superlative

BROWN, WHITE, BLUE, GREY = (110, 80, 60), (200, 200, 195), (60, 70, 140), (100, 100, 100)


def box(x: float, y: float = 0.0, size: tuple[float, float, float] = (0.5, 0.5, 0.5)) -> np.ndarray:
    return np.array([x, y, 0.0, x + size[0], y + size[1], size[2]])


def test_cielab_of_white_black_and_a_primary() -> None:
    np.testing.assert_allclose(srgb_to_lab(np.array([255, 255, 255])), [100.0, 0.0, 0.0], atol=0.01)
    np.testing.assert_allclose(srgb_to_lab(np.array([0, 0, 0])), [0.0, 0.0, 0.0], atol=0.01)
    np.testing.assert_allclose(srgb_to_lab(np.array([255, 0, 0])), [53.24, 80.09, 67.20], atol=0.05)


def test_colour_words_shades_and_aliases() -> None:
    assert colour_of("light brown")[0] > colour_of("brown")[0] > colour_of("dark brown")[0]
    np.testing.assert_allclose(colour_of("gray"), colour_of("grey"))
    assert colour_of("dark")[0] < colour_of("light")[0]  # a shade alone shifts a neutral grey
    np.testing.assert_allclose(colour_of("reddish"), colour_of("red"))  # "-ish" colours are the colour
    assert colour_of("mauve") is not None and colour_of("charcoal")[0] < colour_of("ivory")[0]
    for word in ("wooden", "striped", "round", "light wooden", "very brown"):
        assert colour_of(word) is None


def test_reading_splits_colour_size_and_the_rest() -> None:
    reading = read_attributes(("blue", "large", "open", "white"))
    np.testing.assert_allclose(reading.colour, (colour_of("blue") + colour_of("white")) / 2)  # one mixed colour
    assert reading.sizes == (("size", 1),)
    assert reading.colour_words == ("blue", "white") and reading.kept == ("open",)
    assert not read_attributes(("wooden",)).scores_anything


def test_the_brownest_peer_gets_no_colour_term_and_a_colourless_one_none() -> None:
    colours = np.array([WHITE, BROWN, BLUE, (np.nan,) * 3], dtype=float)
    boxes = np.stack([box(i) for i in range(4)])
    d = attribute_distances(read_attributes(("brown",)), boxes, colours)
    assert d[1] == 0.0 and d[3] == 0.0 and d[0] > 0 and d[2] > 0
    d = attribute_distances(read_attributes(("white",)), boxes, colours)
    assert d.argmin() == 0


def test_a_size_word_outweighs_a_colour_word() -> None:
    """Boxes measure size better than mean point colours measure colour: "the big white chair" is the big
    greyish one, not the small white one (ScanNet's mean colours are dark and shaded)."""
    colours = np.array([WHITE, GREY], dtype=float)
    boxes = np.stack([box(0, size=(0.4, 0.4, 0.5)), box(2, size=(0.8, 0.8, 1.0))])
    d = attribute_distances(read_attributes(("big", "white")), boxes, colours)
    assert d[1] < d[0]


def test_size_words_rank_the_peers_by_their_measure() -> None:
    boxes = np.stack([box(0, size=(0.4, 0.4, 0.4)), box(1, size=(1.0, 0.6, 0.2)), box(2, size=(0.3, 0.3, 1.8))])
    colours = np.full((3, 3), np.nan)

    def best(word: str) -> int:
        return int(attribute_distances(read_attributes((word,)), boxes, colours).argmin())

    assert best("small") == 0 and best("tall") == 2 and best("short") == 1
    assert best("long") == 1 and best("skinny") == 2 and best("thick") == 1
    # "large" is how big it looks: the low table's top (0.6 m2) over the pole's side (0.54 m2), though the
    # pole has more volume
    assert best("large") == 1


def test_the_larger_of_two_is_the_one_that_looks_bigger() -> None:
    """Two coffee tables of ScanNet scene0160_00: the tall narrow one has more volume, the low wide one the
    larger top, and it is "the large coffee table" of its description."""
    boxes = np.stack([box(0, size=(0.65, 1.26, 0.48)), box(2, size=(0.95, 1.29, 0.24))])
    colours = np.full((2, 3), np.nan)
    assert int(attribute_distances(read_attributes(("large",)), boxes, colours).argmin()) == 1
    assert int(goodness(read_superlative("largest"), boxes).argmax()) == 1


def test_nothing_to_compare_gives_no_term() -> None:
    one = attribute_distances(read_attributes(("brown", "large")), box(0)[None], np.array([BROWN], dtype=float))
    assert one.tolist() == [0.0]
    same = attribute_distances(read_attributes(("large",)), np.stack([box(0), box(1)]), np.full((2, 3), np.nan))
    assert same.tolist() == [0.0, 0.0]  # equal boxes: none is larger


@pytest.fixture(scope="module")
def boxes_graph(encoders) -> SceneGraph:
    """Three boxes of one size in three colours, a chair by the white one and one by the brown one, a tall box."""
    nodes = [
        Node(1, "object", "box", box(0.0), color=np.array(WHITE, dtype=float)),
        Node(2, "object", "box", box(3.0), color=np.array(BROWN, dtype=float)),
        Node(3, "object", "box", box(6.0), color=np.array(BLUE, dtype=float)),
        Node(4, "object", "box", box(9.0, size=(0.5, 0.5, 1.6)), color=np.array(GREY, dtype=float)),
        Node(5, "object", "chair", box(0.0, 0.8), color=np.array(GREY, dtype=float)),
        Node(6, "object", "chair", box(3.0, 0.8), color=np.array(GREY, dtype=float)),
    ]
    return SceneGraph(nodes, [], encoders, name="boxes")


@pytest.mark.parametrize(("words", "expected"), [("brown", 2), ("white", 1), ("dark blue", 3), ("tall", 4)])
def test_the_target_is_the_box_its_words_describe(boxes_graph: SceneGraph, words: str, expected: int) -> None:
    assert Grounder(boxes_graph).ground(f"target @ box ({words})")[0].node.id == expected


def test_an_anchor_is_the_one_its_words_describe(boxes_graph: SceneGraph) -> None:
    for colour, chair in (("brown", 6), ("white", 5)):
        best = Grounder(boxes_graph).ground(f"target @ chair; chair -- next to -- box ({colour})")[0]
        assert best.node.id == chair
        assert best.explanation["edges"][0]["matched"]["id"] == chair - 4


def test_ablated_attributes_are_read_with_the_name(boxes_graph: SceneGraph) -> None:
    ablated = Grounder(boxes_graph, GroundingConfig(ablate=("attributes",)))
    scores = {r.node.id: r.score for r in ablated.ground("target @ box (brown)", top_k=4)}
    assert len(set(scores.values())) == 1  # the name alone cannot tell the boxes apart


def test_without_colours_a_colour_word_is_read_with_the_name_as_before(encoders) -> None:
    nodes = [Node(1, "object", "box", box(0.0)), Node(2, "object", "brown box", box(2.0))]
    graph = SceneGraph(nodes, [], encoders, name="colourless")
    on, off = Grounder(graph), Grounder(graph, GroundingConfig(ablate=("attributes",)))
    query = "target @ box (brown)"
    assert [(r.node.id, r.score) for r in on.ground(query)] == [(r.node.id, r.score) for r in off.ground(query)]
    assert on.ground(query)[0].node.id == 2
    assert on.ground("target @ box (striped)")[0].node.id == 1  # a word no table reads leaves the box a box
