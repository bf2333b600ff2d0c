"""The query graph G_q: a target node and the relations the query states around it."""

from __future__ import annotations

import logging
from dataclasses import dataclass

from ovsg.graph.types import node_type, relation_type

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class QueryNode:
    """An entity named in a query; two mentions are the same node when name and type agree."""

    name: str
    type: str = "object"

    def __post_init__(self) -> None:
        object.__setattr__(self, "name", " ".join(self.name.split()))
        object.__setattr__(self, "type", node_type(self.type).name)
        if not self.name:
            raise ValueError("a query node needs a non-empty name")

    @property
    def key(self) -> tuple[str, str]:
        return (self.name.lower(), self.type)


@dataclass(frozen=True)
class QueryEdge:
    """``subject --phrase [type]--> object``: "cup -- right to -- espresso machine" says the cup is right of it.

    Two shapes go beyond a binary relation: a ternary relation ("between the lamp and the mug")
    names a second object in ``object2``; a superlative about the subject alone ("largest")
    has no object.
    """

    subject: QueryNode
    phrase: str
    object: QueryNode | None
    type: str = "spatial"
    object2: QueryNode | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "phrase", " ".join(self.phrase.split()))
        object.__setattr__(self, "type", relation_type(self.type).name)
        if not self.phrase:
            raise ValueError("a query relation needs a non-empty phrase")
        if self.object is None:
            if self.type != "superlative":
                raise ValueError(f"relation '{self.phrase}' needs an object; only a superlative may stand alone")
            if self.object2 is not None:
                raise ValueError("a second object needs a first one")
            return
        # the two anchors may share a name: "between two bottles" is two bottles of the scene
        if self.subject.key in {n.key for n in self.objects}:
            raise ValueError(f"relation '{self.phrase}' links {self.subject.name!r} to itself")
        if self.object2 is not None and self.type != "spatial":
            raise ValueError(f"only spatial relations take two objects, not {self.type} '{self.phrase}'")

    @property
    def objects(self) -> tuple[QueryNode, ...]:
        return tuple(n for n in (self.object, self.object2) if n is not None)


@dataclass(frozen=True)
class Neighbour:
    """A query relation of the target, seen from the target's side.

    ``nodes`` are the other entities of the relation: one for a binary relation, two for
    "between", none for a superlative about the target alone.
    """

    nodes: tuple[QueryNode, ...]
    edge: QueryEdge
    #: True when the target is the edge's subject ("target -- left of -- X").
    target_is_subject: bool

    @property
    def node(self) -> QueryNode:
        """The single other entity of a binary relation."""
        if len(self.nodes) != 1:
            raise ValueError(f"relation '{self.edge.phrase}' has {len(self.nodes)} other entities, not one")
        return self.nodes[0]


@dataclass(frozen=True)
class QueryGraph:
    target: QueryNode
    edges: tuple[QueryEdge, ...] = ()

    def neighbours(self) -> list[Neighbour]:
        """The target's relations (the star that matching scores)."""
        out = []
        for edge in self.edges:
            if edge.subject.key == self.target.key:
                out.append(Neighbour(edge.objects, edge, True))
            elif edge.object is not None and edge.object.key == self.target.key and edge.object2 is None:
                out.append(Neighbour((edge.subject,), edge, False))
        return out

    def star(self) -> QueryGraph:
        """The star around the target: edges that do not touch it are dropped (and logged)."""
        touching = {id(n.edge) for n in self.neighbours()}
        kept = tuple(e for e in self.edges if id(e) in touching)
        for edge in self.edges:
            if id(edge) not in touching:
                log.warning(
                    "query edge '%s -- %s -- %s' does not touch the target %r; matching uses its star",
                    edge.subject.name,
                    edge.phrase,
                    " & ".join(n.name for n in edge.objects),
                    self.target.name,
                )
        return QueryGraph(self.target, kept)
