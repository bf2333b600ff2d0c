"""Settings of the grounding engine (the paper's sigma/eps plus our proposal limits)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from typing import Literal

from ovsg.spatial.frames import FrameName

#: The graph scorers of ``ovsg.scorers.SCORERS`` that ship with ovsg.
Method = Literal["likelihood", "jaccard", "simpson", "semantic", "gnn"]


@dataclass(frozen=True)
class GroundingConfig:
    #: Graph scorer: likelihood (OVSG-L), jaccard (OVSG-J), simpson (OVSG-S), semantic (no context), gnn (learned).
    method: Method = "likelihood"
    #: Spatial scorer for spatial relations: "srp" (the trained SRP, checkpoints/srp/srp_base) or
    #: "rules" (the geometric baseline); the SRP is the default since it matched the rules on Sr3D.
    spatial_scorer: str = "srp"
    #: Frame for left/right/front/behind: world axes, or the anchor's own facing frame where known.
    frame: FrameName = "world"
    #: Referring expressions compare: "the mirror near the curtain" is the mirror nearer to it than the
    #: others. When set, the distance of a comparative spatial edge (near, left of, ...; see
    #: ``ovsg.spatial.scorer.is_comparative``) is how much worse the pair is than the best candidate for
    #: the same reference entity, so an exactly named anchor is not outvoted by a look-alike one. This
    #: applies when one scene node matches the anchor's name best ("the curtain" presupposes one); with
    #: several equally named anchors (tables in every room) the relation must hold outright.
    relative_relations: bool = True
    #: Likelihood temperatures: L = exp(-dist / sigma).
    sigma_v: float = 1.0
    sigma_e: float = 2.0
    #: Match thresholds on distances for Jaccard / Szymkiewicz-Simpson.
    eps_v: float = 0.35
    eps_e: float = 0.5
    #: Candidates: nodes of the target's type within this distance of the best name match ...
    candidate_margin: float = 0.15
    #: ... at most this many.
    max_candidates: int = 256
    #: Reference entities: scene nodes within this distance of the best match of their query name ...
    anchor_margin: float = 0.3
    #: ... of which each candidate pairs with its nearest this many.
    neighbour_k: int = 16
    top_k: int = 5

    def __post_init__(self) -> None:
        for name in ("sigma_v", "sigma_e", "eps_v", "eps_e"):
            if not getattr(self, name) > 0:
                raise ValueError(f"GroundingConfig.{name} must be positive, got {getattr(self, name)}")
        for name in ("candidate_margin", "anchor_margin"):
            if getattr(self, name) < 0:
                raise ValueError(f"GroundingConfig.{name} must be >= 0, got {getattr(self, name)}")
        for name in ("max_candidates", "neighbour_k", "top_k"):
            if getattr(self, name) < 1:
                raise ValueError(f"GroundingConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.frame not in ("world", "anchor"):
            raise ValueError(f"GroundingConfig.frame must be 'world' or 'anchor', got {self.frame!r}")


def add_spatial_scorer_argument(parser: argparse.ArgumentParser) -> None:
    """``--spatial-scorer``, defaulting to ``GroundingConfig``'s, for every command that grounds."""
    default = GroundingConfig().spatial_scorer
    parser.add_argument(
        "--spatial-scorer", default=default, help=f"spatial relation scorer: srp or rules (default: {default})"
    )
