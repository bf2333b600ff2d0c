"""'Between two bottles': a ternary relation whose two anchors share a name (query graph and matcher)."""

from __future__ import annotations

import pytest

from ovsg.query.dsl import DSLError, format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryNode


def test_two_anchors_may_share_a_name() -> None:
    g = parse_dsl("target @ plant; plant -- between -- bottle & bottle")
    (neighbour,) = g.neighbours()
    assert neighbour.nodes == (QueryNode("bottle"), QueryNode("bottle"))
    assert parse_dsl(format_dsl(g)) == g


@pytest.mark.parametrize("anchors", ["plant & bottle", "bottle & plant", "Plant & plant"])
def test_subject_still_may_not_be_an_anchor(anchors: str) -> None:
    with pytest.raises(DSLError, match="links 'plant' to itself"):
        parse_dsl(f"target @ plant; plant -- between -- {anchors}")
    with pytest.raises(ValueError, match="to itself"):
        QueryEdge(QueryNode("cup"), "near", QueryNode("cup"))


def test_matcher_pairs_two_different_scene_nodes(demo_graph) -> None:
    from ovsg.grounding.engine import Grounder

    # the espresso machine stands between cups 3 and 4 on the kitchen table
    (best,) = Grounder(demo_graph).ground(
        "target @ espresso machine; espresso machine -- between -- cup & cup", top_k=1
    )
    (edge,) = best.explanation["edges"]
    assert {edge["matched"]["id"], edge["matched2"]["id"]} == {3, 4}
