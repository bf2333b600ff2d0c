"""What ``Grounder.ground`` makes of a query given as text: English by default, DSL when it says so.

The same reading as ``ovsg ground``: a text with a ``target @`` line is DSL, anything else goes to
the offline parser with the scene's vocabulary (its agent, region and object names), so the
Python API and the command line answer one query alike.
"""

from __future__ import annotations

from ovsg.graph.scene_graph import SceneGraph
from ovsg.parsing import SceneVocabulary, parse_query
from ovsg.query.graph import QueryGraph


def read_query(query: QueryGraph | str, graph: SceneGraph, parser: str = "offline") -> QueryGraph:
    """``query`` as a query graph: a ``QueryGraph`` as it is, DSL text parsed, English parsed by ``parser``.

    Raises ``ValueError`` (``DSLError`` for DSL) with one line when the text cannot be read.
    """
    if not isinstance(query, str):
        return query
    return parse_query(query, parser, SceneVocabulary.from_graph(graph))
