"""Object entries of a version-1 scene document, made from what perception tools store.

Every reader builds its entries here, so a box is always the axis-aligned bounds of the object's
points, a colour always their mean in 0-255, and a feature always a plain list of floats; the
document then goes through ``parse_scene`` like any scene file.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ovsg.scenes.scene_file import FORMAT, VERSION, SceneFileError

#: Decimals kept of coordinates (0.1 um) and colours written into a document.
_DECIMALS = 7


def points_entry(
    where: str,
    object_id: int | str,
    label: str,
    xyz: np.ndarray,
    rgb: np.ndarray | None = None,
    feature: np.ndarray | None = None,
    point_indices: np.ndarray | None = None,
) -> dict[str, Any]:
    """An object from its points: box = their bounds, colour = their mean (``rgb`` in 0-255).

    Shapes: xyz (P, 3); rgb (P, 3) or None; feature (D,) or None; point_indices (P,) or None.
    """
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise SceneFileError(f"{where}: points must be an (N, 3) array of x, y, z, got shape {xyz.shape}")
    if len(xyz) == 0:
        raise SceneFileError(f"{where} ({label!r}) has no points; an object needs at least one to have a box")
    if not np.all(np.isfinite(xyz)):
        raise SceneFileError(f"{where} ({label!r}): a point has a NaN or infinite coordinate")
    entry = box_entry(object_id, label, {"min": _floats(xyz.min(0)), "max": _floats(xyz.max(0))})
    if rgb is not None:
        entry["color"] = _floats(np.asarray(rgb, dtype=np.float64).mean(0))
    if feature is not None:
        entry["feature"] = feature_list(where, feature)
    if point_indices is not None:
        entry["points"] = [int(i) for i in point_indices]
    return entry


def box_entry(object_id: int | str, label: str, box: dict[str, list[float]]) -> dict[str, Any]:
    """An object entry with its box as the scene format writes it (min/max or center/size)."""
    return {"id": object_id, "label": label, "box": box}


def feature_list(where: str, feature: Any) -> list[float]:
    """A 1-d numeric feature (a CLIP embedding) as floats; NaNs are left for ``parse_scene`` to name."""
    array = np.asarray(feature)
    if array.ndim != 1 or array.size == 0 or not np.issubdtype(array.dtype, np.number):
        raise SceneFileError(f"{where}: the feature must be a 1-d array of numbers, got shape {array.shape}")
    return [float(v) for v in array.astype(np.float64)]


def document(name: str, objects: list[dict[str, Any]]) -> dict[str, Any]:
    """A version-1 scene document of objects only (perception tools state no agents or relations)."""
    return {"format": FORMAT, "version": VERSION, "name": name, "objects": objects}


def _floats(values: np.ndarray) -> list[float]:
    return [round(float(v), _DECIMALS) for v in values]
