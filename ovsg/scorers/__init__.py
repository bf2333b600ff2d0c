"""Graph scorers tau(G_q, G_s^i): re-rank grounding candidates from a ``MatchTable``."""

from __future__ import annotations

from ovsg.scorers.graph_scorers import SCORERS, GraphScorer, ScoredCandidates

__all__ = ["SCORERS", "GraphScorer", "ScoredCandidates"]
