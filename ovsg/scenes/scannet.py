"""ScanNet ground-truth scenes from ``<data_root>/scannet/objects.jsonl.gz`` (see shared/data/README.md).

Each scan becomes one ``SceneSpec``: its objects with their ScanNet instance ids (the
ids Sr3D, Nr3D and ScanRefer refer to), facing directions where ScanNet knows them,
mean colours (the mean of the points' colours: ``rgba`` without its alpha), and one
region named after the scan's ``scene_type`` whose box holds every object.
"""

from __future__ import annotations

import gzip
import json
import os
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.graph.box import box_from_min_max, box_problem
from ovsg.graph.scene_graph import Node
from ovsg.scenes.spec import SceneSpec

OBJECTS_FILE = Path("scannet") / "objects.jsonl.gz"
#: Margin (metres) by which the room region's box exceeds its objects' bounds.
REGION_MARGIN = 0.05


def default_data_root() -> Path:
    """``$OVSG_DATA_ROOT`` if set, else ``../shared/data`` beside the repository checkout."""
    env = os.environ.get("OVSG_DATA_ROOT")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[2].parent / "shared" / "data"


@lru_cache(maxsize=4)
def _read_scans(objects_file: Path) -> dict[str, dict[str, Any]]:
    try:
        with gzip.open(objects_file, "rt", encoding="utf-8") as f:
            scans = (json.loads(line) for line in f if line.strip())
            return {scan["scene_id"]: scan for scan in scans}
    except (OSError, EOFError, UnicodeDecodeError, ValueError, KeyError, TypeError) as err:
        raise NotScanNetError(
            "its scans have no scene_id" if isinstance(err, (KeyError, TypeError)) else str(err)
        ) from None


class NotScanNetError(ValueError):
    """A file read as the ScanNet objects file that is not one (its message: what went wrong reading it)."""


class ScanNetScenes:
    """All ScanNet scans under a data root, read once and served by scene id."""

    def __init__(self, data_root: str | Path | None = None) -> None:
        """``data_root`` holds ``scannet/objects.jsonl.gz``; the objects file itself is accepted too."""
        root = Path(data_root) if data_root is not None else default_data_root()
        if root.is_file():
            self.data_root, self.objects_file = root.parent.parent, root
        else:
            self.data_root, self.objects_file = root, root / OBJECTS_FILE
        if not self.objects_file.is_file():
            raise FileNotFoundError(
                f"ScanNet objects file {str(self.objects_file)!r} not found; pass --data-root "
                "(or set OVSG_DATA_ROOT) to the folder that holds scannet/objects.jsonl.gz"
            )
        try:
            self._scans = _read_scans(self.objects_file.resolve())
        except NotScanNetError as err:
            raise ValueError(
                f"{self.objects_file} is not a ScanNet objects file (gzipped JSON lines, one scan each: {err}); "
                "pass --data-root / OVSG_DATA_ROOT / --scenes the folder that holds scannet/objects.jsonl.gz"
            ) from None

    def scene_ids(self) -> list[str]:
        return sorted(self._scans)

    def split(self, name: str) -> list[str]:
        """Scene ids of the official ``train`` or ``val`` split."""
        if name not in ("train", "val"):
            raise ValueError(f"unknown ScanNet split {name!r}; choose train or val")
        path = self.data_root / "scannet" / f"scannetv2_{name}.txt"
        return [s for s in path.read_text().split() if s in self._scans]

    def num_objects(self, scene_id: str) -> int:
        return len(self._raw(scene_id)["objects"])

    def scene_type(self, scene_id: str) -> str:
        return str(self._raw(scene_id)["scene_type"])

    def load(self, scene_id: str) -> SceneSpec:
        scan = self._raw(scene_id)
        nodes = [_object_node(scene_id, obj) for obj in scan["objects"]]
        if not nodes:
            raise ValueError(f"ScanNet scene {scene_id!r} has no objects")
        boxes = np.stack([n.box for n in nodes])
        room = np.concatenate([boxes[:, :3].min(0) - REGION_MARGIN, boxes[:, 3:].max(0) + REGION_MARGIN])
        region = Node(id=f"{scene_id}/room", type="region", text=_region_name(scan["scene_type"]), box=room)
        return SceneSpec(name=scene_id, nodes=[*nodes, region], relations=[])

    def _raw(self, scene_id: str) -> dict[str, Any]:
        if scene_id not in self._scans:
            raise ValueError(f"no ScanNet scene {scene_id!r} in {self.objects_file} (ids look like scene0000_00)")
        return self._scans[scene_id]


def _object_node(scene_id: str, obj: dict[str, Any]) -> Node:
    box = box_from_min_max(obj["min"], obj["max"])
    problem = box_problem(box)
    if problem:
        raise ValueError(f"ScanNet scene {scene_id}, object {obj['id']} ({obj['label']}): {problem}")
    facing = None
    if obj.get("front_point") is not None:
        direction = np.asarray(obj["front_point"][:2], dtype=np.float64) - np.asarray(obj["center"][:2])
        norm = float(np.linalg.norm(direction))
        facing = direction / norm if norm > 0 else None
    color = np.asarray(obj["rgba"][:3], dtype=np.float64) if obj.get("rgba") is not None else None
    return Node(id=int(obj["id"]), type="object", text=str(obj["label"]), box=box, facing=facing, color=color)


def _region_name(scene_type: str) -> str:
    """ScanNet writes "Bedroom / Hotel", "Living room / Lounge": keep the first, lower case."""
    return scene_type.split("/")[0].strip().lower()
