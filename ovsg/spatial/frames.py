"""Reference frames for spatial language: world axes, an anchor's own facing frame, a viewer's frame.

A frame is given by a *look* direction in the xy plane: the direction a speaker
looks. Boxes are re-expressed with x to the speaker's right, y away from the
speaker (so "in front of" means smaller y) and z up. The world frame looks along +y.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ovsg.graph.box import centers, sizes

FrameName = Literal["world", "anchor"]
WORLD_LOOK = np.array([0.0, 1.0])


def look_for_anchor(anchor_facing: np.ndarray) -> np.ndarray:
    """Look directions for the anchor's own frame: a speaker facing the anchor's front.

    The speaker looks against the anchor's facing direction; anchors with unknown
    facing (NaN) fall back to the world frame.

    Shapes:
        anchor_facing: (M, 2) unit or NaN -> (M, 2) unit.
    """
    look = -np.asarray(anchor_facing, dtype=np.float64)
    unknown = ~np.all(np.isfinite(look), axis=1)
    look[unknown] = WORLD_LOOK
    return look


def look_for_viewer(viewer_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
    """Look directions of a viewer at ``viewer_xy`` looking at ``target_xy``.

    Shapes:
        viewer_xy: (2,) or (M, 2), target_xy: (M, 2) -> (M, 2) unit.
    """
    d = np.asarray(target_xy, dtype=np.float64) - np.asarray(viewer_xy, dtype=np.float64)
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    return np.where(norm > 1e-9, d / np.maximum(norm, 1e-9), WORLD_LOOK)


def to_frame(boxes: np.ndarray, look: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Express axis-aligned boxes in a frame; a rotated box becomes the box around its rotated corners.

    Shapes:
        boxes: (M, 6), look: (M, 2) unit, origin: (M, 2) xy the frame rotates about -> (M, 6).
    """
    right = np.stack([look[:, 1], -look[:, 0]], axis=1)  # (M, 2): look turned clockwise
    c = centers(boxes)
    s = sizes(boxes)
    rel = c[:, :2] - origin
    cx = np.einsum("md,md->m", rel, right)
    cy = np.einsum("md,md->m", rel, look)
    # extent of the rotated footprint along the new axes
    ex = np.abs(right[:, 0]) * s[:, 0] + np.abs(right[:, 1]) * s[:, 1]
    ey = np.abs(look[:, 0]) * s[:, 0] + np.abs(look[:, 1]) * s[:, 1]
    lo = np.stack([cx - ex / 2, cy - ey / 2, boxes[:, 2]], axis=1)
    hi = np.stack([cx + ex / 2, cy + ey / 2, boxes[:, 5]], axis=1)
    return np.concatenate([lo, hi], axis=1)
