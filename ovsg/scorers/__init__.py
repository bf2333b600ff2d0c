"""Graph scorers tau(G_q, G_s^i): re-rank grounding candidates from a ``MatchTable``."""

from __future__ import annotations

from ovsg.scorers.graph_scorers import SCORERS, GraphScorer, ScoredCandidates, ScorerParams
from ovsg.scorers.match_table import EdgePairs, MatchTable

__all__ = ["SCORERS", "EdgePairs", "GraphScorer", "MatchTable", "ScoredCandidates", "ScorerParams"]
