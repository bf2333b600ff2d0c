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
    """``subject --phrase [type]--> object``: "cup -- right to -- espresso machine" says the cup is right of it."""

    subject: QueryNode
    phrase: str
    object: QueryNode
    type: str = "spatial"

    def __post_init__(self) -> None:
        object.__setattr__(self, "phrase", " ".join(self.phrase.split()))
        object.__setattr__(self, "type", relation_type(self.type).name)
        if not self.phrase:
            raise ValueError("a query relation needs a non-empty phrase")
        if self.subject.key == self.object.key:
            raise ValueError(f"relation '{self.phrase}' links {self.subject.name!r} to itself")


@dataclass(frozen=True)
class Neighbour:
    """A query node next to the target, seen from the target's side of its edge."""

    node: QueryNode
    edge: QueryEdge
    #: True when the target is the edge's subject ("target -- left of -- X").
    target_is_subject: bool


@dataclass(frozen=True)
class QueryGraph:
    target: QueryNode
    edges: tuple[QueryEdge, ...] = ()

    def neighbours(self) -> list[Neighbour]:
        """The target's direct neighbours (the star that matching scores)."""
        out = []
        for edge in self.edges:
            if edge.subject.key == self.target.key:
                out.append(Neighbour(edge.object, edge, True))
            elif edge.object.key == self.target.key:
                out.append(Neighbour(edge.subject, edge, False))
        return out

    def star(self) -> QueryGraph:
        """The star around the target: edges that do not touch it are dropped (and logged)."""
        kept = tuple(e for e in self.edges if self.target.key in (e.subject.key, e.object.key))
        for edge in self.edges:
            if edge not in kept:
                log.info(
                    "query edge '%s -- %s -- %s' does not touch the target %r; matching uses the target's star",
                    edge.subject.name,
                    edge.phrase,
                    edge.object.name,
                    self.target.name,
                )
        return QueryGraph(self.target, kept)
