"""ScanRefer's preprocessed boxes, ``sceneXXXX_XX_aligned_bbox.npy``: one row per ScanNet instance.

ScanRefer's ``data/scannet/load_scannet_data.py`` writes an (N, 8) float array: centre xyz and size
xyz of the axis-aligned box (after the scan's axis alignment), the nyu40 class id and the ScanNet
object id (``objectId``, the id ScanRefer and ReferIt3D descriptions name). The nyu40 id is named
from ScanNet's ``scannetv2-labels.combined.tsv`` (its ``nyu40class`` column), read from the data root.
"""

from __future__ import annotations

import csv
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.scenes.formats import SCENE_FORMATS
from ovsg.scenes.formats.document import box_entry, document
from ovsg.scenes.scene_file import SceneFileError

LABELS_FILE = Path("scannet") / "scannetv2-labels.combined.tsv"
SUFFIX = "_aligned_bbox"
#: Columns of a row: centre (3), size (3), nyu40 class id, ScanNet object id.
COLUMNS = 8


@SCENE_FORMATS.register("scanrefer-boxes")
def read(path: Path, data_root: Path) -> dict[str, Any]:
    """The boxes of one ``*_aligned_bbox.npy`` as scene objects, labelled with their nyu40 class names."""
    rows = _load_rows(path)
    names = nyu40_names(data_root / LABELS_FILE)
    objects = []
    for i, row in enumerate(rows):
        where = f"{path}: row {i}"
        class_id, object_id = _integer(row[6], "nyu40 class id", where), _integer(row[7], "object id", where)
        if class_id not in names:
            raise SceneFileError(
                f"{where}: nyu40 class id {class_id} is not in {data_root / LABELS_FILE} (ids 1-40; an all-zero row "
                "is the writer's placeholder for an object without points)"
            )
        box = {"center": [float(v) for v in row[:3]], "size": [float(v) for v in row[3:6]]}
        objects.append(box_entry(object_id, names[class_id], box))
    name = path.name.removesuffix(".npy").removesuffix(SUFFIX)
    return document(name, objects)


def _load_rows(path: Path) -> np.ndarray:
    if not path.is_file():
        raise FileNotFoundError(f"ScanRefer box file {str(path)!r} does not exist")
    try:
        rows = np.load(path, allow_pickle=False)
    except (OSError, ValueError, EOFError) as err:
        raise SceneFileError(f"{path}: not a numeric .npy array of ScanRefer boxes ({err})") from None
    if rows.ndim != 2 or rows.shape[1] != COLUMNS or not np.issubdtype(rows.dtype, np.number):
        raise SceneFileError(
            f"{path}: ScanRefer boxes are an (N, {COLUMNS}) number array (centre xyz, size xyz, nyu40 id, object id), "
            f"got {rows.dtype} of shape {rows.shape}"
        )
    if len(rows) == 0:
        raise SceneFileError(f"{path}: holds no boxes")
    broken = np.flatnonzero(~np.isfinite(rows.astype(np.float64)).all(axis=1))
    if broken.size:
        more = f" (and {broken.size - 1} more rows)" if broken.size > 1 else ""
        raise SceneFileError(f"{path}: row {broken[0]} has a NaN or infinite value{more}")
    return rows.astype(np.float64)


def _integer(value: float, what: str, where: str) -> int:
    if not np.isfinite(value) or value != int(value) or value < 0:
        raise SceneFileError(f"{where}: the {what} must be a non-negative whole number, got {value}")
    return int(value)


@lru_cache(maxsize=2)
def nyu40_names(table: Path) -> dict[int, str]:
    """nyu40 id -> class name (``nyu40id`` and ``nyu40class`` of ScanNet's label table)."""
    if not table.is_file():
        raise FileNotFoundError(
            f"ScanNet's label table {str(table)!r} not found (it names the boxes' nyu40 ids); pass --data-root "
            "(or set OVSG_DATA_ROOT) to the folder that holds scannet/scannetv2-labels.combined.tsv"
        )
    with table.open(encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows or not {"nyu40id", "nyu40class"} <= set(rows[0]):
        raise SceneFileError(f"{table}: not ScanNet's label table (no nyu40id and nyu40class columns)")
    return {int(r["nyu40id"]): r["nyu40class"] for r in rows if r["nyu40id"].strip().isdigit()}
