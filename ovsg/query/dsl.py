"""The query DSL of METHOD.md, parsed and printed (a round trip gives the same graph).

    target @ cup {object}
    zoro {agent} -- like [abstract] -- cup {object}
    cup {object} -- right to [spatial] -- espresso machine {object}
    book {object} -- between [spatial] -- lamp {object} & mug {object}
    chair {object} -- closest to [superlative] -- door {object}
    chair {object} -- largest [superlative]

Lines may also be separated by ``;`` (handy on a command line); ``#`` starts a comment.
``{type}`` defaults to ``object`` and ``[type]`` to ``spatial``; ``{user}`` means an agent.
``A & B`` names the two anchors of a ternary relation; a superlative about the subject
alone ("the largest chair") has no object.
"""

from __future__ import annotations

import re

from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode

_NODE = r"\s*(?P<{0}>(?:(?!--)[^{{}}\[\]@;#&])+?)\s*(?:\{{\s*(?P<{0}_type>[^{{}}]+?)\s*\}})?\s*"
_TARGET_RE = re.compile(r"^\s*target\s*@" + _NODE.format("node") + "$", re.IGNORECASE)
_RELATION = r"--\s*(?P<phrase>(?:(?!--)[^\[\]{}&])+?)\s*(?:\[\s*(?P<rtype>[^\[\]]+?)\s*\])?\s*"
_EDGE_RE = re.compile(
    "^" + _NODE.format("subj") + _RELATION + "(?:--" + _NODE.format("obj") + "(?:&" + _NODE.format("obj2") + ")?)?$"
)
TARGET_FORM = "target @ NAME {TYPE}"
EDGE_FORM = "NAME {TYPE} -- PHRASE [TYPE] -- NAME {TYPE}"  # or "... -- A & B", or "NAME -- PHRASE [superlative]"


class DSLError(ValueError):
    """A query in the DSL that does not parse; the message gives the line and what was expected."""


def parse_dsl(text: str) -> QueryGraph:
    """Parse DSL text into a ``QueryGraph`` (not yet reduced to a star)."""
    target: QueryNode | None = None
    edges: list[QueryEdge] = []
    lines = [part for raw in text.splitlines() for part in raw.split("#", 1)[0].split(";")]
    for number, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line:
            continue
        try:
            if line.lower().startswith("target") and "@" in line:
                match = _TARGET_RE.match(line)
                if not match:
                    raise DSLError(f"expected '{TARGET_FORM}', got {line!r}")
                if target is not None:
                    raise DSLError("a query has one target line; this is the second")
                target = _node(match, "node")
                continue
            match = _EDGE_RE.match(line)
            if not match or (match["obj"] is None and (match["rtype"] or "").strip().lower() != "superlative"):
                raise DSLError(f"expected '{TARGET_FORM}' or '{EDGE_FORM}', got {line!r}")
            edges.append(
                QueryEdge(
                    _node(match, "subj"),
                    match["phrase"],
                    _node(match, "obj"),
                    match["rtype"] or "spatial",
                    _node(match, "obj2"),
                )
            )
        except ValueError as err:
            raise DSLError(f"line {number}: {err}") from None
    if target is None:
        raise DSLError(f"the query has no target line; start with '{TARGET_FORM}'")
    return QueryGraph(target, tuple(edges))


def format_edge(edge: QueryEdge) -> str:
    """One relation line, every type written out."""
    text = f"{_fmt_node(edge.subject)} -- {edge.phrase} [{edge.type}]"
    if edge.objects:
        text += " -- " + " & ".join(_fmt_node(n) for n in edge.objects)
    return text


def format_dsl(graph: QueryGraph) -> str:
    """The DSL text of a graph, one line per element."""
    return "\n".join([f"target @ {_fmt_node(graph.target)}", *(format_edge(e) for e in graph.edges)])


def _node(match: re.Match[str], group: str) -> QueryNode | None:
    if match[group] is None:
        return None
    return QueryNode(match[group], match[f"{group}_type"] or "object")


def _fmt_node(node: QueryNode) -> str:
    return f"{node.name} {{{node.type}}}"
