"""A ConceptGraphs map: the gzipped pickle its mapping scripts save (``pcd_*.pkl.gz``, ``full_pcd_*.pkl.gz``).

ConceptGraphs' ``utils/general_utils.py`` (``save_pointcloud``) and ``slam/cfslam_pipeline_batch.py`` pickle
a dict whose ``objects`` is ``MapObjectList.to_serializable()`` (``slam/slam_classes.py``): per object
``pcd_np`` (its points, N x 3), ``pcd_color_np`` (their colours, 0-1), ``bbox_np`` (the 8 corners of
its oriented box), ``clip_ft`` (its fused CLIP image feature), ``class_name`` (a name, or one per
detection in older versions) and ``class_id`` (one class index per detection, into the file's
``class_names``). An object's box bounds its points (the corners of a rotated oriented box would
overstate it), its label is its class name (the most common over detections), its colour the mean
of its points', its ``clip_ft`` its feature, and its id its index in ``objects``.
The pickle goes through the restricted unpickler, never ``pickle.load``.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from ovsg.scenes.formats import SCENE_FORMATS
from ovsg.scenes.formats.document import document, points_entry
from ovsg.scenes.formats.safe_pickle import load_pickle
from ovsg.scenes.scene_file import SceneFileError

WHAT = "a ConceptGraphs map"


@SCENE_FORMATS.register("conceptgraphs")
def read(path: Path, data_root: Path) -> dict[str, Any]:
    """The objects of a ConceptGraphs map (its background objects, wall/floor/ceiling, are left out)."""
    data = load_pickle(path, WHAT)
    if not isinstance(data, dict) or not isinstance(data.get("objects"), list):
        raise SceneFileError(f"{path}: {WHAT} is a dict with an 'objects' list, got {type(data).__name__}")
    class_names = data.get("class_names")
    objects = []
    for i, obj in enumerate(data["objects"]):
        where = f"{path}: objects[{i}]"
        if not isinstance(obj, dict):
            raise SceneFileError(f"{where}: must be a dict, got {type(obj).__name__}")
        xyz = _array(obj, "pcd_np", where)
        rgb = _colours(obj, xyz, where)
        feature = obj.get("clip_ft")
        objects.append(points_entry(where, i, _label(obj, class_names, where), xyz, rgb, feature))
    return document(path.name.removesuffix(".gz").removesuffix(".pkl"), objects)


def _array(obj: dict[str, Any], key: str, where: str) -> np.ndarray:
    if key not in obj:
        raise SceneFileError(f"{where}: missing '{key}' (keys: {', '.join(sorted(map(str, obj)))})")
    value = np.asarray(obj[key])
    if not np.issubdtype(value.dtype, np.number):
        raise SceneFileError(f"{where}: '{key}' must be an array of numbers, got {value.dtype}")
    return value.astype(np.float64)


def _colours(obj: dict[str, Any], xyz: np.ndarray, where: str) -> np.ndarray | None:
    """The points' colours in 0-255 (ConceptGraphs stores 0-1), or None when the map has none."""
    if "pcd_color_np" not in obj or np.asarray(obj["pcd_color_np"]).size == 0:
        return None
    rgb = _array(obj, "pcd_color_np", where)
    if rgb.shape != xyz.shape:
        raise SceneFileError(f"{where}: 'pcd_color_np' has shape {rgb.shape} for points of shape {xyz.shape}")
    return np.clip(rgb, 0.0, 1.0) * 255.0


def _label(obj: dict[str, Any], class_names: Any, where: str) -> str:
    """``class_name`` (the commonest one when there is one per detection), else the name of the commonest class_id."""
    name = obj.get("class_name")
    if isinstance(name, str) and name.strip():
        return name
    if isinstance(name, (list, tuple)) and name and all(isinstance(n, str) for n in name):
        return Counter(name).most_common(1)[0][0]
    ids = obj.get("class_id")
    integers = isinstance(ids, (list, tuple)) and ids and all(isinstance(i, (int, np.integer)) for i in ids)
    if integers and isinstance(class_names, (list, tuple)):
        common = int(Counter(ids).most_common(1)[0][0])
        if 0 <= common < len(class_names) and isinstance(class_names[common], str):
            return class_names[common]
        raise SceneFileError(
            f"{where}: class_id {common} is not an index into the map's {len(class_names)} class_names"
        )
    raise SceneFileError(f"{where}: needs a 'class_name', or a 'class_id' list and the map's 'class_names'")
