"""The JSON documents of ``ovsg ground --json`` and ``ovsg parse --json``: one builder each.

The command line, batch mode and the server all return these, so a client reads one shape
whichever way it asked.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ovsg.grounding.engine import GroundingResult
from ovsg.parsing import ParsedQuery
from ovsg.query.dsl import format_dsl
from ovsg.query.graph import QueryGraph


def ground_document(
    text: str, graph: QueryGraph, unread: Sequence[str], method: str, results: Sequence[GroundingResult]
) -> dict[str, Any]:
    """``{"query", "graph", "unread", "method", "results"}``; ``graph`` is the star that was grounded."""
    return {
        "query": text,
        "graph": format_dsl(graph),
        "unread": list(unread),
        "method": method,
        "results": [r.to_dict() for r in results],
    }


def parse_document(text: str, parser: str, parsed: ParsedQuery) -> dict[str, Any]:
    """``{"query", "parser", "graph", "unread"}``."""
    return {"query": text, "parser": parser, "graph": format_dsl(parsed.graph), "unread": list(parsed.unread)}
