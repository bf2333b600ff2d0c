"""A raw ScanNet scan folder: mesh, over-segmentation and instance aggregation, to instance boxes.

Read as ScanRefer's and VoteNet's ``load_scannet_data.py`` read it: ``segIndices`` of
``<scan>_vh_clean_2.0.010000.segs.json`` gives each mesh vertex a segment, each ``segGroups`` entry of
``<scan>.aggregation.json`` (or ``<scan>_vh_clean.aggregation.json``) claims segments for one object
(a later group wins a segment two claim), and an object's box bounds its vertices, aligned by
``<scan>.txt``. Each object keeps its vertex indices (``points``), mean colour and ScanNet
``objectId``; a group that covers no vertex is skipped with a warning, as the writer skips it.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.scenes.formats import SCENE_FORMATS
from ovsg.scenes.formats.document import document, points_entry
from ovsg.scenes.formats.scan_mesh import read_scan
from ovsg.scenes.scene_file import SceneFileError

log = logging.getLogger(__name__)
MESH = "{scan}_vh_clean_2.ply"
SEGMENTS = "{scan}_vh_clean_2.0.010000.segs.json"
AGGREGATIONS = ("{scan}.aggregation.json", "{scan}_vh_clean.aggregation.json")


@SCENE_FORMATS.register("scannet-scan")
def read(path: Path, data_root: Path) -> dict[str, Any]:
    """The instances of a scan folder (or of the folder of a ``*_vh_clean_2.ply`` given instead)."""
    folder, scan = _scan_folder(path)
    points = read_scan(folder / MESH.format(scan=scan))
    vertex_segment = _segments(folder / SEGMENTS.format(scan=scan), len(points.xyz))
    groups_file, groups = _groups(folder, scan)
    vertex_object = _vertex_objects(vertex_segment, groups)
    objects = []
    for i, group in enumerate(groups):
        where = f"{groups_file}: segGroups[{i}]"
        indices = np.flatnonzero(vertex_object == group["objectId"])
        if indices.size == 0:
            log.warning("%s (objectId %d, %r) covers no mesh vertex; skipped", where, group["objectId"], group["label"])
            continue
        rgb = None if points.rgb is None else points.rgb[indices]
        objects.append(
            points_entry(where, group["objectId"], group["label"], points.xyz[indices], rgb, point_indices=indices)
        )
    return document(scan, objects)


def _scan_folder(path: Path) -> tuple[Path, str]:
    if path.is_dir():
        return path, path.name
    if path.name.endswith("_vh_clean_2.ply"):
        return path.parent, path.name.removesuffix("_vh_clean_2.ply")
    raise FileNotFoundError(
        f"{str(path)!r} is not a ScanNet scan folder (scans/sceneXXXX_XX/ holding {MESH.format(scan='<scan>')}, "
        f"{SEGMENTS.format(scan='<scan>')} and {AGGREGATIONS[0].format(scan='<scan>')})"
    )


def _read_json(path: Path) -> Any:
    if not path.is_file():
        raise FileNotFoundError(f"ScanNet file {str(path)!r} does not exist")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SceneFileError(f"{path}: not valid JSON ({err})") from None


def _segments(path: Path, vertices: int) -> np.ndarray:
    """Shapes: returns (N,) the segment id of each mesh vertex."""
    data = _read_json(path)
    seg = data.get("segIndices") if isinstance(data, dict) else None
    if not isinstance(seg, list) or not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seg):
        raise SceneFileError(f"{path}: needs 'segIndices', a list of non-negative integer segment ids")
    if len(seg) != vertices:
        raise SceneFileError(f"{path}: {len(seg):,} segIndices for a mesh of {vertices:,} vertices; they must match")
    return np.asarray(seg, dtype=np.int64)


def _groups(folder: Path, scan: str) -> tuple[Path, list[dict[str, Any]]]:
    found = [folder / name.format(scan=scan) for name in AGGREGATIONS if (folder / name.format(scan=scan)).is_file()]
    if not found:
        raise FileNotFoundError(f"no {' or '.join(n.format(scan=scan) for n in AGGREGATIONS)} in {folder}")
    data = _read_json(found[0])
    groups = data.get("segGroups") if isinstance(data, dict) else None
    if not isinstance(groups, list):
        raise SceneFileError(f"{found[0]}: needs 'segGroups', a list of objects")
    for i, g in enumerate(groups):
        if not _is_group(g):
            raise SceneFileError(
                f"{found[0]}: segGroups[{i}] needs objectId (a non-negative integer), label and segments (integers)"
            )
    return found[0], groups


def _is_group(g: Any) -> bool:
    if not isinstance(g, dict) or not isinstance(g.get("label"), str) or not isinstance(g.get("segments"), list):
        return False
    object_id = g.get("objectId")
    return (
        isinstance(object_id, int)
        and not isinstance(object_id, bool)
        and object_id >= 0
        and all(isinstance(s, int) for s in g["segments"])
    )


def _vertex_objects(vertex_segment: np.ndarray, groups: list[dict[str, Any]]) -> np.ndarray:
    """Shapes: vertex_segment (N,) -> (N,) objectId of each vertex, -1 where no group claims its segment."""
    owner = np.full(int(vertex_segment.max(initial=0)) + 1, -1, dtype=np.int64)  # segment id -> objectId
    for g in groups:
        segments = np.asarray(g["segments"], dtype=np.int64)
        owner[segments[(segments >= 0) & (segments < owner.size)]] = g["objectId"]
    return owner[vertex_segment]
