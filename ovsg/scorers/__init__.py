"""Graph scorers tau(G_q, G_s^i): re-rank grounding candidates from a ``MatchTable``."""

from __future__ import annotations

from ovsg.scorers import gnn_scorer  # noqa: F401  (registers "gnn"; torch loads only when it scores)
from ovsg.scorers.graph_scorers import SCORERS, GraphScorer, ScoredCandidates

__all__ = ["SCORERS", "GraphScorer", "ScoredCandidates"]
