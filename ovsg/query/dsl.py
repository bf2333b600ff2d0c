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

What people add beyond that (docs/query_language.md has the conventions):

    target @ chair {object} (brown, large)          # attributes of a node, after its name/type
    bag {object} -- !on [spatial] -- chair {object} (brown, large)    # negated: no bag is on it
    chair {object} (brown, large) -- second leftmost [superlative]    # ordinal rank 2
    view @ door {object} -> window {object}         # viewer stands at the door, faces the window

A mention without attributes of a name that is written with attributes elsewhere in the
query is that node ("chair -- near -- table" after "target @ chair (brown)").
"""

from __future__ import annotations

import re
from dataclasses import replace

from ovsg.query.graph import QueryEdge, QueryGraph, QueryNode, Viewpoint
from ovsg.quoting import excerpt

# NAME, then an optional {TYPE}, then optional (ATTRIBUTE, ...); a name holds no DSL delimiter.
_NODE = (
    r"\s*(?P<{0}>(?:(?!--{1})[^{{}}\[\]()@;#&])+?)\s*"
    r"(?:\{{\s*(?P<{0}_type>[^{{}}]+?)\s*\}}\s*)?"
    r"(?:\((?P<{0}_attrs>[^()]*)\)\s*)?"
)
_TARGET_RE = re.compile(r"^\s*target\s*@" + _NODE.format("node", "") + "$", re.IGNORECASE)
_VIEW_RE = re.compile(r"^\s*view\s*@(?P<pos>(?:(?!->).)*?)(?:->(?P<face>.*))?$", re.IGNORECASE)
_NODE_RE = re.compile("^" + _NODE.format("node", "|->") + "$")
_RELATION = r"--\s*(?P<phrase>(?:(?!--)[^\[\]{}&])+?)\s*(?:\[\s*(?P<rtype>[^\[\]]+?)\s*\])?\s*"
_EDGE_RE = re.compile(
    "^"
    + _NODE.format("subj", "")
    + _RELATION
    + "(?:--"
    + _NODE.format("obj", "")
    + "(?:&"
    + _NODE.format("obj2", "")
    + ")?)?$"
)
_ORDINALS = "first second third fourth fifth sixth seventh eighth ninth tenth".split()
_ORDINAL_RE = re.compile(
    r"^(?:(?P<word>" + "|".join(_ORDINALS) + r")|(?P<num>\d+)(?:st|nd|rd|th))(?:\s+(?P<rest>.*))?$"
)
TARGET_FORM = "target @ NAME {TYPE}"
EDGE_FORM = "NAME {TYPE} -- PHRASE [TYPE] -- NAME {TYPE}"  # or "... -- A & B", or "NAME -- PHRASE [superlative]"
VIEW_FORM = "view @ POSITION {TYPE} -> FACING {TYPE}', 'view @ POSITION' or 'view @ -> FACING"
NODE_FORM = "NAME {TYPE} (ATTRIBUTE, ...)"


class DSLError(ValueError):
    """A query in the DSL that does not parse; the message gives the line and what was expected."""


def parse_dsl(text: str) -> QueryGraph:
    """Parse DSL text into a ``QueryGraph`` (not yet reduced to a star)."""
    target: QueryNode | None = None
    viewpoint: Viewpoint | None = None
    edges: list[tuple[int, QueryEdge]] = []
    lines = [part for raw in text.splitlines() for part in raw.split("#", 1)[0].split(";")]
    for number, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line:
            continue
        try:
            if line.lower().startswith("target") and "@" in line:
                match = _TARGET_RE.match(line)
                if not match:
                    raise DSLError(f"expected '{TARGET_FORM}', got {excerpt(line)}{_attribute_hint(line)}")
                if target is not None:
                    raise DSLError("a query has one target line; this is the second")
                target = _node(match, "node")
                continue
            if re.match(r"view\s*@", line, re.IGNORECASE):
                match = _VIEW_RE.match(line)
                assert match is not None  # every line that starts "view @" matches
                if viewpoint is not None:
                    raise DSLError("a query has one view line; this is the second")
                viewpoint = Viewpoint(*(_view_node(match[side], line) for side in ("pos", "face")))
                continue
            match = _EDGE_RE.match(line)
            if not match or (match["obj"] is None and (match["rtype"] or "").strip().lower() != "superlative"):
                raise DSLError(f"expected '{TARGET_FORM}' or '{EDGE_FORM}', got {excerpt(line)}{_attribute_hint(line)}")
            rtype = match["rtype"] or "spatial"
            phrase, negated, rank = _phrase(match["phrase"], rtype)
            subject, obj, obj2 = (_node(match, g) for g in ("subj", "obj", "obj2"))
            edges.append((number, QueryEdge(subject, phrase, obj, rtype, obj2, negated, rank)))
        except ValueError as err:
            raise DSLError(f"line {number}: {err}") from None
    if target is None:
        raise DSLError(f"the query has no target line; start with '{TARGET_FORM}'")
    return _resolve_bare_mentions(target, edges, viewpoint)


def format_edge(edge: QueryEdge) -> str:
    """One relation line, every type written out."""
    ordinal = f"{_ordinal_word(edge.rank)} " if edge.rank != 1 else ""
    text = f"{_fmt_node(edge.subject)} -- {'!' if edge.negated else ''}{ordinal}{edge.phrase} [{edge.type}]"
    if edge.objects:
        text += " -- " + " & ".join(_fmt_node(n) for n in edge.objects)
    return text


def format_viewpoint(viewpoint: Viewpoint) -> str:
    """The viewpoint line: ``view @ POSITION -> FACING`` (either side may be absent)."""
    position, facing = viewpoint.position, viewpoint.facing
    return "view @" + (f" {_fmt_node(position)}" if position else "") + (f" -> {_fmt_node(facing)}" if facing else "")


def format_dsl(graph: QueryGraph) -> str:
    """The DSL text of a graph, one line per element."""
    lines = [f"target @ {_fmt_node(graph.target)}", *(format_edge(e) for e in graph.edges)]
    if graph.viewpoint is not None:
        lines.append(format_viewpoint(graph.viewpoint))
    return "\n".join(lines)


def _phrase(raw: str, rtype: str) -> tuple[str, bool, int]:
    """Split a written phrase into (phrase, negated, rank): "!second leftmost" -> ("leftmost", True, 2)."""
    phrase = raw.strip()
    negated = phrase.startswith("!")
    if negated:
        phrase = phrase[1:].strip()
        if phrase.startswith("!"):
            raise DSLError(f"{excerpt(raw.strip())}: a negated phrase has one '!', as in '!on'")
    if rtype.strip().lower() != "superlative":
        return phrase, negated, 1
    match = _ORDINAL_RE.match(phrase.lower())
    if match is None:
        return phrase, negated, 1
    if match["rest"] is None:
        raise DSLError(f"the ordinal {excerpt(phrase)} needs a superlative after it, as in '{phrase} leftmost'")
    rank = _ORDINALS.index(match["word"]) + 1 if match["word"] else int(match["num"])
    return phrase[len(phrase) - len(match["rest"]) :], negated, rank


def _ordinal_word(rank: int) -> str:
    if rank <= len(_ORDINALS):
        return _ORDINALS[rank - 1]
    suffix = "th" if 10 <= rank % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(rank % 10, "th")
    return f"{rank}{suffix}"


def _resolve_bare_mentions(
    target: QueryNode, numbered: list[tuple[int, QueryEdge]], viewpoint: Viewpoint | None
) -> QueryGraph:
    """Make a mention without attributes the node of that name that has them, when exactly one does."""
    graph = QueryGraph(target, tuple(e for _, e in numbered), viewpoint)
    with_attrs: dict[tuple[str, str], set[QueryNode]] = {}
    for node in graph.nodes():
        if node.attributes:
            with_attrs.setdefault((node.key[0], node.key[1]), set()).add(node)
    if not with_attrs:
        return graph

    def resolve(node: QueryNode | None) -> QueryNode | None:
        if node is None or node.attributes or (node.key[0], node.key[1]) not in with_attrs:
            return node
        options = with_attrs[(node.key[0], node.key[1])]
        if len(options) > 1:
            written = " or ".join(sorted(_fmt_node(n) for n in options))
            raise DSLError(f"{excerpt(node.name)} without attributes could be {written}; write its attributes")
        return next(iter(options))

    edges = []
    for number, edge in numbered:
        try:
            subject, obj, obj2 = resolve(edge.subject), resolve(edge.object), resolve(edge.object2)
            edges.append(replace(edge, subject=subject, object=obj, object2=obj2))
        except ValueError as err:  # ambiguous, or the resolved mention is the subject itself
            raise DSLError(f"line {number}: {err}") from None
    if viewpoint is not None:
        try:
            viewpoint = Viewpoint(resolve(viewpoint.position), resolve(viewpoint.facing))
        except ValueError as err:
            raise DSLError(f"view line: {err}") from None
    return QueryGraph(target, tuple(edges), viewpoint)


def _view_node(text: str | None, line: str) -> QueryNode | None:
    """One side of a view line: empty when the viewer's position (or facing) is not named."""
    if text is None or not text.strip():
        return None
    match = _NODE_RE.match(text)
    if match is None:
        raise DSLError(f"expected '{VIEW_FORM}', got {excerpt(line)}{_attribute_hint(line)}")
    return _node(match, "node")


def _attribute_hint(line: str) -> str:
    if "(" in line or ")" in line:
        return f"; a node's attributes follow its name and type: '{NODE_FORM}'"
    return ""


def _node(match: re.Match[str], group: str) -> QueryNode | None:
    if match[group] is None:
        return None
    attrs = match[f"{group}_attrs"]
    if attrs is not None and not attrs.strip():
        raise DSLError(f"{excerpt(match[group].strip())} has empty parentheses; list its attributes ('{NODE_FORM}')")
    return QueryNode(match[group], match[f"{group}_type"] or "object", tuple(attrs.split(",")) if attrs else ())


def _fmt_node(node: QueryNode) -> str:
    text = f"{node.name} {{{node.type}}}"
    return text + f" ({', '.join(node.attributes)})" if node.attributes else text
