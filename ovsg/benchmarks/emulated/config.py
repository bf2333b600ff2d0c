"""What to generate: the benchmark's settings, validated, and the generator's name and version."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ovsg.benchmarks.emulated.vocabulary import AGENT_NAMES

GENERATOR = "ovsg.benchmarks.emulated"
#: Bumped whenever the same config would generate different queries.
#: v2: the kinds of what people add (chain, negation, size); v1's kinds are drawn as before.
GENERATOR_VERSION = 2

QueryKind = Literal["object-only", "whole", "chain", "negation", "size"]
#: The paper's kinds, one query of each per target ...
PAPER_KINDS: tuple[QueryKind, ...] = ("object-only", "whole")
#: ... and what people add (``added``): each target that has such facts gives one query of each.
ADDED_KINDS: tuple[QueryKind, ...] = ("chain", "negation", "size")
QUERY_KINDS: tuple[QueryKind, ...] = (*PAPER_KINDS, *ADDED_KINDS)


@dataclass(frozen=True)
class EmulatedConfig:
    """What to generate. Every field is data; ``seed`` decides every random choice."""

    #: Seed of the whole benchmark (buildings, agents, relations, queries, renderings).
    seed: int = 0
    #: ScanNet split the scans come from (val for evaluation, train for training a scorer).
    split: Literal["train", "val"] = "val"
    #: Explicit scan ids instead of the split (None: the whole split).
    scenes: tuple[str, ...] | None = None
    #: Number of buildings.
    buildings: int = 100
    #: Scans composed into one building.
    rooms_per_building: int = 3
    #: Agents placed in each building.
    agents_per_building: int = 4
    #: Each agent gets between min and max (inclusive) abstract relations.
    relations_per_agent: tuple[int, int] = (2, 4)
    #: Targets per building; each gives one query of each paper kind (and at most this many of each added kind).
    queries_per_building: int = 20
    #: Query kinds to generate (a kind left out draws nothing, so the others are unchanged).
    kinds: tuple[QueryKind, ...] = QUERY_KINDS
    #: Share of targets drawn among objects that an agent relates to (when the building has enough).
    agent_target_share: float = 0.5
    #: Chance that a whole query whose target has an agent relation also names the room.
    region_share: float = 0.5
    #: Chance that an agent's next relation goes to another instance of a label it already relates to
    #: ("the towel Nami likes" next to "the towel Nami hates").
    contrast_share: float = 0.3
    #: Largest number of spatial facts in a query.
    max_spatial_facts: int = 2
    #: Spatial facts relate the target to anchors at most this far (m, closest points of the boxes).
    max_anchor_gap: float = 1.0
    #: Anchors considered per target: its nearest this many objects of other labels.
    anchor_candidates: int = 10
    #: Gap (m) between neighbouring rooms of a building.
    room_gap: float = 1.0
    #: Scans with fewer usable objects (see ``NON_REFERABLE``) are not used.
    min_objects: int = 8

    def __post_init__(self) -> None:
        if self.split not in ("train", "val"):
            raise ValueError(f"EmulatedConfig.split must be 'train' or 'val', got {self.split!r}")
        for name in ("buildings", "rooms_per_building", "queries_per_building", "max_spatial_facts"):
            if getattr(self, name) < 1:
                raise ValueError(f"EmulatedConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.agents_per_building < 0 or self.agents_per_building > len(AGENT_NAMES):
            raise ValueError(
                f"EmulatedConfig.agents_per_building must be in 0..{len(AGENT_NAMES)}, got {self.agents_per_building}"
            )
        lo, hi = self.relations_per_agent
        if not 1 <= lo <= hi:
            raise ValueError(
                f"EmulatedConfig.relations_per_agent must be (min, max) with 1 <= min <= max, got {lo, hi}"
            )
        for name in ("agent_target_share", "region_share", "contrast_share"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"EmulatedConfig.{name} must be in [0, 1], got {getattr(self, name)}")
        if self.max_anchor_gap <= 0 or self.room_gap < 0:
            raise ValueError("EmulatedConfig.max_anchor_gap must be > 0 and room_gap >= 0")
        unknown = [k for k in self.kinds if k not in QUERY_KINDS]
        if unknown or not self.kinds:
            raise ValueError(f"EmulatedConfig.kinds must be some of {', '.join(QUERY_KINDS)}, got {self.kinds!r}")
        if not isinstance(self.kinds, tuple):
            object.__setattr__(self, "kinds", tuple(self.kinds))
        if self.scenes is not None and not isinstance(self.scenes, tuple):
            object.__setattr__(self, "scenes", tuple(self.scenes))
