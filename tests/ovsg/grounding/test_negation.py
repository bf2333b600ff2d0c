"""Negated relations ("the cup that is not right of the espresso machine") on the demo scene's four cups."""

from __future__ import annotations

import numpy as np
import pytest

from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.engine import Grounder
from ovsg.query.dsl import parse_dsl
from ovsg.scorers.match_table import NEGATION_FLOOR

PAIRS = [  # (the relation, the cup it names, its negation)
    ("cup -- right of -- espresso machine", 3, "cup -- !right of -- espresso machine"),
    ("zoro {agent} -- likes [abstract] -- cup", 3, "zoro {agent} -- !likes [abstract] -- cup"),
    ("cup -- on -- shelf", 6, "cup -- !on -- shelf"),
]


CASES = [(*pair, "likelihood") for pair in PAIRS] + [
    # the thresholded scorers on spatial relations only: GloVe puts "likes" within eps_e of the
    # other agents' "dislikes"/"loves", so every cup fails the negated stated relation alike
    (*pair, method)
    for pair in PAIRS
    if "abstract" not in pair[0]
    for method in ("jaccard", "simpson")
]


@pytest.mark.parametrize("relation,named,negation,method", CASES)
def test_negation_ranks_the_named_cup_out(demo_graph, relation, named, negation, method):
    grounder = Grounder(demo_graph, GroundingConfig(method=method, top_k=4))
    plain = grounder.ground(f"target @ cup; {relation}")
    negated = grounder.ground(f"target @ cup; {negation}")
    if method == "likelihood":
        assert plain[0].node.id == named
    assert negated[0].node.id != named
    assert negated[-1].node.id == named or negated[-1].score == negated[-2].score


def test_negation_is_one_minus_the_best_pair(demo_graph):
    grounder = Grounder(demo_graph, GroundingConfig())
    plain = grounder.match_table(parse_dsl("target @ cup; cup -- right of -- espresso machine"))
    negated = grounder.match_table(parse_dsl("target @ cup; cup -- !right of -- espresso machine"))
    pairs, neg = plain.edges[0], negated.edges[0]
    assert np.array_equal(neg.owner, np.arange(len(negated.candidates)))
    assert np.all(neg.node_dist == 0)
    for c in range(len(plain.candidates)):
        mine = pairs.owner == c
        p = np.exp(-pairs.node_dist[mine] - pairs.edge_dist[mine]).max(initial=0.0)
        assert np.exp(-neg.edge_dist[c]) == pytest.approx(max(1 - p, NEGATION_FLOOR))


def test_explanation_says_the_relation_is_negated(demo_graph):
    result = Grounder(demo_graph, GroundingConfig()).ground("target @ cup; cup -- !on -- shelf")[0]
    edge = result.explanation["edges"][0]
    assert edge["query"].startswith("cup {object} -- !on")
    assert 0 < edge["negated_likelihood"] <= 1


def test_ablating_negation_leaves_the_relation_out_and_says_so(demo_graph):
    grounder = Grounder(demo_graph, GroundingConfig(ablate=("negation",)))
    table = grounder.match_table(parse_dsl("target @ cup; cup -- !on -- shelf"))
    assert table.edges == []
    assert table.ignored == ["cup {object} -- !on [spatial] -- shelf {object}: negation is ablated"]
