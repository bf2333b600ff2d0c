"""The query graph G_q: a target node and the relations the query states around it.

Beyond the paper's star, a query graph can say what people add: attributes of a node
("the brown box"), negated relations ("the chair that doesn't have a bag on it"), an
ordinal rank of a superlative ("second from the left"), a viewpoint ("facing the bed,
...") and anchors with relations of their own (a tree rooted at the target, see
``QueryGraph.tree``). Each defaults to absent, so a graph without them is the paper's.
"""

from __future__ import annotations

import logging
import re
from collections import deque
from dataclasses import dataclass

from ovsg.graph.types import node_type, relation_type

log = logging.getLogger(__name__)

#: Characters an attribute cannot hold: the DSL uses them to delimit nodes and lists.
_ATTRIBUTE_FORBIDDEN = re.compile(r"[(){}\[\]@;#&,!]|--|->")


def normalise_attributes(attributes: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """Attributes as a sorted set of lower-case, single-spaced words, so that equality is by set."""
    out = set()
    for raw in attributes:
        word = " ".join(str(raw).lower().split())
        if not word:
            raise ValueError("an attribute must be a non-empty word (e.g. 'brown', 'light brown', 'large')")
        if _ATTRIBUTE_FORBIDDEN.search(word):
            raise ValueError(f"the attribute {word!r} holds a DSL delimiter; write words only")
        out.add(word)
    return tuple(sorted(out))


@dataclass(frozen=True)
class QueryNode:
    """An entity named in a query; two mentions are one node when name, type and attributes agree.

    ``attributes`` are words about the entity that are not its kind: colour ("brown"),
    size and shape ("large", "round"), material ("wooden"), state ("open"). They are kept
    apart from the name so that a scorer can read them; "the brown chair" and "the black
    chair" are two nodes.
    """

    name: str
    type: str = "object"
    attributes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "name", " ".join(self.name.split()))
        object.__setattr__(self, "type", node_type(self.type).name)
        object.__setattr__(self, "attributes", normalise_attributes(self.attributes))
        if not self.name:
            raise ValueError("a query node needs a non-empty name")

    @property
    def key(self) -> tuple[str, str, tuple[str, ...]]:
        return (self.name.lower(), self.type, self.attributes)

    @property
    def described(self) -> str:
        """Attributes and name as one phrase ("brown large box"): what a name encoder reads of the node.

        "other" is left out: "other door" names a door (one that is not the target, which the
        engine never pairs with itself).
        """
        words = self.name.split()
        return " ".join(
            (*self.attributes, *(words[1:] if words[0] in ("other", "another") and len(words) > 1 else words))
        )


@dataclass(frozen=True)
class QueryEdge:
    """``subject --phrase [type]--> object``: "cup -- right to -- espresso machine" says the cup is right of it.

    Two shapes go beyond a binary relation: a ternary relation ("between the lamp and the mug")
    names a second object in ``object2``; a superlative about the subject alone ("largest")
    has no object. ``negated`` says the relation does not hold ("no bag on the chair");
    ``rank`` is the ordinal of a superlative ("second leftmost" is rank 2; 1 is the best).
    """

    subject: QueryNode
    phrase: str
    object: QueryNode | None
    type: str = "spatial"
    object2: QueryNode | None = None
    negated: bool = False
    rank: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "phrase", " ".join(self.phrase.split()))
        object.__setattr__(self, "type", relation_type(self.type).name)
        if not self.phrase:
            raise ValueError("a query relation needs a non-empty phrase")
        if isinstance(self.rank, bool) or not isinstance(self.rank, int) or self.rank < 1:
            raise ValueError(f"relation '{self.phrase}': a rank is a whole number >= 1, got {self.rank!r}")
        if self.rank != 1 and self.type != "superlative":
            raise ValueError(f"only a superlative has an ordinal rank, not {self.type} '{self.phrase}'")
        if self.object is None:
            if self.type != "superlative":
                raise ValueError(f"relation '{self.phrase}' needs an object; only a superlative may stand alone")
            if self.object2 is not None:
                raise ValueError("a second object needs a first one")
            return
        # the two anchors may share a name: "between two bottles" is two bottles of the scene
        if self.subject.key in {n.key for n in self.objects}:
            raise ValueError(
                f"relation '{self.phrase}' links {self.subject.name!r} to itself "
                f"(a second entity of that kind is 'other {self.subject.name}')"
            )
        if self.object2 is not None and self.type != "spatial":
            raise ValueError(f"only spatial relations take two objects, not {self.type} '{self.phrase}'")

    @property
    def objects(self) -> tuple[QueryNode, ...]:
        return tuple(n for n in (self.object, self.object2) if n is not None)


@dataclass(frozen=True)
class Viewpoint:
    """Where the speaker stands and what they face ("if you stand by the door looking at the window").

    Either may be unnamed: "facing the bed" names only what is faced, "from the door" only
    where the viewer stands. Left, right, front and behind of the query are read in this frame.
    """

    position: QueryNode | None = None
    facing: QueryNode | None = None

    def __post_init__(self) -> None:
        if self.position is None and self.facing is None:
            raise ValueError("a viewpoint names where the viewer stands, what they face, or both")
        if self.position is not None and self.facing is not None and self.position.key == self.facing.key:
            raise ValueError(f"the viewer cannot stand at {self.position.name!r} and face it too")

    @property
    def nodes(self) -> tuple[QueryNode, ...]:
        return tuple(n for n in (self.position, self.facing) if n is not None)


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
class Branch:
    """One relation of the tree rooted at the target, seen from its end nearer the target.

    ``parent`` is that end (the target at depth 1), ``children`` the relation's other
    entities (none for a superlative about the parent alone), ``parent_is_subject`` whether
    the parent is the edge's subject.
    """

    parent: QueryNode
    children: tuple[QueryNode, ...]
    edge: QueryEdge
    parent_is_subject: bool
    depth: int


@dataclass(frozen=True)
class QueryGraph:
    target: QueryNode
    edges: tuple[QueryEdge, ...] = ()
    viewpoint: Viewpoint | None = None

    def nodes(self) -> tuple[QueryNode, ...]:
        """Every distinct node, in order of first mention (target, edges, viewpoint)."""
        seen: dict[tuple[str, str, tuple[str, ...]], QueryNode] = {self.target.key: self.target}
        for edge in self.edges:
            for node in (edge.subject, *edge.objects):
                seen.setdefault(node.key, node)
        for node in self.viewpoint.nodes if self.viewpoint else ():
            seen.setdefault(node.key, node)
        return tuple(seen.values())

    def neighbours(self) -> list[Neighbour]:
        """The target's relations (the star that matching scores)."""
        return [Neighbour(b.children, b.edge, b.parent_is_subject) for b in self._relations_of(self.target, self.edges)]

    def star(self) -> QueryGraph:
        """The star around the target: edges that do not touch it are dropped (and logged)."""
        touching = {id(n.edge) for n in self.neighbours()}
        kept = tuple(e for e in self.edges if id(e) in touching)
        for edge in self.edges:
            if id(edge) not in touching:
                log.warning(
                    "query edge '%s' does not touch the target %r; matching uses its star",
                    _describe(edge),
                    self.target.name,
                )
        return QueryGraph(self.target, kept, self.viewpoint)

    def tree(self) -> list[Branch]:
        """The relations as a tree rooted at the target, breadth first (parents before children).

        An edge hangs from the first of its ends that the walk reaches, under the same rule
        as ``neighbours``: from its subject, or from its object when it has one object (a
        "between" relation hangs only from its subject). Several relations between a parent
        and its child are all kept ("closest to the toilet and left of it"). An edge that
        would reach a node already placed under another parent closes a cycle, and one that
        no walk from the target reaches is not part of the target's description: both are
        left out and logged.
        """
        branches: list[Branch] = []
        parent_of: dict[tuple[str, str, tuple[str, ...]], tuple[str, str, tuple[str, ...]] | None] = {
            self.target.key: None
        }
        unused = list(self.edges)
        queue: deque[tuple[QueryNode, int]] = deque([(self.target, 1)])
        while queue:
            parent, depth = queue.popleft()
            for branch in self._relations_of(parent, unused, depth):
                unused.remove(branch.edge)
                if any(parent_of.get(child.key, parent.key) != parent.key for child in branch.children):
                    log.warning("query edge '%s' closes a cycle; the tree leaves it out", _describe(branch.edge))
                    continue
                branches.append(branch)
                for child in branch.children:
                    if child.key not in parent_of:
                        parent_of[child.key] = parent.key
                        queue.append((child, depth + 1))
        for edge in unused:
            log.warning(
                "query edge '%s' is not connected to the target %r; the tree leaves it out",
                _describe(edge),
                self.target.name,
            )
        return branches

    @staticmethod
    def _relations_of(node: QueryNode, edges: tuple[QueryEdge, ...] | list[QueryEdge], depth: int = 1) -> list[Branch]:
        out = []
        for edge in edges:
            if edge.subject.key == node.key:
                out.append(Branch(node, edge.objects, edge, True, depth))
            elif edge.object is not None and edge.object.key == node.key and edge.object2 is None:
                out.append(Branch(node, (edge.subject,), edge, False, depth))
        return out


def _describe(edge: QueryEdge) -> str:
    return f"{edge.subject.name} -- {'!' if edge.negated else ''}{edge.phrase} -- " + " & ".join(
        n.name for n in edge.objects
    )
