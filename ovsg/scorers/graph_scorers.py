"""The paper's graph similarities (OVSG-L, -J, -S) and the context-free semantic baseline.

Each scorer maps a ``MatchTable`` to one score per candidate and, per query
neighbour, the pair that realised it (for the explanation).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ovsg.registry import Registry
from ovsg.scorers.match_table import EdgePairs, MatchTable, segment_argmax


@dataclass
class ScoredCandidates:
    """Shapes: scores (C,); best_pair: one (C,) array per query neighbour (position in its pairs, -1 none)."""

    scores: np.ndarray
    best_pair: list[np.ndarray]


@dataclass(frozen=True)
class ScorerParams:
    """What a graph scorer reads besides the table: the paper's temperatures and match thresholds."""

    #: Likelihood temperatures: L = exp(-dist / sigma).
    sigma_v: float = 1.0
    sigma_e: float = 2.0
    #: Match thresholds on distances for Jaccard / Szymkiewicz-Simpson.
    eps_v: float = 0.35
    eps_e: float = 0.5

    def __post_init__(self) -> None:
        for name in ("sigma_v", "sigma_e", "eps_v", "eps_e"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")


#: How a subtree's pairs are reduced: the best pair (max-product) or their capped sum (sum-product).
TreeReduction = Literal["max", "sum"]
GraphScorer = Callable[[MatchTable, ScorerParams], ScoredCandidates]
SCORERS: Registry[GraphScorer] = Registry("grounding method")
SCORERS.add_lazy("gnn", "ovsg.scorers.gnn_scorer")  # the learned scorer; torch loads only when it scores


def _pair_likelihood(edge: EdgePairs, cfg: ScorerParams) -> np.ndarray:
    """L(v_j) L(e_cj) of every pair of one query relation. Shapes: (P,)."""
    return np.exp(-edge.node_dist / cfg.sigma_v) * np.exp(-edge.edge_dist / cfg.sigma_e)


@SCORERS.register("likelihood")
def likelihood(table: MatchTable, cfg: ScorerParams) -> ScoredCandidates:
    """OVSG-L: L(target) * prod_k max_j L(v_k, v_j) L(e_k, e_cj)."""
    c = len(table.candidates)
    scores = np.exp(-table.target_dist / cfg.sigma_v)
    best_pair = []
    for edge in table.edges:
        best, position = segment_argmax(edge.owner, _pair_likelihood(edge, cfg), c)
        scores = scores * best
        best_pair.append(position)
    return ScoredCandidates(scores, best_pair)


def context_likelihood(table: MatchTable, cfg: ScorerParams, reduction: TreeReduction = "max") -> np.ndarray:
    """How well each candidate's own relations hold, with its name left out: the score of a subtree.

    An anchor with relations of its own ("Anna's laptop") is scored by them whatever the graph
    scorer, as OVSG-L would: ``prod_k max_j L(v_j) L(e_j)`` (max-product), or with ``"sum"``
    ``prod_k min(1, sum_j L(v_j) L(e_j))`` (sum-product, capped at 1 so that many weak pairs
    cannot beat one good one by more than certainty).

    Shapes: returns (C,) in [0, 1].
    """
    c = len(table.candidates)
    scores = np.ones(c)
    for edge in table.edges:
        pair = _pair_likelihood(edge, cfg)
        if reduction == "max":
            best, _ = segment_argmax(edge.owner, pair, c)
        else:
            best = np.minimum(np.bincount(edge.owner, weights=pair, minlength=c), 1.0)
        scores = scores * best
    return scores


def _matched_elements(table: MatchTable, cfg: ScorerParams) -> tuple[np.ndarray, list[np.ndarray]]:
    """|I|: query elements (nodes and edges) whose best distance is under eps, per candidate."""
    c = len(table.candidates)
    matched = (table.target_dist < cfg.eps_v).astype(np.float64)
    best_pair = []
    for edge in table.edges:
        node_ok = edge.node_dist < cfg.eps_v
        count = node_ok.astype(np.float64) + (node_ok & (edge.edge_dist < cfg.eps_e))
        best_count, _ = segment_argmax(edge.owner, count, c)
        # among pairs with the best count, the explanation names the closest one
        closeness = count - 1e-3 * np.minimum(edge.node_dist + edge.edge_dist, 10.0)
        _, position = segment_argmax(edge.owner, closeness, c)
        matched = matched + best_count
        best_pair.append(position)
    return matched, best_pair


def _query_size(table: MatchTable) -> float:
    return 1.0 + 2.0 * len(table.edges)


@SCORERS.register("jaccard")
def jaccard(table: MatchTable, cfg: ScorerParams) -> ScoredCandidates:
    """OVSG-J: |I| / (|S_q| + |S_s| - |I|)."""
    matched, best_pair = _matched_elements(table, cfg)
    return ScoredCandidates(matched / (_query_size(table) + table.subgraph_sizes() - matched), best_pair)


@SCORERS.register("simpson")
def simpson(table: MatchTable, cfg: ScorerParams) -> ScoredCandidates:
    """OVSG-S (Szymkiewicz-Simpson overlap): |I| / min(|S_q|, |S_s|)."""
    matched, best_pair = _matched_elements(table, cfg)
    return ScoredCandidates(matched / np.minimum(_query_size(table), table.subgraph_sizes()), best_pair)


@SCORERS.register("semantic")
def semantic(table: MatchTable, cfg: ScorerParams) -> ScoredCandidates:
    """The context-free baseline (the paper's "OVIR-3D" row): the target's name match alone."""
    return ScoredCandidates(
        np.exp(-table.target_dist / cfg.sigma_v), [np.full(len(table.candidates), -1) for _ in table.edges]
    )
