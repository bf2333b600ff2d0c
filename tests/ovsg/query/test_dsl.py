"""The query DSL (METHOD.md): parsing, printing, the star around the target, and errors with line numbers."""

from __future__ import annotations

import logging

import pytest

from ovsg.query.dsl import DSLError, format_dsl, parse_dsl
from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode

METHOD_EXAMPLE = """
target @ cup {object}
zoro {agent} -- like [abstract] -- cup {object}
cup {object} -- right to [spatial] -- espresso machine {object}
cup {object} -- left to [spatial] -- trash can {object}
coffee kettle {object} -- behind [spatial] -- cup {object}
"""

CUP = QueryNode("cup")
MACHINE = QueryNode("espresso machine")
KETTLE = QueryNode("coffee kettle")


def edge_tuples(graph: QueryGraph) -> list[tuple[str, str, str, str, str, str]]:
    return [(e.subject.name, e.subject.type, e.phrase, e.type, e.object.name, e.object.type) for e in graph.edges]


# --------------------------------------------------------------------------- parsing
def test_method_example() -> None:
    g = parse_dsl(METHOD_EXAMPLE)
    assert g.target == QueryNode("cup", "object")
    assert edge_tuples(g) == [
        ("zoro", "agent", "like", "abstract", "cup", "object"),
        ("cup", "object", "right to", "spatial", "espresso machine", "object"),
        ("cup", "object", "left to", "spatial", "trash can", "object"),
        ("coffee kettle", "object", "behind", "spatial", "cup", "object"),
    ]


def test_method_cracker_box_example_with_defaults() -> None:
    g = parse_dsl("target @ cracker box\ncracker box -- near -- table\ntable -- in [spatial] -- kitchen {region}")
    assert g.target == QueryNode("cracker box", "object")
    assert edge_tuples(g) == [
        ("cracker box", "object", "near", "spatial", "table", "object"),
        ("table", "object", "in", "spatial", "kitchen", "region"),
    ]


def test_method_mary_example() -> None:
    g = parse_dsl(
        "target @ coffee cup\nMary {agent} -- like [abstract] -- coffee cup\ncoffee cup -- in -- kitchen {region}"
    )
    assert edge_tuples(g) == [
        ("Mary", "agent", "like", "abstract", "coffee cup", "object"),
        ("coffee cup", "object", "in", "spatial", "kitchen", "region"),
    ]


@pytest.mark.parametrize("alias", ["user", "User", "person", "agent"])
def test_user_means_agent(alias: str) -> None:
    g = parse_dsl(f"target @ mug\nzoro {{{alias}}} -- like [abstract] -- mug")
    assert g.edges[0].subject == QueryNode("zoro", "agent")


def test_room_means_region() -> None:
    assert parse_dsl("target @ kitchen {room}").target == QueryNode("kitchen", "region")


def test_default_types_are_object_and_spatial() -> None:
    g = parse_dsl("target @ cup\ncup -- on -- table")
    assert g.target.type == "object"
    edge = g.edges[0]
    assert (edge.subject.type, edge.type, edge.object.type) == ("object", "spatial", "object")


def test_semicolon_separates_lines() -> None:
    one_line = "target @ cup {object}; zoro {agent} -- like [abstract] -- cup; cup -- near -- sink"
    multi = "target @ cup {object}\nzoro {agent} -- like [abstract] -- cup\ncup -- near -- sink"
    assert parse_dsl(one_line) == parse_dsl(multi)
    assert len(parse_dsl(one_line).edges) == 2


def test_comments_and_blank_lines_are_ignored() -> None:
    text = """
    # find Zoro's cup
    target @ cup   # the thing to find

    zoro {agent} -- like [abstract] -- cup  # stated by the user
    #cup -- near -- sink
    """
    g = parse_dsl(text)
    assert g.target == CUP
    assert edge_tuples(g) == [("zoro", "agent", "like", "abstract", "cup", "object")]


def test_semicolon_inside_comment_is_part_of_the_comment() -> None:
    assert parse_dsl("target @ cup  # the cup; not the mug") == QueryGraph(CUP)


def test_whitespace_and_case_are_normalised() -> None:
    messy = "  TARGET@  coffee    cup{ Object }\n\tcoffee   cup  {object}--  right   to [ Spatial ]--espresso  machine "
    g = parse_dsl(messy)
    assert g == parse_dsl("target @ coffee cup\ncoffee cup -- right to -- espresso machine")
    assert g.target.name == "coffee cup"
    assert g.edges[0].phrase == "right to"
    assert g.edges[0].object.name == "espresso machine"


def test_names_keep_case_but_nodes_match_case_insensitively() -> None:
    g = parse_dsl("target @ Cup\ncup -- on -- table")
    assert g.target.name == "Cup"
    assert g.target.key == g.edges[0].subject.key
    assert len(g.neighbours()) == 1


def test_phrase_may_contain_hyphens() -> None:
    g = parse_dsl("target @ cup\ncup -- on the left-hand side of -- plate")
    assert g.edges[0].phrase == "on the left-hand side of"


def test_target_only_query() -> None:
    g = parse_dsl("target @ sofa")
    assert g == QueryGraph(QueryNode("sofa"))
    assert g.neighbours() == [] and g.star() == g


# --------------------------------------------------------------------------- round trip
ROUND_TRIP = [
    METHOD_EXAMPLE,
    "target @ sofa",
    "target @ Zoro {agent}\nZoro {agent} -- sits on -- sofa",
    "target @ cracker box; cracker box -- near -- table; table -- in -- kitchen {region}",
    "target @ kitchen {region}\nmug -- in [spatial] -- kitchen {region}\nNami {user} -- owns [abstract] -- mug",
]


@pytest.mark.parametrize("text", ROUND_TRIP)
def test_round_trip(text: str) -> None:
    g = parse_dsl(text)
    printed = format_dsl(g)
    assert parse_dsl(printed) == g
    assert format_dsl(parse_dsl(printed)) == printed


def test_round_trip_of_built_graph() -> None:
    g = QueryGraph(
        QueryNode("red  mug"),
        (
            QueryEdge(QueryNode("Tom", "agent"), "owns", QueryNode("red mug"), "abstract"),
            QueryEdge(QueryNode("red mug"), "on top of", QueryNode("shelf")),
        ),
    )
    text = format_dsl(g)
    assert text.splitlines() == [
        "target @ red mug {object}",
        "Tom {agent} -- owns [abstract] -- red mug {object}",
        "red mug {object} -- on top of [spatial] -- shelf {object}",
    ]
    assert parse_dsl(text) == g


# --------------------------------------------------------------------------- the star around the target
def test_star_drops_edges_that_do_not_touch_the_target(caplog: pytest.LogCaptureFixture) -> None:
    g = parse_dsl("target @ cracker box\ncracker box -- near -- table\ntable -- in -- kitchen {region}")
    with caplog.at_level(logging.INFO, logger="ovsg.query.graph"):
        star = g.star()
    assert star.target == g.target
    assert star.edges == g.edges[:1]
    assert "does not touch the target" in caplog.text and "kitchen" in caplog.text
    assert star.star() == star


def test_star_keeps_edges_in_either_direction() -> None:
    g = parse_dsl(METHOD_EXAMPLE + "trash can -- near -- sink\n")
    assert len(g.edges) == 5
    assert g.star().edges == g.edges[:4]


def test_neighbours_direction() -> None:
    g = parse_dsl(METHOD_EXAMPLE)
    got = {(n.node.name, n.edge.phrase): n.target_is_subject for n in g.neighbours()}
    assert got == {
        ("zoro", "like"): False,  # "zoro -- like -- cup": the target is the object
        ("espresso machine", "right to"): True,  # "cup -- right to -- espresso machine": the cup is right of it
        ("trash can", "left to"): True,
        ("coffee kettle", "behind"): False,  # "coffee kettle -- behind -- cup": the kettle is behind the cup
    }


def test_neighbours_are_the_other_end_of_each_edge() -> None:
    g = parse_dsl(METHOD_EXAMPLE)
    names = [n.node.name for n in g.neighbours()]
    assert names == ["zoro", "espresso machine", "trash can", "coffee kettle"]
    assert all(n.node.key != g.target.key for n in g.neighbours())


def test_target_type_matters_for_neighbours() -> None:
    # "cup {agent}" is a different node from the object "cup": the edge does not touch the target.
    g = parse_dsl("target @ cup\ncup {agent} -- near -- table")
    assert g.neighbours() == []
    assert g.star().edges == ()


# --------------------------------------------------------------------------- errors
def test_no_target_line() -> None:
    with pytest.raises(DSLError, match=r"no target line.*target @ NAME"):
        parse_dsl("cup -- on -- table")


def test_empty_query_has_no_target() -> None:
    with pytest.raises(DSLError, match="no target line"):
        parse_dsl("  \n# only a comment\n")


def test_two_target_lines() -> None:
    with pytest.raises(DSLError, match=r"^line 2: .*one target line"):
        parse_dsl("target @ cup\ntarget @ mug")


def test_line_numbers_count_blank_and_comment_lines() -> None:
    with pytest.raises(DSLError, match=r"^line 4: .*one target line"):
        parse_dsl("target @ cup\n\n# comment\ntarget @ mug")


def test_malformed_edge() -> None:
    with pytest.raises(DSLError, match=r"^line 2: expected .*-- PHRASE.*got 'cup on table'"):
        parse_dsl("target @ cup\ncup on table")


def test_edge_with_one_separator() -> None:
    with pytest.raises(DSLError, match=r"^line 2: expected"):
        parse_dsl("target @ cup\ncup -- on table")


@pytest.mark.parametrize("line", ["target @", "target @ cup {object} {agent}", "target @ cup [spatial]"])
def test_malformed_target_line(line: str) -> None:
    with pytest.raises(DSLError, match=r"^line 1: expected 'target @ NAME \{TYPE\}', got"):
        parse_dsl(line)


def test_target_without_name() -> None:
    with pytest.raises(DSLError, match=r"^line 1: .*non-empty name"):
        parse_dsl("target @ {object}")


def test_unknown_node_type() -> None:
    with pytest.raises(DSLError, match=r"^line 2: .*unknown node type 'spaceship'.*agent, object, region"):
        parse_dsl("target @ cup\ncup -- in -- hangar {spaceship}")


def test_unknown_node_type_on_target_line() -> None:
    with pytest.raises(DSLError, match=r"^line 1: .*unknown node type 'gadget'"):
        parse_dsl("target @ cup {gadget}")


def test_unknown_relation_type() -> None:
    with pytest.raises(DSLError, match=r"^line 2: .*unknown relation type 'magic'.*abstract, spatial"):
        parse_dsl("target @ cup\ncup -- loves [magic] -- table")


@pytest.mark.parametrize("edge, name", [("cup -- near -- cup", "cup"), ("Cup -- near -- cup {object}", "Cup")])
def test_self_loop(edge: str, name: str) -> None:
    with pytest.raises(DSLError, match=rf"^line 2: relation 'near' links '{name}' to itself"):
        parse_dsl(f"target @ cup\n{edge}")


@pytest.mark.parametrize("edge", ["cup -- -- table", "cup --   -- table", "cup -- [spatial] -- table"])
def test_empty_phrase(edge: str) -> None:
    with pytest.raises(DSLError, match=r"^line 2: .*non-empty phrase"):
        parse_dsl(f"target @ cup\n{edge}")


def test_semicolon_parts_are_numbered_as_lines() -> None:
    with pytest.raises(DSLError, match=r"^line 2: expected"):
        parse_dsl("target @ cup; cup near table")


def test_dsl_error_is_a_value_error() -> None:
    assert issubclass(DSLError, ValueError)


# --------------------------------------------------------------------------- graph objects directly
def test_query_node_validation() -> None:
    with pytest.raises(ValueError, match="non-empty name"):
        QueryNode("   ")
    assert QueryNode(" big   red mug ").name == "big red mug"
    assert QueryNode("Zoro", "User").type == "agent"


def test_query_edge_validation() -> None:
    with pytest.raises(ValueError, match="non-empty phrase"):
        QueryEdge(CUP, "  ", MACHINE)
    with pytest.raises(ValueError, match="to itself"):
        QueryEdge(CUP, "near", QueryNode("CUP"))
    assert QueryEdge(KETTLE, "behind", CUP, "Abstract").type == "abstract"
