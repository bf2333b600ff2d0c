"""Abstract predicates by meaning: opposite polarities far apart, synonyms close, the rest left to GloVe."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.graph.polarity import (
    OPPOSITE_DISTANCE,
    SYNONYM_DISTANCE,
    UNRELATED_DISTANCE,
    adjust_predicate_distances,
    meaning_class,
)
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder


@pytest.mark.parametrize(
    "predicate,meaning",
    [
        ("likes", "fond"),
        ("is fond of", "fond"),
        ("really loves", "fond"),
        ("prefers", "fond"),
        ("hated", "averse"),
        ("can't stand", "averse"),
        ("owns", "own"),
        ("is neutral to", "indifferent"),
        ("repairs", None),
    ],
)
def test_meaning_class_reads_inflections_and_adverbs(predicate, meaning):
    assert meaning_class(predicate) == meaning


def test_distances_follow_meaning_where_the_table_knows_both():
    scene = ["dislikes", "loves", "owns", "repairs"]
    glove = np.array([0.25, 0.3, 0.2, 0.6])
    out = adjust_predicate_distances("likes", scene, glove)
    assert out[0] == OPPOSITE_DISTANCE
    assert out[1] == SYNONYM_DISTANCE
    assert out[2] == UNRELATED_DISTANCE
    assert out[3] == 0.6  # a predicate the table does not know keeps its word-vector distance
    np.testing.assert_array_equal(adjust_predicate_distances("repairs", scene, glove), glove)


def test_the_cup_zoro_likes_is_not_the_cup_he_dislikes(demo_graph):
    """Demo scene: Zoro likes cup 3 and dislikes cup 4; GloVe alone puts 4 a close second."""
    query = "target @ cup; zoro {agent} -- likes [abstract] -- cup"
    ranked = {r.node.id: r for r in Grounder(demo_graph, GroundingConfig(top_k=4)).ground(query)}
    assert next(iter(ranked)) == 3
    assert ranked[4].explanation["edges"][0]["edge_likelihood"] < 0.01 < ranked[3].score
    ablated = Grounder(demo_graph, GroundingConfig(top_k=4, ablate=("polarity",))).ground(query)
    assert ablated[1].node.id == 4 and ablated[1].explanation["edges"][0]["edge_likelihood"] > 0.5


@pytest.mark.parametrize("synonym", ["loves", "is fond of", "prefers"])
def test_synonyms_find_the_liked_cup(demo_graph, synonym):
    best = Grounder(demo_graph, GroundingConfig()).ground(
        f"target @ cup; zoro {{agent}} -- {synonym} [abstract] -- cup"
    )
    assert best[0].node.id == 3 and best[0].explanation["edges"][0]["edge_likelihood"] > 0.95
