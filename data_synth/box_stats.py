"""Size and placement statistics of real objects, from ScanNet ground-truth boxes.

``load_box_stats(data_root, "train")`` reads the ScanNet TRAIN scenes (VAL for the
held-out evaluation set) through ``ovsg.scenes.ScanNetScenes`` and keeps:

- ``sizes``: the extents of real objects (structural ones - walls, floors, ceilings -
  left out), to draw boxes of realistic shapes;
- ``relation_sizes``: for on / in / above / under, the (subject, anchor) extents of real
  pairs where the rule holds (a cup and the table it stands on, books and their shelf);
- real neighbour pairs: each object with its nearest objects (what the grounding engine
  scores), with the anchor's facing direction where ScanNet knows it.

``builtin`` statistics (a small hand-written table) exist so tests and demos can run
without the data; they are never the default for training.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Literal

import numpy as np
from scipy.spatial import cKDTree

from ovsg.graph.box import sizes as box_sizes
from ovsg.scenes.scannet import ScanNetScenes, default_data_root
from ovsg.spatial.rules import holds

log = logging.getLogger(__name__)

#: Room structure: real pairs keep them (chairs by walls are real), box shapes do not.
STRUCTURAL = frozenset({"wall", "floor", "ceiling", "doorframe", "door frame"})
#: Relations whose real pairs lend their box shapes to constructed pairs.
SHAPE_RELATIONS = ("on", "in", "above", "under")
#: Nearest objects (by centre distance) paired with each object, as the engine's k-d tree does.
NEIGHBOURS = 8
StatsSource = Literal["scannet", "builtin"]


@dataclass(frozen=True)
class BoxStats:
    """Real box shapes and pairs of one ScanNet split (or the builtin table)."""

    source: str
    #: Object extents. Shapes: (N, 3)
    sizes: np.ndarray
    #: Per relation: (subject, anchor) extents of real pairs where it holds. Shapes: (K, 2, 3)
    relation_sizes: dict[str, np.ndarray]
    #: Real neighbour pairs in world coordinates. Shapes: (R, 6) each
    pair_subject: np.ndarray
    pair_anchor: np.ndarray
    #: The anchor's facing direction, NaN where unknown. Shapes: (R, 2)
    pair_facing: np.ndarray

    def sample_sizes(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """Extents of ``n`` real objects, jittered by ~10%. Shapes: returns (n, 3)"""
        return self.sizes[rng.integers(len(self.sizes), size=n)] * np.exp(rng.normal(0.0, 0.1, (n, 3)))

    def sample_pair_sizes(self, rng: np.random.Generator, n: int, relation: str) -> tuple[np.ndarray, np.ndarray]:
        """(subject, anchor) extents of ``n`` real pairs where ``relation`` holds, jittered.

        Falls back to independent objects when the statistics hold no such pair.
        Shapes: returns (n, 3), (n, 3)
        """
        table = self.relation_sizes.get(relation)
        if table is None or len(table) == 0:
            return self.sample_sizes(rng, n), self.sample_sizes(rng, n)
        pick = table[rng.integers(len(table), size=n)] * np.exp(rng.normal(0.0, 0.1, (n, 2, 3)))
        return pick[:, 0], pick[:, 1]

    def counts(self) -> dict[str, int]:
        out = {"objects": len(self.sizes), "real_pairs": len(self.pair_subject)}
        out.update({f"{rel}_pairs": len(v) for rel, v in self.relation_sizes.items()})
        return out


def load_box_stats(
    data_root: str | Path | None = None, split: str = "train", source: StatsSource = "scannet"
) -> BoxStats:
    """Statistics of ScanNet ``split`` scenes under ``data_root`` (default: ``$OVSG_DATA_ROOT`` or ../shared/data)."""
    if source == "builtin":
        return builtin_box_stats()
    if source != "scannet":
        raise ValueError(f"unknown box statistics source {source!r}; choose scannet or builtin")
    root = Path(data_root) if data_root else default_data_root()
    if not (root / "scannet" / "objects.jsonl.gz").is_file():
        raise FileNotFoundError(
            f"box statistics need ScanNet ground truth at {root / 'scannet' / 'objects.jsonl.gz'}; pass "
            "data.data_root=<folder holding scannet/> (or set OVSG_DATA_ROOT), or data.box_stats=builtin "
            "for the small hand-written table (tests only: not realistic enough to train the default SRP)"
        )
    return _scannet_stats(str(root.resolve()), split)


@lru_cache(maxsize=4)
def _scannet_stats(root: str, split: str) -> BoxStats:
    scenes = ScanNetScenes(root)
    all_sizes, subj, anch, facing = [], [], [], []
    rel_sizes: dict[str, list[np.ndarray]] = {rel: [] for rel in SHAPE_RELATIONS}
    for scene_id in scenes.split(split):
        nodes = [n for n in scenes.load(scene_id).nodes if n.type == "object"]
        if len(nodes) < 2:
            continue
        boxes = np.stack([n.box for n in nodes])  # (N, 6)
        face = np.array([n.facing if n.facing is not None else (np.nan, np.nan) for n in nodes])  # (N, 2)
        structural = np.array([n.text in STRUCTURAL for n in nodes])
        size = box_sizes(boxes)
        all_sizes.append(size[~structural])
        # real neighbour pairs: each object with its nearest objects by centre distance
        centres = (boxes[:, :3] + boxes[:, 3:]) / 2
        k = min(NEIGHBOURS + 1, len(nodes))
        _, nearest = cKDTree(centres).query(centres, k=k)
        owner = np.repeat(np.arange(len(nodes)), k)
        other = nearest.reshape(-1)
        keep = owner != other
        subj.append(boxes[owner[keep]])
        anch.append(boxes[other[keep]])
        facing.append(face[other[keep]])
        # box shapes of real pairs where a vertical relation holds (structural objects left out)
        idx = np.flatnonzero(~structural)
        if len(idx) < 2:
            continue
        i, j = np.meshgrid(idx, idx, indexing="ij")
        i, j = i.reshape(-1), j.reshape(-1)
        i, j = i[i != j], j[i != j]
        for rel in SHAPE_RELATIONS:
            ok = holds((rel,), boxes[i], boxes[j])
            rel_sizes[rel].append(np.stack([size[i[ok]], size[j[ok]]], axis=1))
    stats = BoxStats(
        source=f"scannet:{split}",
        sizes=np.concatenate(all_sizes),
        relation_sizes={rel: np.concatenate(v) for rel, v in rel_sizes.items()},
        pair_subject=np.concatenate(subj),
        pair_anchor=np.concatenate(anch),
        pair_facing=np.concatenate(facing),
    )
    log.info("box statistics of ScanNet %s: %s", split, stats.counts())
    return stats


#: A few everyday objects (w, d, h in metres) for ``builtin`` statistics.
_BUILTIN_SIZES = {
    "table": (1.2, 0.8, 0.75),
    "desk": (1.4, 0.7, 0.75),
    "chair": (0.5, 0.5, 0.9),
    "shelf": (1.0, 0.35, 1.8),
    "cabinet": (0.8, 0.5, 0.9),
    "bed": (2.0, 1.6, 0.6),
    "lamp": (0.3, 0.3, 0.5),
    "cup": (0.09, 0.09, 0.11),
    "book": (0.2, 0.15, 0.04),
    "monitor": (0.55, 0.2, 0.45),
    "trash can": (0.35, 0.35, 0.5),
    "box": (0.4, 0.4, 0.4),
}
_BUILTIN_PAIRS = {
    "on": [("cup", "table"), ("book", "desk"), ("monitor", "desk"), ("lamp", "cabinet"), ("box", "shelf")],
    "in": [("book", "shelf"), ("cup", "cabinet"), ("box", "shelf")],
    "above": [("lamp", "table"), ("monitor", "desk"), ("box", "bed")],
    "under": [("table", "cup"), ("desk", "monitor"), ("box", "table"), ("trash can", "desk")],
}


@lru_cache(maxsize=1)
def builtin_box_stats() -> BoxStats:
    sizes = np.array(list(_BUILTIN_SIZES.values()))
    relation_sizes = {
        rel: np.array([[_BUILTIN_SIZES[s], _BUILTIN_SIZES[a]] for s, a in pairs])
        for rel, pairs in _BUILTIN_PAIRS.items()
    }
    empty = np.zeros((0, 6))
    return BoxStats("builtin", sizes, relation_sizes, empty, empty, np.zeros((0, 2)))
