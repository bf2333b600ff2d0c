"""The query-graph forms for what people add: attributes, negation, ordinals, viewpoints and trees."""

from __future__ import annotations

import logging

import pytest

from ovsg.query.dsl import DSLError, format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode, Viewpoint

CHAIR = QueryNode("chair", "object", ("brown", "large"))


# --------------------------------------------------------------------------- attributes
def test_attributes_are_a_normalised_set() -> None:
    assert QueryNode("chair", attributes=("Large", " brown ", "brown")).attributes == ("brown", "large")
    assert QueryNode("chair", attributes=("light  brown",)).attributes == ("light brown",)
    assert QueryNode("chair", attributes=("large", "brown")) == CHAIR
    assert QueryNode("chair").attributes == ()


def test_attributes_in_the_dsl() -> None:
    g = parse_dsl("target @ chair {object} (large, Brown)")
    assert g.target == CHAIR
    assert parse_dsl("target @ chair (brown, large)") == g  # the type may be left out


def test_attributes_are_part_of_the_node_identity() -> None:
    g = parse_dsl("target @ chair (brown); chair (brown) -- next to -- chair (black)")
    (edge,) = g.edges
    assert edge.subject == g.target and edge.object == QueryNode("chair", attributes=("black",))
    assert [n.node for n in g.neighbours()] == [edge.object]


def test_a_bare_mention_is_the_node_written_with_attributes() -> None:
    g = parse_dsl("target @ box (brown)\nbox -- on -- shelf\nbook -- near -- box")
    assert all(e.subject == g.target or e.object == g.target for e in g.edges)
    assert len(g.neighbours()) == 2
    assert g == parse_dsl(format_dsl(g))


def test_a_bare_mention_of_two_attributed_nodes_is_ambiguous() -> None:
    with pytest.raises(DSLError, match=r"^line 3: 'chair' without attributes could be chair \{object\} \(black\) or"):
        parse_dsl("target @ chair (brown)\nchair (brown) -- near -- chair (black)\nchair -- near -- door")


def test_a_resolved_self_loop_names_the_other_form() -> None:
    with pytest.raises(DSLError, match=r"^line 2: relation 'near' links 'chair' to itself.*'other chair'"):
        parse_dsl("target @ chair (brown)\nchair (brown) -- near -- chair")


@pytest.mark.parametrize(
    "text, message",
    [
        ("target @ chair ()", r"^line 1: 'chair' has empty parentheses"),
        ("target @ chair (brown, , large)", r"^line 1: an attribute must be a non-empty word"),
        ("target @ chair (brown) {object}", r"^line 1: expected 'target @ NAME \{TYPE\}'.*NAME \{TYPE\} \(ATTRIBUTE"),
        ("target @ cup\ncup -- on -- table (red) (old)", r"^line 2: expected .*NAME \{TYPE\} \(ATTRIBUTE"),
    ],
)
def test_malformed_attributes(text: str, message: str) -> None:
    with pytest.raises(DSLError, match=message):
        parse_dsl(text)


def test_attribute_with_a_delimiter_is_refused() -> None:
    with pytest.raises(ValueError, match="holds a DSL delimiter"):
        QueryNode("chair", attributes=("red, blue",))


# --------------------------------------------------------------------------- negation
def test_negated_edge() -> None:
    g = parse_dsl("target @ chair\nbag -- !on -- chair\nchair -- ! near [spatial] -- door")
    assert [(e.phrase, e.negated) for e in g.edges] == [("on", True), ("near", True)]
    assert format_dsl(g).splitlines()[1] == "bag {object} -- !on [spatial] -- chair {object}"
    assert parse_dsl("target @ chair; bag -- on -- chair").edges[0].negated is False


def test_negation_is_not_a_phrase_word() -> None:
    assert parse_dsl("target @ chair; chair -- not near -- door").edges[0] == QueryEdge(
        QueryNode("chair"), "not near", QueryNode("door")
    )


def test_double_negation_is_refused() -> None:
    with pytest.raises(DSLError, match=r"^line 1: '!!on': a negated phrase has one '!'"):
        parse_dsl("bag -- !!on -- chair; target @ chair")


def test_negated_phrase_still_needs_words() -> None:
    with pytest.raises(DSLError, match="non-empty phrase"):
        parse_dsl("target @ chair; bag -- ! -- chair")


# --------------------------------------------------------------------------- ordinals
@pytest.mark.parametrize(
    "written, phrase, rank",
    [
        ("second leftmost", "leftmost", 2),
        ("Third closest to", "closest to", 3),
        ("2nd highest", "highest", 2),
        ("11th rightmost", "rightmost", 11),
        ("first leftmost", "leftmost", 1),
        ("largest", "largest", 1),
    ],
)
def test_ordinal_rank_of_a_superlative(written: str, phrase: str, rank: int) -> None:
    anchor = " -- door" if "closest" in written else ""
    (edge,) = parse_dsl(f"target @ chair; chair -- {written} [superlative]{anchor}").edges
    assert (edge.phrase, edge.rank) == (phrase, rank)


def test_ordinal_round_trip_writes_the_word() -> None:
    for rank, word in [(2, "second"), (10, "tenth"), (11, "11th"), (12, "12th"), (22, "22nd"), (113, "113th")]:
        g = QueryGraph(QueryNode("shelf"), (QueryEdge(QueryNode("shelf"), "highest", None, "superlative", rank=rank),))
        assert format_dsl(g).splitlines()[1] == f"shelf {{object}} -- {word} highest [superlative]"
        assert parse_dsl(format_dsl(g)) == g


def test_an_ordinal_outside_a_superlative_is_a_phrase_word() -> None:
    (edge,) = parse_dsl("target @ book; book -- on second shelf of -- bookcase").edges
    assert (edge.phrase, edge.rank) == ("on second shelf of", 1)


def test_ordinal_errors() -> None:
    with pytest.raises(DSLError, match=r"^line 2: the ordinal 'second' needs a superlative after it"):
        parse_dsl("target @ chair\nchair -- second [superlative]")
    with pytest.raises(ValueError, match="only a superlative has an ordinal rank"):
        QueryEdge(QueryNode("chair"), "near", QueryNode("door"), rank=2)
    with pytest.raises(ValueError, match="whole number >= 1"):
        QueryEdge(QueryNode("chair"), "leftmost", None, "superlative", rank=0)


# --------------------------------------------------------------------------- viewpoint
@pytest.mark.parametrize(
    "line, position, facing",
    [
        ("view @ door {object} -> window {object}", QueryNode("door"), QueryNode("window")),
        ("VIEW@door->window", QueryNode("door"), QueryNode("window")),
        ("view @ door", QueryNode("door"), None),
        ("view @ -> bed (white)", None, QueryNode("bed", attributes=("white",))),
        ("view @ kitchen {room} -> fridge", QueryNode("kitchen", "region"), QueryNode("fridge")),
    ],
)
def test_viewpoint(line: str, position: QueryNode | None, facing: QueryNode | None) -> None:
    g = parse_dsl(f"target @ lamp\nlamp -- left of -- bed (white)\n{line}")
    assert g.viewpoint == Viewpoint(position, facing)
    assert parse_dsl(format_dsl(g)) == g
    assert g.star().viewpoint == g.viewpoint


def test_viewpoint_is_absent_by_default_and_not_a_relation() -> None:
    assert parse_dsl("target @ lamp").viewpoint is None
    g = parse_dsl("target @ lamp; view @ door -> bed")
    assert (
        g.neighbours() == []
        and g.tree() == []
        and g.nodes() == (QueryNode("lamp"), QueryNode("door"), QueryNode("bed"))
    )


def test_a_bare_viewpoint_mention_resolves_to_the_attributed_node() -> None:
    g = parse_dsl("target @ lamp; lamp -- left of -- bed (white); view @ -> bed")
    assert g.viewpoint == Viewpoint(None, QueryNode("bed", attributes=("white",)))


@pytest.mark.parametrize(
    "line, message",
    [
        ("view @", r"^line 2: a viewpoint names where the viewer stands, what they face, or both"),
        ("view @ ->", r"^line 2: a viewpoint names"),
        ("view @ door -> door", r"^line 2: the viewer cannot stand at 'door' and face it too"),
        ("view @ door -> bed -> window", r"^line 2: expected 'view @ POSITION \{TYPE\} -> FACING \{TYPE\}'"),
        ("view @ door [spatial]", r"^line 2: expected 'view @ POSITION"),
        ("view @ door {spaceship}", r"^line 2: .*unknown node type 'spaceship'"),
    ],
)
def test_malformed_viewpoint(line: str, message: str) -> None:
    with pytest.raises(DSLError, match=message):
        parse_dsl(f"target @ lamp\n{line}")


def test_one_view_line() -> None:
    with pytest.raises(DSLError, match=r"^line 3: a query has one view line"):
        parse_dsl("target @ lamp\nview @ door\nview @ -> bed")


# --------------------------------------------------------------------------- trees
TREE = """
target @ lamp
lamp -- on -- table
table -- between -- bed & armchair
anna {agent} -- own [abstract] -- table
armchair -- near -- window
lamp -- tallest [superlative]
"""


def test_tree_is_breadth_first_from_the_target() -> None:
    g = parse_dsl(TREE)
    got = [
        (b.parent.name, tuple(c.name for c in b.children), b.edge.phrase, b.parent_is_subject, b.depth)
        for b in g.tree()
    ]
    assert got == [
        ("lamp", ("table",), "on", True, 1),
        ("lamp", (), "tallest", True, 1),
        ("table", ("bed", "armchair"), "between", True, 2),
        ("table", ("anna",), "own", False, 2),
        ("armchair", ("window",), "near", True, 3),
    ]
    assert [b.edge for b in g.tree() if b.depth == 1] == [n.edge for n in g.neighbours()]


def test_tree_leaves_out_cycles_and_unconnected_edges(caplog: pytest.LogCaptureFixture) -> None:
    g = parse_dsl("target @ cup; cup -- on -- table; table -- near -- sink; sink -- near -- cup; lamp -- on -- desk")
    with caplog.at_level(logging.WARNING, logger="ovsg.query.graph"):
        branches = g.tree()
    assert [b.edge.phrase for b in branches] == ["on", "near"]
    assert {(b.parent.name, b.children[0].name) for b in branches} == {("cup", "table"), ("cup", "sink")}
    assert "'table -- near -- sink' closes a cycle" in caplog.text
    assert "'lamp -- on -- desk' is not connected to the target 'cup'" in caplog.text


def test_tree_keeps_several_relations_between_a_parent_and_its_child() -> None:
    # "the towel closest to the toilet, left of it": two relations to one anchor are not a cycle
    g = parse_dsl("target @ towel; towel -- closest to [superlative] -- toilet; towel -- left of -- toilet")
    assert [b.edge for b in g.tree()] == list(g.edges)


def test_an_anchor_of_between_does_not_hang_the_relation_from_itself() -> None:
    # "the lamp between the bed and the chair" describes the lamp, not the bed the query is about
    g = parse_dsl("target @ bed; lamp -- between -- bed & chair")
    assert g.tree() == [] and g.neighbours() == []


# --------------------------------------------------------------------------- all forms together
def test_every_form_round_trips() -> None:
    brown = QueryNode("chair", attributes=("brown",))
    g = QueryGraph(
        brown,
        (
            QueryEdge(QueryNode("bag"), "on", brown, negated=True),
            QueryEdge(brown, "leftmost", None, "superlative", rank=2),
            QueryEdge(brown, "next to", QueryNode("other chair", attributes=("black",))),
            QueryEdge(QueryNode("table", attributes=("round", "wooden")), "in", QueryNode("kitchen", "region")),
            QueryEdge(brown, "between", QueryNode("door"), object2=QueryNode("door"), negated=True),
            QueryEdge(QueryNode("nami", "agent"), "like", brown, "abstract", negated=True),
        ),
        Viewpoint(QueryNode("door"), QueryNode("window", attributes=("large",))),
    )
    text = format_dsl(g)
    assert parse_dsl(text) == g
    assert format_dsl(parse_dsl(text)) == text
    assert text.splitlines()[-1] == "view @ door {object} -> window {object} (large)"
