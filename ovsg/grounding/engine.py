"""Context-aware grounding: propose candidates by name, re-rank them by their context.

``Grounder.ground`` runs the two stages of METHOD.md. Stage 1 ranks the scene's
nodes of the target's type by feature distance to the target's name. Stage 2
gathers, for every query neighbour, the (candidate, scene node) pairs that could
play it, in one batch per neighbour (nearest matching anchors from a k-d tree for
spatial relations, stated relations for abstract ones), and hands the resulting
``MatchTable`` to the chosen graph scorer.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from ovsg.graph.scene_graph import Node, SceneGraph
from ovsg.graph.types import relation_type
from ovsg.grounding.config import GroundingConfig
from ovsg.grounding.match_table import EdgePairs, MatchTable
from ovsg.query.dsl import format_dsl, parse_dsl
from ovsg.query.graph import Neighbour, QueryGraph
from ovsg.scorers.graph_scorers import SCORERS, ScoredCandidates
from ovsg.spatial.frames import WORLD_LOOK, look_for_anchor, to_frame
from ovsg.spatial.scorer import SPATIAL_SCORERS, SpatialScorer

log = logging.getLogger(__name__)


class GroundingError(ValueError):
    """A query that cannot be grounded in this scene (e.g. no node of the target's type)."""


@dataclass(frozen=True)
class GroundingResult:
    node: Node
    score: float
    explanation: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.node.id,
            "type": self.node.type,
            "label": self.node.text,
            "score": self.score,
            "box": {"min": self.node.box[:3].round(4).tolist(), "max": self.node.box[3:].round(4).tolist()},
            "explanation": self.explanation,
        }


class Grounder:
    """Grounds query graphs in one scene graph with one configuration."""

    def __init__(
        self,
        graph: SceneGraph,
        config: GroundingConfig | None = None,
        spatial_scorer: SpatialScorer | None = None,
    ) -> None:
        self.graph = graph
        self.config = config or GroundingConfig()
        self.scorer = SCORERS.get(self.config.method)
        self.spatial = spatial_scorer or SPATIAL_SCORERS.get(self.config.spatial_scorer)()

    # ----------------------------------------------------------------- public
    def ground(self, query: QueryGraph | str, top_k: int | None = None) -> list[GroundingResult]:
        """Ranked scene nodes for a query (a ``QueryGraph`` or DSL text), best first."""
        graph = parse_dsl(query) if isinstance(query, str) else query
        star = graph.star()
        table = self.match_table(star)
        scored = self.scorer(table, self.config)
        order = np.lexsort((table.candidates, table.target_dist, -scored.scores))
        k = top_k or self.config.top_k
        return [self._result(star, table, scored, int(i)) for i in order[:k]]

    def match_table(self, query: QueryGraph) -> MatchTable:
        """Candidates of the query's target and the pairs of every query neighbour (see ``MatchTable``)."""
        candidates, target_dist = self._candidates(query)
        edges = [self._edge_pairs(n, candidates) for n in query.neighbours()]
        return MatchTable(candidates, target_dist, edges)

    # ----------------------------------------------------------------- stage 1
    def _name_distances(self, name: str, type_name: str) -> tuple[np.ndarray, np.ndarray]:
        """Scene nodes of a type and their distance 1 - dot to a query name. Shapes: (N_t,), (N_t,)."""
        nodes = self.graph.of_type(type_name)
        if len(nodes) == 0:
            return nodes, np.zeros(0)
        q = self.graph.encoders.for_node_type(type_name).encode_one(name)
        return nodes, 1.0 - self.graph.features(type_name) @ q

    def _candidates(self, query: QueryGraph) -> tuple[np.ndarray, np.ndarray]:
        nodes, dist = self._name_distances(query.target.name, query.target.type)
        if len(nodes) == 0:
            raise GroundingError(
                f"scene {self.graph.name!r} has no {query.target.type} nodes, so the target "
                f"{query.target.name!r} cannot be grounded (it has: {', '.join(self.graph.types)})"
            )
        keep = np.flatnonzero(dist <= dist.min() + self.config.candidate_margin)
        keep = keep[np.argsort(dist[keep], kind="stable")[: self.config.max_candidates]]
        return nodes[keep], dist[keep]

    # ----------------------------------------------------------------- stage 2
    def _edge_pairs(self, neighbour: Neighbour, candidates: np.ndarray) -> EdgePairs:
        pool, pool_dist = self._name_distances(neighbour.node.name, neighbour.node.type)
        node_dist_of = np.full(len(self.graph), np.inf)
        node_dist_of[pool] = pool_dist
        edge = neighbour.edge
        if relation_type(edge.type).encoder == "pose":
            self.spatial.check_phrase(edge.phrase)
            if len(pool):
                close = pool_dist <= pool_dist.min() + self.config.anchor_margin
                pool = pool[close]
            owner, other = self._nearest_pairs(candidates, pool)
            edge_dist = self._spatial_distance(neighbour, candidates[owner], other)
            relation = np.full(len(owner), -1, dtype=np.int64)
        else:
            owner, other, relation, edge_dist = self._stated_pairs(neighbour, candidates)
            keep = np.isfinite(node_dist_of[other])
            owner, other, relation, edge_dist = owner[keep], other[keep], relation[keep], edge_dist[keep]
        return EdgePairs(neighbour, owner, other, node_dist_of[other], edge_dist, relation)

    def _nearest_pairs(self, candidates: np.ndarray, pool: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each candidate with its nearest ``neighbour_k`` pool nodes (all when the pool is small).

        Shapes:
            candidates: (C,), pool: (Q,) -> owner: (P,) positions into candidates, other: (P,) node indices.
        """
        k = self.config.neighbour_k
        if len(pool) == 0:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty
        if len(pool) <= k + 1:
            owner = np.repeat(np.arange(len(candidates)), len(pool))
            other = np.tile(pool, len(candidates))
        else:
            centers = self.graph.centers
            _, pos = cKDTree(centers[pool]).query(centers[candidates], k=k + 1)  # +1: a candidate may be in the pool
            owner = np.repeat(np.arange(len(candidates)), k + 1)
            other = pool[pos.reshape(-1)]
        keep = other != candidates[owner]
        return owner[keep], other[keep]

    def _spatial_distance(self, neighbour: Neighbour, cand: np.ndarray, other: np.ndarray) -> np.ndarray:
        """1 - likelihood that the edge's phrase describes each pose pair, in the configured frame."""
        if len(cand) == 0:
            return np.zeros(0)
        subject, anchor = (cand, other) if neighbour.target_is_subject else (other, cand)
        if self.config.frame == "anchor":
            look = look_for_anchor(self.graph.facing[anchor])
        else:
            look = np.broadcast_to(WORLD_LOOK, (len(anchor), 2))
        origin = self.graph.centers[anchor, :2]
        boxes = self.graph.boxes
        p = self.spatial.score(
            neighbour.edge.phrase, to_frame(boxes[subject], look, origin), to_frame(boxes[anchor], look, origin)
        )
        return 1.0 - p

    def _stated_pairs(
        self, neighbour: Neighbour, candidates: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Pairs joined by a stated relation of the edge's type, in the edge's direction."""
        table = self.graph.relations.get(neighbour.edge.type)
        if table is None:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty, empty, np.zeros(0)
        position = np.full(len(self.graph), -1, dtype=np.int64)
        position[candidates] = np.arange(len(candidates))
        own_end, other_end = (
            (table.subject, table.object) if neighbour.target_is_subject else (table.object, table.subject)
        )
        rows = np.flatnonzero(position[own_end] >= 0)
        q = self.graph.encoders.for_relation_type(neighbour.edge.type).encode_one(neighbour.edge.phrase)
        edge_dist = 1.0 - table.features[rows] @ q
        return position[own_end[rows]], other_end[rows], rows, edge_dist

    # ----------------------------------------------------------------- output
    def _result(self, query: QueryGraph, table: MatchTable, scored: ScoredCandidates, i: int) -> GroundingResult:
        cfg = self.config
        node = self.graph.nodes[table.candidates[i]]
        target_dist = float(table.target_dist[i])
        explanation: dict[str, Any] = {
            "target": {
                "query": f"{query.target.name} {{{query.target.type}}}",
                "node_distance": round(target_dist, 4),
                "node_likelihood": round(float(np.exp(-target_dist / cfg.sigma_v)), 4),
            },
            "edges": [],
        }
        for edge, best in zip(table.edges, scored.best_pair):
            entry: dict[str, Any] = {
                "query": format_dsl(QueryGraph(query.target, (edge.neighbour.edge,))).split("\n")[1]
            }
            p = int(best[i])
            if p < 0:
                entry["matched"] = None
            else:
                other = self.graph.nodes[edge.scene_node[p]]
                nd, ed = float(edge.node_dist[p]), float(edge.edge_dist[p])
                rel = int(edge.relation[p])
                entry.update(
                    matched={"id": other.id, "type": other.type, "label": other.text},
                    relation="pose pair" if rel < 0 else self.graph.relations[edge.neighbour.edge.type].texts[rel],
                    node_distance=round(nd, 4),
                    edge_distance=round(ed, 4),
                    node_likelihood=round(float(np.exp(-nd / cfg.sigma_v)), 4),
                    edge_likelihood=round(float(np.exp(-ed / cfg.sigma_e)), 4),
                )
            explanation["edges"].append(entry)
        return GroundingResult(node=node, score=float(scored.scores[i]), explanation=explanation)
