"""Axis-aligned 3D boxes as (..., 6) arrays ``[xmin, ymin, zmin, xmax, ymax, zmax]`` in metres."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: Height and footprint of the box given to an agent that only has a floor position.
AGENT_SIZE = (0.5, 0.5, 1.7)


def box_from_min_max(lo: Sequence[float], hi: Sequence[float]) -> np.ndarray:
    """Shapes: returns (6,) float64."""
    return np.concatenate([np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)])


def box_from_center_size(center: Sequence[float], size: Sequence[float]) -> np.ndarray:
    """Shapes: returns (6,) float64."""
    c = np.asarray(center, dtype=np.float64)
    half = np.asarray(size, dtype=np.float64) / 2.0
    return np.concatenate([c - half, c + half])


def box_from_position(position: Sequence[float]) -> np.ndarray:
    """A person-sized box standing on ``position`` (x, y, floor z)."""
    x, y, z = (float(v) for v in position)
    w, d, h = AGENT_SIZE
    return np.array([x - w / 2, y - d / 2, z, x + w / 2, y + d / 2, z + h])


def box_problem(box: np.ndarray) -> str | None:
    """Why ``box`` (6,) is unusable, or None: NaN/inf, min > max, or zero extent."""
    if box.shape != (6,):
        return f"a box needs 3 min and 3 max coordinates, got {box.size} numbers"
    if not np.all(np.isfinite(box)):
        return "box has a NaN or infinite coordinate"
    lo, hi = box[:3], box[3:]
    if np.any(lo > hi):
        axes = [a for a, bad in zip("xyz", lo > hi) if bad]
        return f"box min > max on axis {', '.join(axes)}"
    if np.any(hi - lo <= 0):
        axes = [a for a, bad in zip("xyz", hi - lo <= 0) if bad]
        return f"box has zero size on axis {', '.join(axes)}"
    return None


def centers(boxes: np.ndarray) -> np.ndarray:
    """Shapes: boxes (..., 6) -> (..., 3)."""
    return (boxes[..., :3] + boxes[..., 3:]) / 2.0


def sizes(boxes: np.ndarray) -> np.ndarray:
    """Shapes: boxes (..., 6) -> (..., 3)."""
    return boxes[..., 3:] - boxes[..., :3]


def largest_face(boxes: np.ndarray) -> np.ndarray:
    """Area of each box's largest face: how big a thing looks (a low coffee table by its top, a wardrobe
    by its front), which people judge "large" and "small" by, more than by volume.

    Shapes: boxes (..., 6) -> (...).
    """
    e = np.maximum(sizes(boxes), 1e-3)
    x, y, z = e[..., 0], e[..., 1], e[..., 2]
    return np.maximum(np.maximum(x * y, x * z), y * z)


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3D IoU of axis-aligned boxes, broadcast over leading dims.

    Shapes:
        a: (..., 6), b: (..., 6) -> (...)
    """
    lo = np.maximum(a[..., :3], b[..., :3])
    hi = np.minimum(a[..., 3:], b[..., 3:])
    inter = np.prod(np.clip(hi - lo, 0.0, None), axis=-1)
    union = np.prod(sizes(a), axis=-1) + np.prod(sizes(b), axis=-1) - inter
    return np.divide(inter, union, out=np.zeros_like(inter, dtype=np.float64), where=union > 0)


def box_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean distance between the closest points of two boxes (0 when they touch or overlap).

    Shapes:
        a: (..., 6), b: (..., 6) -> (...)
    """
    gap = np.maximum(0.0, np.maximum(a[..., :3] - b[..., 3:], b[..., :3] - a[..., 3:]))
    return np.linalg.norm(gap, axis=-1)
