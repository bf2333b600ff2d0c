"""Features of a ``MatchTable`` for the learned graph scorer (numpy only; no torch here).

The ONE function that training (``train/gnn_data.py``) and inference (``ovsg.scorers.gnn_scorer``)
share. It reads only what the hand-built scorers read: the candidates' target distances and,
per query relation, every (candidate, scene node) pair's node distance, edge distance and kind,
plus what the query graph says (relation type, the other entity's node type, direction). Never a
ground-truth id. Cross-candidate features (a pair's gap to the best pair of any candidate) are
maxima over all candidates, so the features are equivariant under reordering candidates or pairs.

Three levels, flattened:
    pairs:  one row per (candidate, scene node) pair of a query relation;
    groups: one row per (candidate, query relation), the "relation node" of the candidate's star;
    candidates: one row per candidate, the star's centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ovsg.scorers.graph_scorers import ScorerParams
from ovsg.scorers.match_table import MatchTable

PAIR_KINDS = ("pose", "between", "stated", "rank")
RELATION_TYPES = ("spatial", "abstract", "superlative")
NODE_TYPES = ("object", "agent", "region")
#: Clip for log-likelihoods (nats) so that one absurd pair cannot dominate a feature.
LOG_CLIP = 30.0
#: sigma_v, sigma_e of OVSG-L (METHOD.md); the prior is computed with exactly these.
SIGMA_V, SIGMA_E = ScorerParams().sigma_v, ScorerParams().sigma_e

PAIR_DIM = 6 + 1 + len(PAIR_KINDS) + len(RELATION_TYPES) + len(NODE_TYPES) + 1
GROUP_DIM = 9 + len(PAIR_KINDS) + len(RELATION_TYPES) + len(NODE_TYPES) + 1
CAND_DIM = 8


@dataclass
class TableFeatures:
    """One query's (or a batch's) inputs of ``GNNScorerModel``.

    Shapes:
        pair_x: (P, PAIR_DIM); pair_group: (P,) row in the groups; pair_pos: (P,) position in its
        ``EdgePairs``; group_x: (G, GROUP_DIM); group_cand: (G,) candidate; group_edge: (G,) query
        relation; cand_x: (C, CAND_DIM); prior: (C,) log OVSG-L score (clipped).
    """

    pair_x: np.ndarray
    pair_group: np.ndarray
    pair_pos: np.ndarray
    group_x: np.ndarray
    group_cand: np.ndarray
    group_edge: np.ndarray
    cand_x: np.ndarray
    prior: np.ndarray


def _one_hot(value: str, choices: tuple[str, ...]) -> np.ndarray:
    out = np.zeros(len(choices), dtype=np.float32)
    if value in choices:
        out[choices.index(value)] = 1.0
    return out


def _rank_within(owner: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Per owner, how many of its entries are strictly larger (ties share a rank). Shapes: (P,), (P,) -> (P,)."""
    rank = np.zeros(len(owner), dtype=np.int64)
    if len(owner):
        order = np.lexsort((-values, owner))
        so, sv = owner[order], values[order]
        idx = np.arange(len(order))
        new_owner = np.ones(len(order), dtype=bool)
        new_owner[1:] = so[1:] != so[:-1]
        new_value = new_owner.copy()
        new_value[1:] |= sv[1:] != sv[:-1]
        rank[order] = np.maximum.accumulate(np.where(new_value, idx, 0)) - np.maximum.accumulate(
            np.where(new_owner, idx, 0)
        )
    return rank


def _rank(values: np.ndarray, descending: bool) -> np.ndarray:
    """How many entries are strictly better (ties share a rank). Shapes: (C,) -> (C,)."""
    v = -values if descending else values
    return np.searchsorted(np.sort(v), v, side="left").astype(np.float64)


def _max_of_others(values: np.ndarray) -> np.ndarray:
    """For each entry the largest of the other entries (itself when alone). Shapes: (C,) -> (C,)."""
    if len(values) < 2:
        return values.copy()
    top = int(values.argmax())
    rest = np.delete(values, top)
    out = np.full(len(values), values[top])
    out[top] = rest.max()
    return out


def featurize(table: MatchTable) -> TableFeatures:
    """The model's inputs for one query's ``MatchTable`` (see the module docstring)."""
    c = len(table.candidates)
    td = np.asarray(table.target_dist, dtype=np.float64)
    prior = -td / SIGMA_V
    pair_x, pair_group, pair_pos, group_x, group_cand, group_edge = [], [], [], [], [], []
    n_groups = 0
    for k, edge in enumerate(table.edges):
        nb = edge.neighbour
        static = np.concatenate(
            [
                _one_hot(edge.kind, PAIR_KINDS),
                _one_hot(nb.edge.type, RELATION_TYPES),
                _one_hot(nb.nodes[0].type if nb.nodes else "", NODE_TYPES),
                np.array([1.0 if nb.target_is_subject else 0.0], dtype=np.float32),
            ]
        )
        owner = np.asarray(edge.owner, dtype=np.int64)
        nd = np.clip(np.asarray(edge.node_dist, dtype=np.float64), 0.0, 3.0)
        ed = np.clip(np.asarray(edge.edge_dist, dtype=np.float64), 0.0, LOG_CLIP)
        loglik = np.maximum(-nd / SIGMA_V - ed / SIGMA_E, -LOG_CLIP)  # (P,) log L(v) L(e)
        best = np.full(c, -LOG_CLIP)
        np.maximum.at(best, owner, loglik)
        has = np.zeros(c, dtype=bool)
        has[owner] = True
        prior = prior + best
        overall = best.max() if c else 0.0
        rank = _rank_within(owner, loglik)
        count = np.bincount(owner, minlength=c).astype(np.float64)
        # group rows: every candidate gets one, empty or not (an empty group says "nothing plays it")
        cand_rank = _rank(best, descending=True)
        g = np.column_stack(
            [
                best / 10.0,
                (best - overall) / 10.0,
                has.astype(np.float64),
                np.log1p(count) / 3.0,
                cand_rank / max(1, c),
                (best - _max_of_others(best)) / 10.0,
                # how well the relation's other entity matches anything at all (a misparsed "front side")
                np.full(c, nd.min() if len(nd) else 3.0),
                # how much the relation separates the candidates
                np.full(c, best.mean() / 10.0 if c else 0.0),
                np.full(c, best.std() / 10.0 if c else 0.0),
            ]
        )
        g = np.concatenate([g, np.broadcast_to(static, (c, len(static)))], axis=1)
        group_x.append(g)
        group_cand.append(np.arange(c))
        group_edge.append(np.full(c, k))
        if len(owner):
            p = np.column_stack(
                [
                    nd,
                    ed / 10.0,
                    np.log1p(ed),
                    loglik / 10.0,
                    (loglik - best[owner]) / 10.0,
                    (loglik - overall) / 10.0,
                    rank / (1.0 + rank),
                ]
            )
            p = np.concatenate([p, np.broadcast_to(static, (len(owner), len(static)))], axis=1)
            pair_x.append(p)
            pair_group.append(n_groups + owner)
            pair_pos.append(np.arange(len(owner)))
        n_groups += c
    prior = np.maximum(prior, -LOG_CLIP * (1 + len(table.edges)))
    cand_x = np.column_stack(
        [
            td,
            td - (td.min() if c else 0.0),
            _rank(td, descending=False) / max(1, c),
            np.full(c, np.log(max(1, c)) / 5.0),
            np.full(c, len(table.edges) / 3.0),
            prior / 10.0,
            (prior - (prior.max() if c else 0.0)) / 10.0,
            np.full(c, 1.0 if table.edges else 0.0),
        ]
    )

    def cat(parts: list[np.ndarray], width: int | None, dtype: type) -> np.ndarray:
        if parts:
            return np.concatenate(parts).astype(dtype)
        return np.zeros((0, width) if width else (0,), dtype=dtype)

    return TableFeatures(
        pair_x=cat(pair_x, PAIR_DIM, np.float32),
        pair_group=cat(pair_group, None, np.int64),
        pair_pos=cat(pair_pos, None, np.int64),
        group_x=cat(group_x, GROUP_DIM, np.float32),
        group_cand=cat(group_cand, None, np.int64),
        group_edge=cat(group_edge, None, np.int64),
        cand_x=cand_x.astype(np.float32).reshape(c, CAND_DIM),
        prior=prior.astype(np.float32),
    )
