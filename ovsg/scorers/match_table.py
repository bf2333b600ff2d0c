"""Everything the graph scorers need about one query in one scene, as flat arrays.

For each query neighbour k the table holds every (candidate, scene node) pair that
could play it, with the node distance and the edge distance of that pair; a graph
scorer reduces these to one score per candidate without touching the scene again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ovsg.query.graph import Neighbour

#: The least likelihood a negated relation gets (when it plainly holds): like the SRP's log floor.
NEGATION_FLOOR = 1e-3
#: How an edge's pairs were found and scored.
PairKind = Literal["pose", "between", "stated", "rank"]


@dataclass
class EdgePairs:
    """The pairs (or triples) that could play one query relation of the target.

    Shapes:
        owner: (P,) position of the candidate in ``MatchTable.candidates``;
        scene_node: (P,) scene node playing the relation's other entity (the candidate itself
            for a superlative about the target alone); scene_node2: (P,) the second anchor of
            "between", else -1; node_dist: (P,) summed over the entities; edge_dist: (P,);
        relation: (P,) row in the scene's relation table for stated relations, else -1.
    """

    neighbour: Neighbour
    kind: PairKind
    owner: np.ndarray
    scene_node: np.ndarray
    node_dist: np.ndarray
    edge_dist: np.ndarray
    relation: np.ndarray
    scene_node2: np.ndarray | None = None
    #: Query trees: for each other entity of the relation that has relations of its own ("the
    #: laptop" in "the mug left of Anna's laptop"), the table of those relations, whose candidates
    #: are the scene nodes that play the entity here. Their score is already folded into
    #: ``node_dist``; the tables are kept to explain the matched tree.
    contexts: tuple[MatchTable | None, ...] = ()


@dataclass
class MatchTable:
    """Shapes: candidates (C,) scene node indices; target_dist (C,); one ``EdgePairs`` per query neighbour."""

    candidates: np.ndarray
    target_dist: np.ndarray
    edges: list[EdgePairs]
    #: Query relations left out because the scorer cannot read them, with the reason.
    ignored: list[str] = field(default_factory=list)
    #: The settings the table was built with (spatial scorer, proposal limits; see
    #: ``ovsg.grounding.config.MATCH_TABLE_SETTINGS``), so a learned scorer can tell its inputs moved.
    settings: dict[str, Any] = field(default_factory=dict)

    def subgraph_sizes(self) -> np.ndarray:
        """|S_s| of each candidate's local subgraph: itself plus each distinct neighbour and its edge."""
        c = len(self.candidates)
        if not self.edges:
            return np.ones(c)
        owners = np.concatenate([e.owner for e in self.edges])
        nodes = np.concatenate([e.scene_node for e in self.edges])
        distinct = np.unique(np.stack([owners, nodes]), axis=1)[0] if len(owners) else owners
        return 1.0 + 2.0 * np.bincount(distinct, minlength=c)


def segment_argmax(owner: np.ndarray, values: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per owner, the largest value and its position; owners with no entry get (0, -1).

    Shapes:
        owner: (P,) in [0, n), values: (P,) -> best: (n,), position: (n,)
    """
    best = np.zeros(n)
    position = np.full(n, -1, dtype=np.int64)
    if len(owner):
        order = np.lexsort((-values, owner))
        first = np.ones(len(order), dtype=bool)
        first[1:] = owner[order][1:] != owner[order][:-1]
        winners = order[first]
        best[owner[winners]] = values[winners]
        position[owner[winners]] = winners
    return best, position


def negated_pairs(pairs: EdgePairs, n_candidates: int, sigma_v: float) -> EdgePairs:
    """ "No X <relation> the candidate": one pseudo-pair per candidate, from the same pair probabilities.

    A pair's probability of being an X that satisfies the relation is ``exp(-node_dist / sigma_v)
    * exp(-edge_dist)``; the negation holds with ``1 - max`` of it over the candidate's pairs (1
    when it has none: nothing named X is near). Every scorer then reads a negated relation like
    any other, with node distance 0 (nothing has to match) and edge distance ``-log(1 - max p)``;
    the pair kept for the explanation is the one that comes closest to breaking the negation.

    Shapes: returns owner (C,) = arange(C), the other arrays (C,).
    """
    p = np.exp(-pairs.node_dist / sigma_v - pairs.edge_dist)
    best, position = segment_argmax(pairs.owner, p, n_candidates)
    has = position >= 0
    pick = np.where(has, position, 0)

    def take(values: np.ndarray | None, missing: int) -> np.ndarray | None:
        if values is None:
            return None
        return np.where(has, values[pick], missing) if len(values) else np.full(n_candidates, missing)

    return EdgePairs(
        neighbour=pairs.neighbour,
        kind=pairs.kind,
        owner=np.arange(n_candidates),
        scene_node=take(pairs.scene_node, -1),
        node_dist=np.zeros(n_candidates),
        edge_dist=-np.log(np.maximum(1.0 - best, NEGATION_FLOOR)),
        relation=take(pairs.relation, -1),
        scene_node2=take(pairs.scene_node2, -1),
        contexts=pairs.contexts,
    )
