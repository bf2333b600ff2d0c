"""Settings of the grounding engine (the paper's sigma/eps plus our proposal limits)."""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from ovsg.scorers import SCORERS, ScorerParams
from ovsg.scorers.graph_scorers import TreeReduction
from ovsg.spatial.frames import FRAMES, FrameName
from ovsg.spatial.scorer import SPATIAL_SCORERS, SpatialScorer

#: Settings that change what a ``MatchTable`` holds (the frame does not: distances stay distances);
#: the engine records them in each table, and a learned scorer compares them with its training tables.
MATCH_TABLE_SETTINGS = (
    "spatial_scorer",
    "relative_relations",
    "candidate_margin",
    "max_candidates",
    "anchor_margin",
    "neighbour_k",
    "tree_reduction",
)

#: Parts of grounding that read what people add to a query, each of which an ablation can switch
#: off (``GroundingConfig.ablate``, ``--ablate PART``) to measure its gain:
#: query trees (anchors scored by their own relations), negated relations, attribute words
#: (colour, size), names read against the scene's own labels, viewpoint frames, the polarity of
#: abstract predicates, furniture-true spatial relations, and relations to parts of an entity
#: ("in the corner of the room", read from the whole's box), and ranks counted among the candidates
#: that fit the query's other relations ("the chair at the table, second from the left"). Ablating
#: ``furniture_relations`` builds the spatial scorer without them (``create_spatial_scorer``): the
#: rules read ``CLASSIC_MARGINS`` (a direction only past the anchor's face, "under" only below its
#: bottom, "on" only on its top, "against" as "near") and the SRP loads the previous checkpoint
#: ``srp_base``, trained on those, instead of the default ``srp_base_v2``; the GNN and every other
#: part stay as they are.
ABLATABLE_PARTS = (
    "trees",
    "negation",
    "attributes",
    "scene_names",
    "viewpoints",
    "polarity",
    "furniture_relations",
    "entity_parts",
    "ranks_among_fitting",
)


@dataclass(frozen=True)
class GroundingConfig:
    #: Graph scorer, a name in ``ovsg.scorers.SCORERS``: likelihood (OVSG-L), jaccard (OVSG-J),
    #: simpson (OVSG-S), semantic (no context), gnn (learned).
    method: str = "likelihood"
    #: Spatial scorer for spatial relations: "srp" (the trained SRP, checkpoints/srp/srp_base_v2),
    #: "rules" (the geometric baseline) or "srp-rules" (the mean of their log-likelihoods). The blend
    #: is the default: at commit 65722af the development sets read srp-rules / srp / rules as Nr3D
    #: 71.46 / 71.35 / 70.05 and ScanRefer 69.0 / 67.4 / 68.1, and Sr3D 98.83 / 98.82.
    spatial_scorer: str = "srp-rules"
    #: Frame for left/right/front/behind when the query names no viewpoint: "anchor" (the anchor's
    #: own facing frame where it is known, else world axes), "room" (the anchor's facing frame where
    #: known, else a speaker amid the room's objects looking at the anchor) or "world" (world axes
    #: always). At commit 8e6c18d the development sets read room / anchor / world as Nr3D 63.24 /
    #: 63.14 / 62.70 and ScanRefer 61.7 / 61.2 / 60.3: "room" is ahead by a handful of sentences, and
    #: it reads a scene written on a map ("right of the espresso machine" in the demo: east) as seen
    #: from wherever the room's objects gather, so "anchor" stays the default. The emulated protocol
    #: states its facts in the world frame and grounds in it. Ranks without an anchor ("the leftmost
    #: chair", "the right wall") are read by a speaker at the room's door looking at the things compared
    #: (``Grounder._look_at``), in the "anchor" and "room" frames alike; "world" reads them on world axes.
    frame: FrameName = "anchor"
    #: Referring expressions compare: "the mirror near the curtain" is the mirror nearer to it than the
    #: others. When set, the distance of a comparative spatial edge (near, left of, ...; see
    #: ``ovsg.spatial.scorer.is_comparative``) is how much worse the pair is than the best candidate for
    #: the same reference entity, so an exactly named anchor is not outvoted by a look-alike one. This
    #: applies when one scene node matches the anchor's name best ("the curtain" presupposes one); with
    #: several equally named anchors (tables in every room) the relation must hold outright.
    relative_relations: bool = True
    #: The graph scorers' temperatures and match thresholds (the paper's sigma_v, sigma_e, eps_v, eps_e).
    scoring: ScorerParams = ScorerParams()
    #: Candidates: nodes of the target's type within this distance of the best name match ...
    candidate_margin: float = 0.15
    #: ... at most this many.
    max_candidates: int = 256
    #: Reference entities: scene nodes within this distance of the best match of their query name ...
    anchor_margin: float = 0.3
    #: ... of which each candidate pairs with its nearest this many.
    neighbour_k: int = 16
    #: Query trees: an anchor with relations of its own is scored by them, reduced over its pairs by
    #: the best pair ("max", max-product) or their capped sum ("sum", sum-product); see
    #: ``ovsg.scorers.graph_scorers.context_likelihood``.
    tree_reduction: TreeReduction = "max"
    top_k: int = 5
    #: Parts switched off for an ablation (names in ``ABLATABLE_PARTS``); empty in normal use.
    ablate: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        # names are checked against the registries without importing what they name
        for name, registry in (("method", SCORERS), ("spatial_scorer", SPATIAL_SCORERS)):
            if getattr(self, name) not in registry:
                raise ValueError(
                    f"GroundingConfig.{name}: unknown {registry.kind} {getattr(self, name)!r}; "
                    f"choose one of: {', '.join(registry.names())}"
                )
        if not isinstance(self.scoring, ScorerParams):
            raise ValueError(f"GroundingConfig.scoring must be a ScorerParams, got {type(self.scoring).__name__}")
        for name in ("candidate_margin", "anchor_margin"):
            if getattr(self, name) < 0:
                raise ValueError(f"GroundingConfig.{name} must be >= 0, got {getattr(self, name)}")
        for name in ("max_candidates", "neighbour_k", "top_k"):
            if getattr(self, name) < 1:
                raise ValueError(f"GroundingConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.frame not in FRAMES:
            raise ValueError(f"GroundingConfig.frame must be one of {', '.join(FRAMES)}, got {self.frame!r}")
        if self.tree_reduction not in ("max", "sum"):
            raise ValueError(f"GroundingConfig.tree_reduction must be 'max' or 'sum', got {self.tree_reduction!r}")
        object.__setattr__(self, "ablate", tuple(sorted(set(self.ablate))))
        unknown = [part for part in self.ablate if part not in ABLATABLE_PARTS]
        if unknown:
            raise ValueError(
                f"GroundingConfig.ablate: unknown part(s) {', '.join(map(repr, unknown))}; "
                f"choose from: {', '.join(ABLATABLE_PARTS)}"
            )

    def uses(self, part: str) -> bool:
        """Whether a part of ``ABLATABLE_PARTS`` is switched on (not ablated)."""
        if part not in ABLATABLE_PARTS:
            raise ValueError(f"unknown grounding part {part!r}; the parts are: {', '.join(ABLATABLE_PARTS)}")
        return part not in self.ablate

    def create_spatial_scorer(self) -> SpatialScorer:
        """The configured spatial scorer, built by its class's ``SpatialScorer.create``: with the
        furniture-true readings, or without them when ``furniture_relations`` is ablated."""
        return SPATIAL_SCORERS.get(self.spatial_scorer).create(furniture=self.uses("furniture_relations"))

    def match_table_settings(self) -> dict[str, object]:
        """The settings recorded in every ``MatchTable`` (``MATCH_TABLE_SETTINGS``)."""
        return {name: getattr(self, name) for name in MATCH_TABLE_SETTINGS}


def add_method_argument(parser: argparse.ArgumentParser, help: str = "graph scorer") -> None:
    """``--method``, its choices read from ``SCORERS``, defaulting to ``GroundingConfig``'s."""
    default = GroundingConfig().method
    parser.add_argument("--method", default=default, choices=SCORERS.names(), help=f"{help} (default: {default})")


def add_ablate_argument(parser: argparse.ArgumentParser) -> None:
    """``--ablate PART`` (repeatable): switch parts of ``ABLATABLE_PARTS`` off to measure their gain."""
    parser.add_argument(
        "--ablate",
        action="append",
        default=[],
        choices=ABLATABLE_PARTS,
        metavar="PART",
        help=f"switch a part of grounding off, for ablations (repeatable; one of: {', '.join(ABLATABLE_PARTS)})",
    )


def add_spatial_scorer_argument(parser: argparse.ArgumentParser) -> None:
    """``--spatial-scorer``, its choices read from ``SPATIAL_SCORERS``, defaulting to ``GroundingConfig``'s."""
    default = GroundingConfig().spatial_scorer
    parser.add_argument(
        "--spatial-scorer",
        default=default,
        choices=SPATIAL_SCORERS.names(),
        help=f"spatial relation scorer (default: {default})",
    )
